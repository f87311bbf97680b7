// The interactive design session: the script vocabulary line by line, undo, set, and checks.
#include <catch2/catch.hpp>

#include <fmt/format.h>

#include "path_test_support.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/io/yaml/vehicle_yaml.hpp"
#include "qpath/path/design_session.hpp"
#include "qpath/path/path_constraints.hpp"

using namespace qpath;

TEST_CASE("command_line_to_yaml: the short form becomes the script's YAML") {
  CHECK(command_line_to_yaml("straight 40") == "{straight: {length_m: 40}}");
  CHECK(command_line_to_yaml("turn -90 axis 0 1 0 radius 15 ramp 2") ==
        "{turn: {angle_deg: -90, axis: [0, 1, 0], radius_m: 15, ramp_m: 2}}");
  CHECK(command_line_to_yaml("climb to 0 kmax 0.05") == "{climb: {to_deg: 0, kmax_1pm: 0.05}}");
  CHECK(command_line_to_yaml("helix 720 radius 20") ==
        "{helix: {angle_deg: 720, cylinder_radius_m: 20}}");
  CHECK(command_line_to_yaml("turn: {angle_deg: 9}") == "turn: {angle_deg: 9}");
  CHECK_THROWS_WITH(command_line_to_yaml("jump 3"),
                    "unknown command 'jump'; type 'help' for the list");
  CHECK_THROWS_WITH(command_line_to_yaml("turn 90 axis 0 1"), "'axis' needs 3 values after it");
  // A stray value, or one that is not finite, is named as such (they read "'nan' needs 1 value",
  // "'extra' needs 1 value" and "'12'...").
  CHECK_THROWS_WITH(command_line_to_yaml("turn 90 12"),
                    "turn: unexpected value '12'; expected KEY VALUE pairs after its angle_deg");
  CHECK(command_line_to_yaml("straight nan") == "{straight: {length_m: nan}}");  // (refused there)
  CHECK_THROWS_WITH(command_line_to_yaml("straight 5 extra"), "'extra' needs 1 value after it");
}

TEST_CASE("DesignSession: commands build the same path as the script") {
  DesignSession session(Script{});
  CHECK(session.handle("straight 30").ok);
  CHECK(session.handle("turn 180 radius 15").ok);
  CHECK(session.handle("straight 60").ok);
  CHECK(session.handle("turn: {angle_deg: 180, radius_m: 15}").ok);
  const SessionReply last = session.handle("straight 30");
  CHECK(last.ok);
  CHECK(last.text.find("length 214.248 m") != std::string::npos);
  const Path from_file = generate_path(load_script(test::source_path("paths/race_track.yaml")));
  REQUIRE(session.path().samples.size() == from_file.samples.size());
  // The race track file uses omega_n 1 as the session does; the end poses agree.
  CHECK((session.path().samples.back().r_N.head<2>() - from_file.samples.back().r_N.head<2>())
            .norm() < 1e-9);
}

TEST_CASE("DesignSession: a bad line is rejected and leaves the path untouched") {
  DesignSession session(Script{});
  REQUIRE(session.handle("straight 10").ok);
  const std::size_t samples = session.path().samples.size();
  for (const char* bad : {"straight -3", "turn 90 lenght 3", "jump", "turn 0", "turn 90 axis 1 0 0",
                          "set radius -1", "set speed x", "save", "turn 10 radius 10 ramp 5"}) {
    INFO(bad);
    const SessionReply reply = session.handle(bad);
    CHECK_FALSE(reply.ok);
    CHECK(reply.text.rfind("error: ", 0) == 0);
    CHECK(session.script().commands.size() == 1);
    CHECK(session.path().samples.size() == samples);
  }
  CHECK(session.handle("turn 90 axis 1 0 0").text ==
        "error: turn axis is parallel to the direction of flight at l = 10.000 m; expected an "
        "axis with a part perpendicular to the direction\n");
}

TEST_CASE("DesignSession: a change past the sample limit is rejected, as pathc's would be") {
  SessionCheck limits;
  limits.max_samples = 5001;  // 50 m at 1 cm
  DesignSession session(Script{}, limits);
  REQUIRE(session.handle("straight 50").ok);
  CHECK(session.path().samples.size() == 5001);
  for (const char* bad : {"straight 0.02", "set step 0.005", "turn 90 radius 10"}) {
    INFO(bad);
    const SessionReply reply = session.handle(bad);
    CHECK_FALSE(reply.ok);
    CHECK(reply.text.find("more than the limit of 5001") != std::string::npos);
    CHECK(session.script().commands.size() == 1);
    CHECK(session.path().samples.size() == 5001);
  }
  // The solve and the fit build their paths under the same limit.
  CHECK(session.handle("free 0 length 10 60").ok);
  CHECK(session.handle("end 60 0 0").text.find("more than the limit of 5001") != std::string::npos);
}

TEST_CASE("DesignSession: undo, set and list") {
  DesignSession session(Script{});
  CHECK_FALSE(session.handle("undo").ok);
  session.handle("straight 10");
  session.handle("turn 90");
  CHECK(session.handle("list").text.find("1  l =   10.000 ..   25.708 m  turn:") !=
        std::string::npos);
  CHECK(session.handle("set radius 20").ok);
  CHECK(session.script().defaults.kmax_1pm == 1.0 / 20.0);
  CHECK(session.path().length_m() == Approx(10.0 + 10.0 * M_PI).epsilon(1e-12));
  CHECK(session.handle("undo").ok);
  CHECK(session.path().length_m() == Approx(10.0 + 5.0 * M_PI).epsilon(1e-12));
  CHECK(session.handle("undo").ok);
  CHECK(session.script().commands.size() == 1);
  CHECK(session.handle("quit").action == SessionAction::kQuit);
  CHECK(session.handle("save out.yaml").action == SessionAction::kSave);
  CHECK(session.handle("save out.yaml").argument == "out.yaml");
  CHECK(session.handle("help").text.find("undo") != std::string::npos);
}

TEST_CASE("DesignSession: with a vehicle and a speed it reports feasibility and v_max") {
  DesignSession session(Script{}, {Vehicle{}, 12.0});
  const SessionReply reply = session.handle("straight 50");
  // Level flight at 12 m/s needs more than full thrust with c_d = 2 (v_max = 9.85 m/s).
  CHECK(reply.text.find("at 12 m/s on hummingbird: INFEASIBLE (thrust_max") != std::string::npos);
  CHECK(reply.text.find("max design velocity 9.85 m/s") != std::string::npos);
  CHECK(session.handle("set speed 9").text.find("at 9 m/s on hummingbird: feasible") !=
        std::string::npos);
}

TEST_CASE("DesignSession: 'fit last' adopts the room the command before leaves it") {
  // A turn straight into a climb at 9.46 m/s (racer): the climb can only be fitted where the
  // turn leaves it room, so 'fit last' takes the turn's values too (it took the climb's alone,
  // and the session's own check then said INFEASIBLE).
  DesignSession session(
      parse_script("start: {heading_deg: 31.27}\n"
                   "commands:\n"
                   "  - straight: {length_m: 9.303}\n"
                   "  - turn: {angle_deg: 10.61, radius_m: 38.84, ramp_m: 0.499}\n"
                   "  - straight: {length_m: 1.042}\n"
                   "  - turn: {angle_deg: -18.18, axis: [-0.0311, -0.0281, 1], "
                   "radius_m: 24.78, omega_n_1pm: 0.5892}\n"
                   "  - straight: {length_m: 3.208}\n"
                   "  - turn: {angle_deg: -180, radius_m: 40.24, omega_n_1pm: 2.675}\n",
                   "room.yaml"),
      {load_vehicle(std::string(QPATH_SOURCE_DIR) + "/share/vehicles/racer.yaml"), 9.4619});
  REQUIRE(session.handle("fit").ok);
  REQUIRE(session.handle("climb by 10.73 radius 6.497").ok);
  const SessionReply reply = session.handle("fit last");
  INFO(reply.text);
  CHECK(reply.text.find("leaves command 6 room") != std::string::npos);
  CHECK(reply.text.find("at 9.4619 m/s on racer: feasible") != std::string::npos);
}

TEST_CASE("DesignSession: 'fit last' reports the path it adopts, the commands before as they are") {
  // The report was the whole fit's (command 1 refitted, another end) while only the last
  // command's values were taken.
  DesignSession session(Script{}, {Vehicle{}, 7.0});
  for (const char* line : {"straight 40", "turn 90", "turn -90"}) REQUIRE(session.handle(line).ok);
  const Script before = session.script();
  const SessionReply reply = session.handle("fit last");
  REQUIRE(reply.ok);
  INFO(reply.text);
  for (std::size_t i = 0; i + 1 < before.commands.size(); ++i) {
    CHECK(session.script().commands[i].overrides.kmax_1pm == before.commands[i].overrides.kmax_1pm);
    CHECK(session.script().commands[i].overrides.omega_n_1pm ==
          before.commands[i].overrides.omega_n_1pm);
  }
  CHECK(session.script().commands.back().overrides.kmax_1pm != std::nullopt);
  CHECK(reply.text.find("command 1 turn (<input>:2): worst margin") != std::string::npos);
  CHECK(reply.text.find("not fitted: kept as it is") != std::string::npos);
  const Eigen::Vector3d end = session.path().samples.back().r_N;
  CHECK(reply.text.find(fmt::format("end of the fitted path: [{:.6f}, {:.6f}, {:.6f}] m", end.x(),
                                    end.y(), end.z())) != std::string::npos);
}

TEST_CASE("DesignSession: what it saves compiles to the identical path") {
  DesignSession session(Script{});
  for (const char* line : {"set omega_n 1.7", "straight 12.5", "turn 77 axis 0.2 1 0.3 ramp 1.5",
                           "climb by 5", "helix -300 radius 14", "climb to 0 radius 30"}) {
    REQUIRE(session.handle(line).ok);
  }
  const Path again = generate_path(parse_script(format_script(session.script()), "saved.yaml"));
  REQUIRE(again.samples.size() == session.path().samples.size());
  for (std::size_t i = 0; i < again.samples.size(); ++i) {
    REQUIRE(again.samples[i].r_N == session.path().samples[i].r_N);
  }
}

TEST_CASE("DesignSession: fit sets the curvature limits for the speed, undo takes it back") {
  DesignSession session(Script{}, {Vehicle{}, 8.0, 0.1});
  CHECK_FALSE(session.handle("fit").ok);  // nothing yet
  session.handle("straight 20");
  session.handle("turn 90 radius 30");
  session.handle("straight 20");
  session.handle("turn 90 radius 30");
  const SessionReply fitted = session.handle("fit last");
  CHECK(fitted.ok);
  CHECK(fitted.text.find("fit for 8 m/s with margin 10 %") != std::string::npos);
  const auto kmax = [&](int i) { return *session.script().commands[i].overrides.kmax_1pm; };
  CHECK(kmax(1) == 1.0 / 30.0);  // as typed: only the last turn was fitted
  CHECK(kmax(3) > 1.0 / 30.0);   // 8 m/s allows a tighter turn than 30 m radius
  CHECK(session.handle("fit").ok);
  CHECK(kmax(1) > 1.0 / 30.0);
  CHECK(session.handle("set speed 8").text.find("feasible") != std::string::npos);
  CHECK(session.handle("undo").ok);
  CHECK(kmax(1) == 1.0 / 30.0);
  DesignSession no_speed(Script{}, {Vehicle{}, std::nullopt});
  no_speed.handle("turn 90");
  CHECK(no_speed.handle("fit").text.rfind("error: fit needs a speed", 0) == 0);
}

namespace {

// A session with a short open path of known values: 20 m north, a right turn of 90 deg with
// radius 20 m, 30 m east.
DesignSession known_path_session() {
  DesignSession session(Script{});
  for (const char* line : {"straight 20", "turn 90 radius 20", "straight 30"}) {
    REQUIRE(session.handle(line).ok);
  }
  return session;
}

// A gate line through the path's point at l with its direction, exact to the last digit.
std::string gate_at(const Path& path, double l_m, double tolerance_m) {
  const PathSample s = path.at(l_m);
  const Eigen::Vector3d t = s.T();
  return fmt::format("gate {} {} {} direction {} {} {} tolerance {}", s.r_N.x(), s.r_N.y(),
                     s.r_N.z(), t.x(), t.y(), t.z(), tolerance_m);
}

double value_of(const DesignSession& session, std::size_t command, const std::string& key) {
  return free_value(session.script().commands[command], key);
}

}  // namespace

TEST_CASE("DesignSession: a gate pinned on a known path solves the free values back to it") {
  DesignSession session = known_path_session();
  const std::string gate = gate_at(session.path(), session.path().length_m() - 10.0, 1e-6);
  REQUIRE(session.handle("free 0 length 10 40 start 25").ok);
  const SessionReply freed = session.handle("free 1 angle 45 135 start 80");
  REQUIRE(freed.ok);
  CHECK(freed.text.find("+ command 1: turn: {angle_deg: {free: [45, 135], start: 80}") !=
        std::string::npos);
  CHECK(session.script().free_count() == 2);
  CHECK(value_of(session, 1, "angle_deg") == 80.0);  // no gate yet: nothing solved
  CHECK(session.handle("list").text.find("length_m: {free: [10, 40], start: 25}") !=
        std::string::npos);

  const SessionReply solved = session.handle(gate);
  REQUIRE(solved.ok);
  INFO(solved.text);
  CHECK(solved.text.find("2 free values, 2 equations") != std::string::npos);
  CHECK(solved.text.find(": SOLVED") != std::string::npos);
  CHECK(solved.text.find("constraints: 2 of 2 met") != std::string::npos);
  CHECK(value_of(session, 0, "length_m") == Approx(20.0).margin(1e-6));
  CHECK(value_of(session, 1, "angle_deg") == Approx(90.0).margin(1e-6));
  CHECK(session.script().free_count() == 2);  // the ranges stay: it can be solved again
  const std::vector<ConstraintResidual> residuals =
      constraint_residuals(session.script(), session.path());
  REQUIRE(residuals.size() == 2);
  for (const ConstraintResidual& r : residuals) CHECK(r.error() <= r.tolerance);
  const std::string listed = session.handle("gates").text;
  CHECK(listed.find("gate 1 position at l = ") != std::string::npos);
  CHECK(listed.find("gate 1 direction at l = ") != std::string::npos);
  CHECK(listed.find("NOT MET") == std::string::npos);
  CHECK(session.handle("solve").text.find(": SOLVED") != std::string::npos);  // again, at once

  // The saved script keeps the free ranges and the gate and is the very path.
  const Script saved = parse_script(format_script(session.script(), true), "saved.yaml");
  CHECK(saved.free_count() == 2);
  CHECK(saved.gates.size() == 1);
  const Path again = generate_path(saved);
  REQUIRE(again.samples.size() == session.path().samples.size());
  CHECK(again.samples.back().r_N == session.path().samples.back().r_N);

  // undo takes back the solve (one change), then the gate with its solve.
  REQUIRE(session.handle("undo").ok);
  CHECK(session.script().gates.size() == 1);
  REQUIRE(session.handle("undo").ok);
  CHECK(session.script().gates.empty());
  CHECK(value_of(session, 0, "length_m") == 25.0);
  CHECK(value_of(session, 1, "angle_deg") == 80.0);

  // fix (or free ... off) makes a number of it again, at its value.
  REQUIRE(session.handle("fix 0 length").ok);
  CHECK(session.script().commands[0].free.empty());
  CHECK(value_of(session, 0, "length_m") == 25.0);
  REQUIRE(session.handle("free 1 angle off").ok);
  CHECK(session.script().free_count() == 0);
}

TEST_CASE("DesignSession: an end pose and the curvature limit as free values") {
  DesignSession session = known_path_session();
  const Eigen::Vector3d end = session.path().samples.back().r_N;
  REQUIRE(session.handle("free 0 length 5 50 start 12").ok);
  REQUIRE(session.handle("free 2 length 5 50 start 41").ok);
  const SessionReply solved =
      session.handle(fmt::format("end {} {} {}", end.x(), end.y(), end.z()));
  REQUIRE(solved.ok);
  INFO(solved.text);
  CHECK(solved.text.find(": SOLVED") != std::string::npos);
  CHECK(value_of(session, 0, "length_m") == Approx(20.0).margin(1e-6));
  CHECK(value_of(session, 2, "length_m") == Approx(30.0).margin(1e-6));
  CHECK(session.handle("end off").ok);
  CHECK_FALSE(session.script().end.any());
  // The turn's radius, free from its value now (20 m), written as a radius.
  const SessionReply radius = session.handle("free 1 radius 10 30");
  REQUIRE(radius.ok);
  CHECK(radius.text.find("radius_m: {free: [10, 30], start: 20}") != std::string::npos);
  // kmax is the same number: freeing it replaces the radius's range.
  REQUIRE(session.handle("free 1 kmax 0.04 0.08").ok);
  REQUIRE(session.script().commands[1].free.size() == 1);
  CHECK(session.script().commands[1].free[0].key == "kmax_1pm");
  CHECK(session.handle("close on").ok);
  CHECK(session.script().closed);
  CHECK(session.handle("close off").ok);
  CHECK_FALSE(session.script().closed);
}

TEST_CASE("DesignSession: a change the free values cannot be solved for is kept, and says so") {
  DesignSession session = known_path_session();
  const std::string gate = gate_at(session.path(), session.path().length_m() - 10.0, 1e-6);
  REQUIRE(session.handle("free 1 angle 45 135 start 80").ok);
  // One free value, two equations (across the path and its heading, both the angle's): ill-posed.
  const SessionReply reply = session.handle(gate);
  CHECK(reply.ok);
  CHECK(reply.text.find("NOT SOLVED: ") != std::string::npos);
  CHECK(session.script().gates.size() == 1);
  CHECK(value_of(session, 1, "angle_deg") == 80.0);
  CHECK(reply.text.find("constraints: 0 of 2 met; furthest off: gate 1") != std::string::npos);
  // A gate out of reach of the ranges: the values reached are kept, NOT SOLVED.
  REQUIRE(session.handle("free 0 length 10 40 start 25").ok);
  REQUIRE(session.handle("gate remove 1").ok);
  const SessionReply far = session.handle("gate 500 500 0");
  CHECK(far.ok);
  CHECK(far.text.find("NOT SOLVED") != std::string::npos);
  CHECK(far.text.find("AT BOUND") != std::string::npos);
  CHECK(session.script().gates.size() == 1);
}

TEST_CASE("DesignSession: bad free, gate, end and solve lines say what was expected") {
  DesignSession session = known_path_session();
  REQUIRE(session.handle("free 2 length 10 40").ok);
  const std::string before = format_script(session.script(), true);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"free 3 length 1 2", "expected a command number from 0 to 2, got '3'"},
      {"free -1 length 1 2", "expected a command number from 0 to 2, got '-1'"},
      {"free 0 length 40 10", "expected MIN <= MAX for the free length_m, got [40, 10]"},
      {"free 0 angle 1 2", "expected length for command 0 (straight), got 'angle'"},
      {"free 1 length 1 2",
       "expected angle, radius, kmax for command 1 (turn), got 'length'"},
      {"free 0 length 30 40", "expected start within [30, 40], got 20"},
      {"free 0 length 10 40 start 50", "expected start within [10, 40], got 50"},
      {"free 0 length 0 40", "expected a length in (0, 1e7] m for the free length_m, got 0"},
      {"free 1 angle -10 100",
       "expected a free range of angle_deg on one side of 0, got [-10, 100]"},
      {"free 0 length 1 x", "expected a number for MAX, got 'x'"},
      {"free 0 length", "usage: free N KEY MIN MAX [start V], free N KEY off, or fix N KEY"},
      {"fix 0 length", "length_m of command 0 is not free"},
      {"gate 1 2",
       "usage: gate X Y Z [heading DEG | direction DX DY DZ] [tolerance M], or "
       "gate remove K"},
      {"gate 1 2 3 heading 9 direction 1 0 0", "give either direction or heading_deg, not both"},
      {"gate 1 2 3 tolerance", "'tolerance' needs 1 value after it"},
      {"gate remove 1", "there are no gates yet"},
      {"end off", "there is no end pose to remove"},
      {"end climb 95", "climb_deg"},
      {"close maybe", "usage: close on | off"},
      {"solve fit", "solve fit needs a speed"},
      {"solve now", "usage: solve [fit]"},
  };
  for (const auto& [line, message] : cases) {
    INFO(line);
    const SessionReply reply = session.handle(line);
    CHECK_FALSE(reply.ok);
    CHECK(reply.text.rfind("error: ", 0) == 0);
    CHECK(reply.text.find(message) != std::string::npos);
    CHECK(format_script(session.script(), true) == before);
  }
  // Nothing went on the undo stack: one undo takes back the free value, the next the straight.
  REQUIRE(session.handle("undo").ok);
  CHECK(session.script().free_count() == 0);
  REQUIRE(session.handle("undo").ok);
  CHECK(session.script().commands.size() == 2);
  CHECK(session.handle("solve").text ==
        "error: nothing to solve: expected free values ('free N KEY MIN MAX') and something to "
        "meet ('gate', 'end' or 'close on')\n");
  CHECK(DesignSession(Script{}).handle("free 0 length 1 2").text ==
        "error: there are no commands yet\n");
}

TEST_CASE("DesignSession: a turn at the end says where it settles") {
  DesignSession session(Script{});
  const SessionReply turn = session.handle("turn 90 radius 15");
  REQUIRE(turn.ok);
  CHECK(turn.text.find("heading 82.36 deg") != std::string::npos);  // the filter's lag
  CHECK(turn.text.find("still turning at the end: settles at heading 90.00 deg, climb 0.00 deg") !=
        std::string::npos);
  const SessionReply climb = session.handle("climb by 10");
  CHECK(climb.text.find("settles at heading 90.00 deg, climb 10.00 deg") != std::string::npos);
  const SessionReply straight = session.handle("straight 60");
  CHECK(straight.text.find("still turning") == std::string::npos);
  const SessionReply undone = session.handle("undo");
  CHECK(undone.text.find("settles at heading 90.00 deg, climb 10.00 deg") != std::string::npos);
  // Due south is 180, never -180 (headings are in (-180, 180]).
  DesignSession back(Script{});
  const SessionReply half = back.handle("turn 180 radius 15");
  CHECK(half.text.find("settles at heading 180.00 deg") != std::string::npos);
  CHECK(back.handle("straight 60").text.find("heading 180.00 deg") != std::string::npos);
}
