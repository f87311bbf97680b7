"""The Python module qpath (lib/python/qpath_module.cpp) against what is known exactly: unit
frames and unit speed along the path, a commanded turn's heading, the hover thrust, the design
velocity against the check on both sides of it, and the bindings against the C++ tools' numbers
(simulate and Simulator agree; PCH keeps the race track at 12 m/s, no PCH does not)."""
import math
import os

import numpy as np
import pytest

import qpath

SOURCE = os.environ.get("QPATH_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
RACE_TRACK = os.path.join(SOURCE, "paths", "race_track.yaml")


@pytest.fixture(scope="module")
def race_track():
    return qpath.compile_script(RACE_TRACK)


def test_version():
    assert qpath.__version__.count(".") == 2


def test_samples_are_unit_and_arclength_parameterized(race_track):
    s = race_track.samples
    assert len(race_track) == len(s["l_m"]) == 21426
    q = np.stack([s["qw"], s["qx"], s["qy"], s["qz"]])
    assert np.max(np.abs(np.linalg.norm(q, axis=0) - 1.0)) < 1e-12
    r = np.stack([s["x_m"], s["y_m"], s["z_m"]])
    speed = np.linalg.norm(np.diff(r, axis=1), axis=0) / np.diff(s["l_m"])
    assert np.max(np.abs(speed - 1.0)) < 1e-5  # chords of a curve with radius >= 15 m
    assert race_track.closed and math.isclose(race_track.length_m, s["l_m"][-1])


def test_a_commanded_turn_turns_by_its_angle():
    for angle in (30.0, 90.0, 135.0):
        path = qpath.compile_script(
            f"commands:\n  - turn: {{angle_deg: {angle}, radius_m: 12}}\n"
            "  - straight: {length_m: 25}\n")
        s = path.samples
        heading = math.degrees(math.atan2(s["ty"][-1], s["tx"][-1]))
        assert heading == pytest.approx(angle, abs=1e-6)


def test_errors_name_the_place():
    with pytest.raises(qpath.InputError, match=r"<string>:2:23: expected a number"):
        qpath.compile_script("commands:\n  - turn: {angle_deg: x}\n")
    with pytest.raises(ValueError):  # InputError is a ValueError
        qpath.load_vehicle("/nonexistent/vehicle.yaml")


def test_step_m_is_a_scripts_within_the_tools_range(tmp_path):
    # A path CSV's step_m was ignored, a step of 1e300 or 1e-7 taken: as pathc refuses them.
    pathc = os.environ.get("QPATH_PATHC")
    if pathc:
        import subprocess
        csv = tmp_path / "track.csv"
        subprocess.run([pathc, RACE_TRACK, "-o", str(csv), "-q"], check=True)
        assert len(qpath.compile_script(str(csv))) == 21426
        with pytest.raises(qpath.InputError, match=r"track.csv is a path CSV with its own samples"):
            qpath.compile_script(str(csv), step_m=0.1)
    for step in (1e300, 1e-7, 0.0):
        with pytest.raises(qpath.InputError, match=r"expected a step within \[1e-06, 1000\] m"):
            qpath.compile_script("commands:\n  - straight: {length_m: 1}\n", step_m=step)
    assert len(qpath.compile_script("commands:\n  - straight: {length_m: 1}\n", step_m=1e3)) == 2


def test_bytes_that_are_not_utf8_keep_the_message_and_the_name(tmp_path):
    # A message that quoted them was lost (an InputError without text), a name raised
    # UnicodeDecodeError: the bytes are replaced.
    bad = tmp_path / "bad.yaml"
    bad.write_bytes(b"commands:\n  - straight: {length_m: 6\xe90}\n")
    with pytest.raises(qpath.InputError, match=r"bad.yaml:2:26: expected a number for length_m, "
                                               r"got '6\ufffd0'"):
        qpath.compile_script(str(bad))
    named = tmp_path / "named.yaml"
    named.write_bytes(b"name: r\xe9nnbahn\ncommands:\n  - straight: {length_m: 1}\n")
    assert qpath.compile_script(str(named)).name == "r\ufffdnnbahn"
    # The texts that quote the name or the file too (fit's script raised; vmax's report would
    # for a file name that is not UTF-8).
    path = qpath.compile_script(str(named))
    vehicle = qpath.load_vehicle()
    assert "named.yaml:3:5" in qpath.vmax(path, vehicle)["report"]
    fitted = qpath.fit(str(named), vehicle, 5.0)
    assert "r\ufffdnnbahn" in fitted["script"] and isinstance(fitted["report"], str)


def test_vmax_agrees_with_the_check_on_both_sides(race_track):
    vehicle = qpath.load_vehicle()
    d = qpath.vmax(race_track, vehicle)
    v = d["v_max_mps"]
    assert v == pytest.approx(9.3965, abs=1e-3)
    assert d["intervals"][-1][1] == pytest.approx(v)
    assert qpath.check(race_track, vehicle, 0.995 * v)["feasible"]
    over = qpath.check(race_track, vehicle, 1.005 * v)
    assert not over["feasible"] and "INFEASIBLE" in over["report"]
    assert over["samples"]["delta_T"].max() > vehicle.delta_T_max


def test_check_samples_are_pathcheck_outputs_columns(race_track, tmp_path):
    vehicle = qpath.load_vehicle()
    over = qpath.check(race_track, vehicle, 9.5)  # above v_max: some margins negative
    samples = over["samples"]
    n = len(race_track.samples["l_m"])
    margins = ["margin_thrust_max", "margin_thrust_min", "margin_tilt_rate", "margin_thrust_rate"]
    assert list(samples.keys()) == ["l_m", "command", "speed_mps", "accel_mps2", "delta_T",
                                    "tilt_rate_radps", "thrust_rate_1ps"] + margins + [
                                        "worst_limit"]
    assert all(len(column) == n for column in samples.values())
    assert samples["command"].dtype.kind == "i" and samples["command"].max() == 4
    assert set(samples["worst_limit"]) <= {"thrust_max", "thrust_min", "tilt_rate", "thrust_rate"}
    # Each row's worst limit is its smallest margin, and the worst margin is the smallest of all.
    table = np.stack([samples[m] for m in margins], axis=1)
    assert [margins[i][len("margin_"):] for i in np.argmin(table, axis=1)] == samples[
        "worst_limit"]
    assert table.min() == over["worst_margin"] < 0.0
    # The same numbers as pathcheck -o, bit for bit (CSV numbers round-trip; -0 is written 0).
    pathcheck = os.environ.get("QPATH_PATHCHECK")
    if pathcheck:
        import subprocess
        csv = tmp_path / "requirements.csv"
        done = subprocess.run([pathcheck, RACE_TRACK, "--speed", "9.5", "-o", str(csv), "-q"],
                              stdout=subprocess.DEVNULL)
        assert done.returncode == 1  # infeasible
        lines = csv.read_text().splitlines()
        assert lines[0].split(",") == list(samples.keys())
        rows = [line.split(",") for line in lines[1:]]
        for i, name in enumerate(samples.keys()):
            written = [row[i] for row in rows]
            if name == "worst_limit":
                assert written == samples[name]
            else:
                assert np.array_equal(np.array(written, dtype=float), samples[name]), name


def test_fit_keeps_the_limits_at_its_speed():
    vehicle = qpath.load_vehicle(os.path.join(SOURCE, "share", "vehicles", "hummingbird.yaml"))
    f = qpath.fit(os.path.join(SOURCE, "paths", "figure_eight.yaml"), vehicle, 8.0)
    assert f["feasible"] and f["worst_margin"] >= 0.0
    assert qpath.check(f["path"], vehicle, 8.0)["feasible"]
    assert "commands:" in f["script"]


def test_hover_thrust_is_g_over_a_z():
    # At rest on a straight the controller holds delta_T = g / |a_z|.
    path = qpath.compile_script("commands:\n  - straight: {length_m: 50}\n")
    vehicle = qpath.load_vehicle()
    sim = qpath.Simulator(path, vehicle, speed_mps=0.0, duration_s=2.0)
    while sim.step():
        pass
    assert sim.sample["delta_T"] == pytest.approx(9.80665 / -vehicle.a_z_mps2, abs=1e-9)
    assert sim.summary["max_cross_track_m"] < 1e-9


def test_simulate_and_the_simulator_fly_the_same_flight(race_track):
    vehicle = qpath.load_vehicle()
    summary, log = qpath.simulate(race_track, vehicle, speed_mps=12.0, duration_s=3.0)
    sim = qpath.Simulator(race_track, vehicle, speed_mps=12.0, duration_s=3.0)
    cross = []
    while sim.step():
        cross.append(sim.sample["cross_track_m"])
    assert sim.summary == summary
    assert len(log["t_s"]) == 301 and log["t_s"][-1] == pytest.approx(3.0)
    assert max(cross) == summary["max_cross_track_m"]
    sim.reset()
    assert sim.summary["plant_steps"] == 0


def test_pch_keeps_the_race_track_at_12_mps(race_track):
    # pathsim --compare: 0.118 m with PCH (hedge gain 4; the paper's loop: 0.452 m), 11.4 m
    # without.
    vehicle = qpath.load_vehicle()
    on, log = qpath.simulate(race_track, vehicle, speed_mps=12.0, log_rate_hz=1000.0)
    off, _ = qpath.simulate(race_track, vehicle, speed_mps=12.0, pch=False)
    paper, _ = qpath.simulate(race_track, vehicle, speed_mps=12.0, paper_loop=True)
    assert paper["max_cross_track_m"] == pytest.approx(0.4523, abs=1e-3)
    assert on["reached_end"]
    assert on["max_cross_track_m"] == pytest.approx(0.1183, abs=1e-3)
    assert off["max_cross_track_m"] > 10.0
    assert np.max(log["cross_track_m"]) == on["max_cross_track_m"]  # every plant step logged


def test_preview_flies_the_tight_flip_loop_on_the_path():
    # pathsim --preview: 0.03 m at 6 m/s (2.5 v_max), where hedging alone is 0.97 m off.
    loop = qpath.compile_script(os.path.join(SOURCE, "paths", "flip_loop.yaml"))
    vehicle = qpath.load_vehicle()
    blind, log = qpath.simulate(loop, vehicle, speed_mps=6.0, log_rate_hz=1000.0)
    ahead, _ = qpath.simulate(loop, vehicle, speed_mps=6.0, preview=True)
    assert blind["max_cross_track_m"] > 0.7
    # The rate loop's overshoot carries the tilt rate flown past the limit the commands keep.
    rate2 = log["p_radps"] ** 2 + log["q_radps"] ** 2
    limit = blind["tilt_rate_limit_radps"]
    assert limit == vehicle.body_rate_max_radps
    assert blind["max_tilt_rate_radps"] == pytest.approx(np.sqrt(rate2.max()), rel=1e-12)
    over = np.count_nonzero(rate2 > limit * limit * (1.0 + 2e-9)) / 1000.0
    assert over > 0.0 and blind["tilt_rate_over_limit_s"] == pytest.approx(over, abs=1e-9)
    assert ahead["reached_end"]
    assert ahead["max_cross_track_m"] < 0.1
    table = qpath.sweep(loop, ["speed=6"], vehicle=vehicle, preview=True, threads=1)
    assert table["max_cross_track_m"][0] == ahead["max_cross_track_m"]


def test_wind_gusts_and_turbulence_reach_the_flight(race_track):
    vehicle = qpath.load_vehicle()
    calm, _ = qpath.simulate(race_track, vehicle, speed_mps=8.0, duration_s=6.0)
    blown, gusty = qpath.simulate(race_track, vehicle, speed_mps=8.0, duration_s=6.0,
                                  wind_N_mps=(0.0, 2.0, 0.0), gusts=[(1.0, 2.0, (0.0, 4.0, 0.0))])
    assert blown["max_cross_track_m"] > 2.0 * calm["max_cross_track_m"]
    # 1 - cos gust: at its middle (2 s) the air moves at the steady 2 m/s plus its full 4 m/s.
    middle = np.argmin(np.abs(gusty["t_s"] - 2.0))
    assert gusty["wind_y_mps"][middle] == pytest.approx(6.0, abs=1e-9)
    a, log_a = qpath.simulate(race_track, vehicle, speed_mps=8.0, duration_s=3.0,
                              turbulence_sigma_mps=1.0, seed=3)
    b, log_b = qpath.simulate(race_track, vehicle, speed_mps=8.0, duration_s=3.0,
                              turbulence_sigma_mps=1.0, seed=3)
    c, _ = qpath.simulate(race_track, vehicle, speed_mps=8.0, duration_s=3.0,
                          turbulence_sigma_mps=1.0, seed=4)
    assert np.array_equal(log_a["wind_x_mps"], log_b["wind_x_mps"]) and a == b  # seeded
    assert a["max_cross_track_m"] != c["max_cross_track_m"]
    # A seed without turbulence would change nothing: refused, as pathsim --seed is.
    for fly in (lambda: qpath.simulate(race_track, vehicle, 8.0, duration_s=1.0, seed=3),
                lambda: qpath.Simulator(race_track, vehicle, 8.0, seed=3),
                lambda: qpath.sweep(race_track, ["speed=6,9"], vehicle, seed=3)):
        with pytest.raises(qpath.InputError, match="seed seeds the turbulence"):
            fly()


def test_simulator_state_is_the_plant_after_the_step(race_track):
    vehicle = qpath.load_vehicle()
    sim = qpath.Simulator(race_track, vehicle, speed_mps=6.0, duration_s=1.0)
    assert sim.step()
    x = sim.state
    assert len(x["q_NB"]) == 4 and abs(np.linalg.norm(x["q_NB"]) - 1.0) < 1e-12
    while sim.step():
        pass
    # The last step evaluated is t = 1 s, and it is not integrated past: state == sample.
    assert sim.sample["t_s"] == pytest.approx(1.0)
    assert sim.state["r_N_m"][0] == sim.sample["x_m"]


SHORT = ("commands:\n  - straight: {length_m: 15}\n  - turn: {angle_deg: 90, radius_m: 8}\n"
         "  - straight: {length_m: 15}\n")


def test_sweep_is_simulate_per_flight_in_parallel():
    track = qpath.compile_script(SHORT)
    vehicle = qpath.Vehicle()
    table = qpath.sweep(track, ["speed=6,9", "seed=1:2", "pch=on,off"], vehicle,
                        turbulence_sigma_mps=0.5, threads=2)
    assert isinstance(table["max_cross_track_m"], np.ndarray)  # numbers as numpy arrays
    assert table["flight"].tolist() == list(range(8))
    assert table["speed_mps"].tolist() == [6.0] * 4 + [9.0] * 4
    assert table["seed"][:4].tolist() == [1, 1, 2, 2]
    assert table["pch"][:2].tolist() == [True, False]
    assert all(v == pytest.approx(table["vmax_mps"][0]) for v in table["vmax_mps"])
    # Flight 5 (9 m/s, seed 1, PCH off) is simulate()'s flight with those values.
    alone, _ = qpath.simulate(track, vehicle, speed_mps=9.0, pch=False, turbulence_sigma_mps=0.5,
                              seed=1)
    assert table["max_cross_track_m"][5] == alone["max_cross_track_m"]
    assert table["plant_steps"][5] == alone["plant_steps"]
    with pytest.raises(qpath.InputError, match="turbulence"):
        qpath.sweep(track, ["seed=1:2"], vehicle)


def test_free_values_are_solved_as_pathc_solves_them():
    # The gate course's free values meet its gates and close it (pathc: 475.50 m); compiled from
    # its start values it was 492.08 m and ended 45 m from its start.
    gates = qpath.compile_script(os.path.join(SOURCE, "paths", "gate_course.yaml"))
    assert math.isclose(gates.length_m, 475.50, abs_tol=0.005)
    s = gates.samples
    start = np.array([s["x_m"][0], s["y_m"][0], s["z_m"][0]])
    end = np.array([s["x_m"][-1], s["y_m"][-1], s["z_m"][-1]])
    assert np.linalg.norm(end - start) < 1e-6
    fitted = qpath.fit(os.path.join(SOURCE, "paths", "figure_eight_free.yaml"), qpath.Vehicle(), 8.0)
    assert fitted["feasible"]
    f = fitted["path"].samples
    assert math.hypot(f["x_m"][-1] - f["x_m"][0], f["y_m"][-1] - f["y_m"][0]) < 1e-6
    with pytest.raises(qpath.InputError, match="cannot meet its constraints"):
        qpath.compile_script(
            "closed: true\ncommands:\n"
            + "".join(f"  - straight: {{length_m: {{free: [1, 2], start: 1.5}}}}\n"
                      f"  - turn: {{angle_deg: {a}, radius_m: 15}}\n"
                      f"  - straight: {{length_m: {{free: [1, 2], start: 1.5}}}}\n"
                      for a in (270, -270)))


def test_speeds_margins_and_vehicles_out_of_range_are_errors(race_track):
    # Each of these once came back "feasible" (a NaN or negative speed passes every limit).
    v = qpath.Vehicle()
    for speed in (float("nan"), -5.0, 1e160):
        with pytest.raises(qpath.InputError, match="speed"):
            qpath.check(race_track, v, speed)
    for margin in (float("nan"), -0.5, 0.995, 1.0):  # (the tools: [0, 0.99])
        with pytest.raises(qpath.InputError, match="margin"):
            qpath.check(race_track, v, 8.0, margin=margin)
        with pytest.raises(qpath.InputError, match="margin"):
            qpath.vmax(race_track, v, margin=margin)
    upside_down = qpath.Vehicle()
    upside_down.a_z_mps2 = 22.0
    for call in (lambda: qpath.check(race_track, upside_down, 8.0),
                 lambda: qpath.vmax(race_track, upside_down),
                 lambda: qpath.simulate(race_track, upside_down, 5.0)):
        with pytest.raises(qpath.InputError, match="a_z_mps2"):
            call()
    for sigma in (float("nan"), -1.0, 51.0):
        with pytest.raises(qpath.InputError, match="turbulence_sigma_mps"):
            qpath.simulate(race_track, v, 5.0, turbulence_sigma_mps=sigma)
    for laps in (0, -1, 100001):  # (pathsim --laps: [1, 100000]; Python took 200000)
        with pytest.raises(qpath.InputError, match=r"laps must be in \[1, 100000\]"):
            qpath.simulate(race_track, v, 5.0, laps=laps, duration_s=0.01)
        with pytest.raises(qpath.InputError, match=r"laps must be in \[1, 100000\]"):
            qpath.sweep(race_track, ["speed=5,6"], laps=laps)


def test_file_names_and_csv_inputs(tmp_path):
    with pytest.raises(qpath.InputError, match="missing.yaml"):
        qpath.compile_script(str(tmp_path / "missing.yaml"))
    unnamed = tmp_path / "unnamed.yaml"
    unnamed.write_text("commands:\n  - straight: {length_m: 3}\n")
    assert qpath.compile_script(str(unnamed)).name == str(unnamed)
    csv = tmp_path / "line.csv"
    header = ("l_m,x_m,y_m,z_m,qw,qx,qy,qz,tx,ty,tz,n1x,n1y,n1z,n2x,n2y,n2z,k1_1pm,k2_1pm,"
              "dk1_1pm2,dk2_1pm2,ddk1_1pm3,ddk2_1pm3,command\n")
    frame = "1,0,0,0,1,0,0,0,1,0,0,0,1,0,0,0,0,0,0,0\n"  # q, T, N1, N2, k, dk, ddk, command
    csv.write_text(header + "0,0,0,0," + frame + "1,1,0,0," + frame)
    assert qpath.compile_script(str(csv)).length_m == 1.0


def test_ctrl_c_stops_a_long_flight_and_a_sweep(race_track):
    # The flights run with the GIL released; Ctrl-C (SIGINT) stops them and raises
    # KeyboardInterrupt at once, not when a 10^6 s flight would have ended.
    import signal
    import threading
    import time
    for call in (lambda: qpath.simulate(race_track, qpath.Vehicle(), 5.0, duration_s=1e6,
                                        log_rate_hz=1.0),
                 lambda: qpath.sweep(race_track, ["speed=5,6"], laps=100000, threads=2)):
        timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
        start = time.monotonic()
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            call()
        timer.join()
        assert time.monotonic() - start < 10.0


def test_samples_are_built_once_and_read_only(race_track):
    assert race_track.samples is race_track.samples  # (was rebuilt on every access: 20 ms)
    with pytest.raises(ValueError):
        race_track.samples["x_m"][0] = 1.0


def test_a_speed_profile_from_hover_is_pathchecks_and_flies_as_pathsim(race_track):
    # As pathcheck --start-speed 0 --jerk-max 4 --profile-out and pathsim --profile-in (README:
    # 25.39 s, 0.027 m cross-track).
    vehicle = qpath.Vehicle()
    r = qpath.speed_profile(race_track, vehicle, start_speed_mps=0.0, jerk_max_mps3=4.0)
    profile = r["profile"]
    assert len(profile) == len(race_track) and profile.speed_mps[0] == 0.0
    assert r["lap_time_s"] == pytest.approx(25.39, abs=0.005)
    assert np.all(profile.speed_mps <= r["limit_speed_mps"] + 1e-9)
    assert np.max(np.abs(profile.jerk_mps3)) <= 4.0 + 1e-6
    assert qpath.check(race_track, vehicle, profile)["feasible"]
    summary, _ = qpath.simulate(race_track, vehicle, profile=profile)
    assert summary["reached_end"] and summary["max_cross_track_m"] == pytest.approx(0.027, abs=0.001)
    own = qpath.SpeedProfile([0.0, 100.0, 214.0], [3.0, 6.0, 3.0])
    assert own.speed_at(50.0) == 4.5 and own.speed_at(1e9) == 3.0
    for bad in (([0.0, 0.0], [1.0, 2.0]), ([0.0, 1.0], [1.0, -2.0]), ([0.0], [1.0, 2.0])):
        with pytest.raises(qpath.InputError):
            qpath.SpeedProfile(*bad)
    with pytest.raises(qpath.InputError, match="start"):
        qpath.speed_profile(race_track, vehicle, start_speed_mps=30.0)


def test_dryden_turbulence_as_pathsims_flag(race_track):
    vehicle = qpath.Vehicle()
    dryden, _ = qpath.simulate(race_track, vehicle, 8.0, turbulence="dryden:light", seed=3)
    again, _ = qpath.simulate(race_track, vehicle, 8.0, turbulence="dryden:light", seed=3)
    other, _ = qpath.simulate(race_track, vehicle, 8.0, turbulence="dryden:light", seed=4)
    assert dryden == again and dryden["max_cross_track_m"] != other["max_cross_track_m"]
    text, _ = qpath.simulate(race_track, vehicle, 8.0, turbulence="0.5", seed=3)
    sigma, _ = qpath.simulate(race_track, vehicle, 8.0, turbulence_sigma_mps=0.5, seed=3)
    assert text == sigma
    with pytest.raises(qpath.InputError, match="not both"):
        qpath.simulate(race_track, vehicle, 8.0, turbulence="0.5", turbulence_sigma_mps=0.5)
    with pytest.raises(qpath.InputError, match="unknown severity"):
        qpath.simulate(race_track, vehicle, 8.0, turbulence="dryden:strong")


def test_trajectory_is_pathchecks_and_keeps_its_speed(race_track, tmp_path):
    vehicle = qpath.Vehicle()
    t = qpath.trajectory(race_track, vehicle, speed_mps=6.0, rate_hz=50.0, yaw="align")
    # At a constant speed: t = l / 6 at 50 Hz and at the end, |v| = 6, unit attitudes.
    assert np.all(np.diff(t["t_s"][:-1]) == pytest.approx(0.02))
    assert t["t_s"][-1] == pytest.approx(race_track.length_m / 6.0, rel=1e-9)
    assert t["l_m"][-1] == pytest.approx(race_track.length_m, abs=1e-9)
    speed = np.hypot(np.hypot(t["vx_mps"], t["vy_mps"]), t["vz_mps"])
    assert np.max(np.abs(speed - 6.0)) < 1e-9
    norm = np.sqrt(t["qw"] ** 2 + t["qx"] ** 2 + t["qy"] ** 2 + t["qz"] ** 2)
    assert np.max(np.abs(norm - 1.0)) < 1e-12
    # The same numbers as pathcheck --trajectory FILE.csv, bit for bit (CSV numbers round-trip).
    pathcheck = os.environ.get("QPATH_PATHCHECK")
    if pathcheck:
        import subprocess
        csv = tmp_path / "trajectory.csv"
        subprocess.run([pathcheck, RACE_TRACK, "--speed", "6", "--trajectory", str(csv),
                        "--rate", "50", "--yaw", "align", "-q"], check=True,
                       stdout=subprocess.DEVNULL)
        header = csv.read_text().splitlines()[0].split(",")
        assert header == list(t.keys())
        table = np.loadtxt(csv, delimiter=",", skiprows=1)
        for i, name in enumerate(header):
            assert np.array_equal(table[:, i], t[name]), name
    profile = qpath.speed_profile(race_track, vehicle, start_speed_mps=0.0,
                                  jerk_max_mps3=4.0)["profile"]
    flown = qpath.trajectory(race_track, vehicle, profile=profile)
    assert flown["t_s"][-1] == pytest.approx(25.39, abs=0.005)  # the profile's lap time
    for bad in ({}, {"speed_mps": 6.0, "profile": profile}, {"speed_mps": 6.0, "yaw": "north"},
                {"speed_mps": 6.0, "rate_hz": 0.0}, {"speed_mps": 6.0, "rate_hz": float("nan")}):
        with pytest.raises(qpath.InputError):
            qpath.trajectory(race_track, vehicle, **bad)


def test_speed_profile_options_out_of_range_are_errors(race_track):
    # Unchecked, a jerk limit of 0 crashed the interpreter, 1e-9 did not end, a NaN margin gave
    # 40 m/s everywhere, a start speed of -1 a profile of -1 m/s (seeded draws of bad values).
    import random
    rng = random.Random(2412)
    v = qpath.Vehicle()
    nan, inf = float("nan"), float("inf")
    bad = {"jerk_max_mps3": [0.0, -1.0, 1e-9, nan, inf, 2e6],
           "accel_max_mps2": [0.0, -2.0, nan, inf, 2e3],
           "margin": [-0.5, 1.0, nan, inf],
           "speed_max_mps": [0.0, -1.0, nan, inf, 1e9],
           "start_speed_mps": [-1.0, nan, inf, 2e3],
           "end_speed_mps": [-1.0, nan, -inf]}
    words = {"jerk_max_mps3": "jerk limit", "accel_max_mps2": "acceleration limit",
             "margin": "margin", "speed_max_mps": "speed cap", "start_speed_mps": "start speed",
             "end_speed_mps": "end speed"}
    for _ in range(24):
        name = rng.choice(sorted(bad))
        value = rng.choice(bad[name])
        with pytest.raises(qpath.InputError, match="speed profile: .*" + words[name]):
            qpath.speed_profile(race_track, v, **{name: value})
    # The jerk limit's averaging window 2 a / j is at most 100 s: 0.04 m/s^3 at 2 m/s^2.
    with pytest.raises(qpath.InputError, match="window of at most 100 s"):
        qpath.speed_profile(race_track, v, jerk_max_mps3=0.039)
    ok = qpath.speed_profile(race_track, v, jerk_max_mps3=0.04)
    assert ok["min_speed_mps"] > 0.0 and ok["profile"].speed_mps.max() <= 40.0


def test_trajectory_refuses_a_speed_that_never_moves(race_track):
    # It said "the speed profile stops at l = 0.000 m" for NaN and -5 m/s.
    for speed in (float("nan"), -5.0, float("inf"), 1e9):
        with pytest.raises(qpath.InputError, match=r"trajectory: expected a speed in \[0, 1000\]"):
            qpath.trajectory(race_track, qpath.Vehicle(), speed_mps=speed)


def _read_table(csv_path):
    """A sweep table as (header, rows of texts), the '#' lines dropped."""
    lines = [line for line in csv_path.read_text().splitlines() if not line.startswith("#")]
    return lines[0].split(","), [line.split(",") for line in lines[1:]]


def _same_value(text, value):
    """Whether a table's text is the Python column's value, exactly."""
    if isinstance(value, (bool, np.bool_)):
        return text in ("on", "1") if value else text in ("off", "0")
    if isinstance(value, str):
        return text == value
    return float(text) == value  # (the table writes shortest round-trip numbers)


def test_sweep_is_pathsims_bit_for_bit_with_a_turbulence_axis_and_a_seed(tmp_path):
    # qpath.sweep flew every flight of a turbulence axis with seed 1 whatever seed it was given.
    pathsim = os.environ.get("QPATH_PATHSIM")
    if not pathsim:
        pytest.skip("QPATH_PATHSIM (the pathsim binary) not set")
    import subprocess
    script = tmp_path / "short.yaml"
    script.write_text(SHORT)
    track = qpath.compile_script(str(script))
    for flags, kwargs in (
            (["--speed", "10", "--seed", "9"], {"speed_mps": 10.0, "seed": 9}),
            (["--seed", "9223372036854775809"], {"seed": 2**63 + 1}),
            (["--pch", "off", "--seed", "3"], {"pch": False, "seed": 3})):
        csv = tmp_path / "sweep.csv"
        subprocess.run([pathsim, str(script), "-q", "-o", str(csv), "--sweep",
                        "turbulence=0:0.6:0.3", "--jobs", "2"] + flags, check=True)
        header, rows = _read_table(csv)
        table = qpath.sweep(track, ["turbulence=0:0.6:0.3"], threads=2, **kwargs)
        assert list(table) == header  # speed_mps and pch too, as pathsim's columns
        assert len(rows) == 3
        for i, row in enumerate(rows):
            for name, text in zip(header, row):
                assert _same_value(text, table[name][i]), (flags, i, name, text, table[name][i])
    # The seed matters: another seed flies other flights.
    nine = qpath.sweep(track, ["turbulence=0.3"], speed_mps=10.0, seed=9)
    one = qpath.sweep(track, ["turbulence=0.3"], speed_mps=10.0, seed=1)
    assert nine["max_cross_track_m"][0] != one["max_cross_track_m"][0]
    alone, _ = qpath.simulate(track, qpath.Vehicle(), 10.0, turbulence_sigma_mps=0.3, seed=9)
    assert nine["max_cross_track_m"][0] == alone["max_cross_track_m"]


def test_sweep_columns_are_pathsims_and_replaced_settings_are_errors():
    track = qpath.compile_script(SHORT)
    table = qpath.sweep(track, ["seed=9999999999999999999,9223372036854775808"],
                        turbulence_sigma_mps=0.2)
    assert list(table)[:4] == ["flight", "speed_mps", "pch", "seed"]
    assert table["speed_mps"].tolist() == [5.0, 5.0] and table["pch"].tolist() == [True, True]
    assert table["seed"].dtype == np.uint64  # (was float64 from 2^63 on)
    assert table["seed"].tolist() == [9999999999999999999, 2**63]
    # An axis replaces its setting; giving both is an error, as pathsim's exit 2.
    for axis, kwargs in (("speed=6,7", {"speed_mps": 8.0}), ("pch=on,off", {"pch": True}),
                         ("wind=0,1,0", {"wind_N_mps": (1.0, 0.0, 0.0)}),
                         ("gust=none", {"gusts": []}), ("seed=1:2", {"seed": 3}),
                         ("vehicle=" + os.path.join(SOURCE, "share", "vehicles", "racer.yaml"),
                          {"vehicle": qpath.Vehicle()})):
        name = next(iter(kwargs))
        with pytest.raises(qpath.InputError, match=f"replaces {name}"):
            qpath.sweep(track, [axis], turbulence_sigma_mps=0.2, **kwargs)
    with pytest.raises(qpath.InputError, match="at most 4096 threads"):
        qpath.sweep(track, ["speed=6,7"], threads=100000)  # (was taken: a thread per flight)
    profile = qpath.SpeedProfile([0.0, track.length_m], [4.0, 4.0])
    with pytest.raises(qpath.InputError, match="speed_mps.*profile"):
        qpath.simulate(track, qpath.Vehicle(), speed_mps=12.0, profile=profile)
    flown, _ = qpath.simulate(track, qpath.Vehicle(), profile=profile)
    assert 3.9 < flown["max_reference_speed_mps"] <= 4.0  # the profile's, not the default 5 m/s


def test_simulator_sample_before_the_first_step_is_its_docstring():
    sim = qpath.Simulator(qpath.compile_script(SHORT), qpath.Vehicle())
    sample = sim.sample
    assert sample["qw"] == 1.0 and "qw = 1" in type(sim).sample.__doc__
    assert all(value == 0.0 for name, value in sample.items() if name != "qw"), sample
