// pathcheck end to end: exit codes, reports on stderr, CSV outputs, script or path CSV input.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <sys/wait.h>
#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "qpath/io/csv/feasibility_csv.hpp"
#include "qpath/io/yaml/script_yaml.hpp"

namespace {

const std::string kTool = QPATH_BINARY_DIR "/apps/pathcheck";
const std::string kSource = QPATH_SOURCE_DIR;
const std::string kHummingbird = kSource + "/share/vehicles/hummingbird.yaml";
const std::string kTrack = kSource + "/paths/race_track.yaml";

struct Run {
  int code = -1;
  std::string err;
};

// Runs program with arguments (shell syntax); stderr is captured, stdout discarded.
Run run_program(const std::string& program, const std::string& args) {
  // One file per process: ctest runs the test cases of this program in parallel.
  const std::string err_file = std::string(QPATH_BINARY_DIR) + "/pathcheck_cli_stderr_" +
                               std::to_string(::getpid()) + ".txt";
  const std::string command = program + " " + args + " > /dev/null 2> " + err_file;
  const int status = std::system(command.c_str());
  Run r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = qpath::read_text_file(err_file);
  std::remove(err_file.c_str());
  return r;
}

// Runs pathcheck with arguments (shell syntax).
Run run(const std::string& args) {
  return run_program(kTool, args);
}

// Largest feasible speed from the --vmax report ("v_max 9.3965 m/s").
double vmax_of(const std::string& err) {
  const auto at = err.find("  v_max ");
  REQUIRE(at != std::string::npos);
  return std::stod(err.substr(at + 8));
}

}  // namespace

TEST_CASE("pathcheck: --vmax, and 0.95 / 1.05 v_max feasible / infeasible", "[pathcheck]") {
  const Run vmax = run(kTrack + " --vehicle " + kHummingbird + " --vmax --verbose");
  INFO(vmax.err);
  CHECK(vmax.code == 0);
  CHECK_THAT(vmax.err, Catch::Contains("bound by thrust_max"));
  CHECK_THAT(vmax.err, Catch::Contains("Ceres Solver Report"));
  const double v = vmax_of(vmax.err);
  CHECK(v == Approx(9.3965).epsilon(1e-4));
  const Run slow =
      run(kTrack + " --vehicle " + kHummingbird + " --speed " + std::to_string(0.95 * v));
  CHECK(slow.code == 0);
  CHECK_THAT(slow.err, Catch::Contains("FEASIBLE"));
  const Run fast =
      run(kTrack + " --vehicle " + kHummingbird + " --speed " + std::to_string(1.05 * v));
  INFO(fast.err);
  CHECK(fast.code == 1);
  CHECK_THAT(fast.err, Catch::Contains("INFEASIBLE"));
  // The worst place names arclength, command index, name, script line, limit and amount.
  CHECK_THAT(fast.err, Catch::Contains("thrust_max  l = "));
  CHECK_THAT(fast.err, Catch::Contains("command 1 (turn, " + kTrack + ":14:5)"));
  CHECK_THAT(fast.err, Catch::Contains("over by "));
}

TEST_CASE("pathcheck: vertical loop intervals with the aerobatic vehicle", "[pathcheck]") {
  const Run r = run(kSource + "/tests/data/vertical_loop.yaml --vehicle " + kSource +
                    "/tests/data/aerobatic_vehicle.yaml --vmax");
  INFO(r.err);
  CHECK(r.code == 0);
  CHECK_THAT(r.err, Catch::Contains("] u ["));  // two intervals
  CHECK_THAT(r.err, Catch::Contains("feasible again from"));
}

TEST_CASE("pathcheck: path CSV from stdin, -o requirements, --profile", "[pathcheck]") {
  const std::string dir = QPATH_BINARY_DIR;
  const std::string csv = dir + "/pathcheck_cli_track.csv";
  const std::string pathc = dir + "/apps/pathc";
  REQUIRE(std::system((pathc + " " + kTrack + " -q -o " + csv).c_str()) == 0);
  const std::string req = dir + "/pathcheck_cli_req.csv";
  const Run r = run("- --vehicle " + kHummingbird + " --speed 8 -o " + req + " < " + csv);
  INFO(r.err);
  CHECK(r.code == 0);
  const std::string text = qpath::read_text_file(req);
  CHECK(text.rfind(qpath::requirements_csv_header() + "\n", 0) == 0);
  CHECK(std::count(text.begin(), text.end(), '\n') == 21427);  // header + samples
  // A speed profile, read back by --profile-in.
  const std::string prof = dir + "/pathcheck_cli_profile.csv";
  const Run p =
      run(kTrack + " --vehicle " + kHummingbird + " --profile " + prof + " --accel-max 2");
  INFO(p.err);
  CHECK(p.code == 0);
  CHECK(qpath::read_text_file(prof).rfind("l_m,speed_mps\n", 0) == 0);
  const Run back = run(kTrack + " --vehicle " + kHummingbird + " --profile-in " + prof);
  INFO(back.err);
  CHECK(back.code == 0);
  CHECK_THAT(back.err, Catch::Contains("FEASIBLE"));
  // The check names the profile, how it is flown and its time, the one --profile-out reported.
  std::smatch out_time, in_time;
  REQUIRE(std::regex_search(p.err, out_time, std::regex("time ([0-9.]+) s")));
  REQUIRE(std::regex_search(back.err, in_time, std::regex("([0-9.]+) s as flown\\)")));
  CHECK(in_time[1] == out_time[1]);
  CHECK_THAT(back.err, Catch::Contains("check at speed profile " + prof +
                                       " (v^2 linear between its points, 9.396 to 9.847 m/s, "));
}

TEST_CASE("pathcheck: a script checked streamed is the held path's check, byte for byte",
          "[pathcheck]") {
  // A script at one speed is streamed (pathcheck never holds the path). With --vmax too, or as
  // a path CSV from pathc, the path is held. The requirements and the check are the same.
  const std::string dir = QPATH_BINARY_DIR;
  const std::string pid = std::to_string(::getpid());
  const std::string script = kSource + "/paths/mixed_3d.yaml";
  const std::string csv = dir + "/pathcheck_cli_mixed_" + pid + ".csv";
  REQUIRE(std::system((dir + "/apps/pathc " + script + " -q -o " + csv).c_str()) == 0);
  const std::string streamed = dir + "/pathcheck_cli_streamed_" + pid + ".csv";
  const std::string held = dir + "/pathcheck_cli_held_" + pid + ".csv";
  const std::string from_csv = dir + "/pathcheck_cli_from_csv_" + pid + ".csv";
  const Run a = run(script + " --speed 7 --margin 0.05 -o " + streamed);
  const Run b = run(script + " --speed 7 --margin 0.05 --vmax -o " + held);
  const Run c = run(csv + " --speed 7 --margin 0.05 -o " + from_csv);
  INFO(a.err << b.err);
  CHECK(a.code == 1);
  CHECK(b.code == 1);
  CHECK(c.code == 1);
  CHECK(qpath::read_text_file(streamed) == qpath::read_text_file(held));
  CHECK(qpath::read_text_file(streamed) == qpath::read_text_file(from_csv));
  const auto check_part = [](const std::string& err) { return err.substr(err.find("check at")); };
  CHECK(check_part(a.err) == check_part(b.err));
  CHECK_THAT(a.err, Catch::Contains("command 7 (turn, " + script));  // labels from the script
  CHECK_THAT(a.err, Catch::Contains("pathcheck: mixed_3d (408.17 m, 11 commands)"));
  for (const std::string& f : {csv, streamed, held, from_csv}) std::remove(f.c_str());
}

TEST_CASE("pathcheck and pathsim solve a script's free values, as pathc does", "[pathcheck]") {
  // They once compiled a script with free values from its start values: the gate course they
  // checked and flew was 492.08 m long and missed its gates, where pathc's is 475.50 m.
  const std::string dir = QPATH_BINARY_DIR;
  const std::string pid = std::to_string(::getpid());
  const std::string script = kSource + "/paths/gate_course.yaml";
  const std::string csv = dir + "/pathcheck_cli_gates_" + pid + ".csv";
  REQUIRE(std::system((dir + "/apps/pathc " + script + " -q -o " + csv).c_str()) == 0);
  const std::string from_script = dir + "/pathcheck_cli_gates_script_" + pid + ".csv";
  const std::string from_csv = dir + "/pathcheck_cli_gates_csv_" + pid + ".csv";
  const std::string streamed = dir + "/pathcheck_cli_gates_streamed_" + pid + ".csv";
  const Run a = run(script + " --speed 6 --vmax -o " + from_script);
  const Run b = run(csv + " --speed 6 --vmax -o " + from_csv);
  const Run c = run(script + " --speed 6 -o " + streamed);
  INFO(a.err << b.err << c.err);
  CHECK(a.code == 0);
  CHECK(c.code == 0);
  CHECK_THAT(a.err, Catch::Contains("gate_course (475.50 m, 34 commands)"));
  CHECK(qpath::read_text_file(from_script) == qpath::read_text_file(from_csv));
  CHECK(qpath::read_text_file(streamed) == qpath::read_text_file(from_csv));
  CHECK(vmax_of(a.err) == vmax_of(b.err));
  const Run sim = run_program(dir + "/apps/pathsim", script + " --speed 5 -o /dev/null");
  CHECK(sim.code == 0);
  CHECK_THAT(sim.err, Catch::Contains("gate_course (475.50 m, closed, 1 lap)"));
  // Constraints its free values cannot meet: an error (pathc writes the path it gets to).
  const std::string tight = dir + "/pathcheck_cli_tight_" + pid + ".yaml";
  {
    std::ofstream f(tight);
    f << "name: tight\nclosed: true\ncommands:\n"
         "  - straight: {length_m: {free: [1, 2], start: 1.5}}\n"
         "  - turn: {angle_deg: 270, radius_m: 15}\n"
         "  - straight: {length_m: {free: [1, 2], start: 1.5}}\n"
         "  - straight: {length_m: {free: [1, 2], start: 1.5}}\n"
         "  - turn: {angle_deg: -270, radius_m: 15}\n"
         "  - straight: {length_m: {free: [1, 2], start: 1.5}}\n";
  }
  const Run bad = run(tight + " --vmax");
  CHECK(bad.code == 2);
  CHECK_THAT(bad.err, Catch::Contains("tight: its free values cannot meet its constraints"));
  CHECK_THAT(bad.err, Catch::Contains(tight + ":2:"));  // at `closed:`
  for (const std::string& f : {csv, from_script, from_csv, streamed, tight}) std::remove(f.c_str());
}

TEST_CASE("pathcheck --profile-out: a profile that stops or never reaches the end says so, exit 1",
          "[pathcheck]") {
  // A margin no speed keeps (hover needs about 45 % of the thrust): exit 1 without a word why; a
  // path of two samples from rest to rest: all speeds 0, time inf, exit 0.
  const std::string dir = QPATH_BINARY_DIR;
  const std::string prof = dir + "/pathcheck_cli_stops_" + std::to_string(::getpid()) + ".csv";
  const Run margin = run(kTrack + " --profile-out " + prof + " --margin 0.9");
  CHECK(margin.code == 1);
  CHECK_THAT(margin.err, Catch::Contains("INFEASIBLE: the profile stops at l = 0.00 m, where no "
                                         "speed keeps every limit with the margin of 90 %"));
  const std::string tiny = dir + "/pathcheck_cli_tiny_" + std::to_string(::getpid()) + ".yaml";
  {
    std::ofstream out(tiny);
    out << "commands:\n  - straight: {length_m: 0.01}\n";
  }
  const Run two = run(tiny + " --profile-out " + prof + " --start-speed 0 --end-speed 0");
  CHECK(two.code == 1);
  CHECK_THAT(two.err, Catch::Contains("the profile never reaches the end: from rest to rest over "
                                      "one sample interval it cannot move"));
  // Three samples move (0.02 m: 1.2 s from hover to hover with the jerk limit).
  {
    std::ofstream out(tiny);
    out << "commands:\n  - straight: {length_m: 0.02}\n";
  }
  CHECK(run(tiny + " --profile-out " + prof + " --start-speed 0 --end-speed 0 --jerk-max 4").code ==
        0);
  std::remove(prof.c_str());
  std::remove(tiny.c_str());
}

TEST_CASE("pathcheck: --trajectory from hover with --jerk-max, and its errors", "[pathcheck]") {
  const std::string dir = QPATH_BINARY_DIR;
  const std::string pid = std::to_string(::getpid());
  const std::string traj = dir + "/pathcheck_cli_trajectory_" + pid + ".csv";
  const std::string prof = dir + "/pathcheck_cli_jerk_profile_" + pid + ".csv";
  const Run r = run(kTrack + " --profile-out " + prof + " --start-speed 0 --jerk-max 4" +
                    " --trajectory " + traj + " --rate 50 --yaw align");
  INFO(r.err);
  CHECK(r.code == 0);
  CHECK_THAT(r.err, Catch::Contains("jerk <= 4 m/s^3"));
  CHECK_THAT(r.err, Catch::Contains("at the largest constant speed: 22.801 s"));
  CHECK_THAT(r.err, Catch::Contains("trajectory: 1271 samples at 50 Hz, 25.390 s"));
  CHECK(qpath::read_text_file(prof).rfind("l_m,speed_mps,accel_mps2,jerk_mps3\n", 0) == 0);
  const std::string text = qpath::read_text_file(traj);
  CHECK(text.rfind("t_s,l_m,l_dot_mps,x_m,y_m,z_m,vx_mps,", 0) == 0);
  CHECK(std::count(text.begin(), text.end(), '\n') == 1272);  // header + samples
  // The profile read back gives the same trajectory, byte for byte.
  const std::string again = dir + "/pathcheck_cli_trajectory_again_" + pid + ".csv";
  CHECK(run(kTrack + " --profile-in " + prof + " --trajectory " + again + " --rate 50 --yaw align")
            .code == 0);
  CHECK(qpath::read_text_file(again) == text);
  // No motion, or one that stops: exit 2, and the file from before is left as it was.
  const Run none = run(kTrack + " --vmax --trajectory " + traj);
  CHECK(none.code == 2);
  CHECK_THAT(none.err, Catch::Contains("--trajectory needs a motion"));
  const Run stopped = run(kTrack + " --speed 0 --trajectory " + traj);
  CHECK(stopped.code == 2);
  CHECK_THAT(stopped.err, Catch::Contains("the speed profile stops at l = 0.000 m"));
  CHECK(qpath::read_text_file(traj) == text);
  CHECK(run(kTrack + " --speed 8 --trajectory " + traj + " --rate 0").code == 2);
  // A mission needs its origin; a bad origin is named.
  const std::string plan = dir + "/pathcheck_cli_mission_" + pid + ".plan";
  const Run no_origin = run(kTrack + " --speed 8 --trajectory " + plan);
  CHECK(no_origin.code == 2);
  CHECK_THAT(no_origin.err, Catch::Contains("needs --origin LAT,LON,ALT"));
  CHECK(run(kTrack + " --speed 8 --trajectory " + plan + " --origin 47,8").code == 2);
  // and an origin is for a mission only (it was ignored with a CSV).
  const Run csv_origin = run(kTrack + " --speed 8 --trajectory " + traj + " --origin 47,8,400");
  CHECK(csv_origin.code == 2);
  CHECK_THAT(csv_origin.err, Catch::Contains("--origin places a mission"));
  const Run mission =
      run(kTrack + " --speed 8 --trajectory " + plan + " --origin 47.3977,8.5456,488");
  INFO(mission.err);
  CHECK(mission.code == 0);
  CHECK_THAT(mission.err, Catch::Contains("mission: a takeoff and 39 waypoints"));
  // (the time at the speeds it sets, which the speed step holds over legs, and the flight's)
  CHECK_THAT(
      mission.err,
      Catch::Contains(", 26.755 s at its set speeds (the trajectory: 26.781 s); written to"));
  CHECK(qpath::read_text_file(plan).rfind("{\n  \"fileType\": \"Plan\"", 0) == 0);
  // A mission is timed from its profile, not sampled in time (--rate is not one of its flags):
  // 2.4 days at 1 mm/s would be 1.1e7 samples at the trajectory's 50 Hz.
  const Run slow =
      run(kTrack + " --speed 0.001 --trajectory " + plan + " --origin 47.3977,8.5456,488");
  CHECK(slow.code == 0);
  CHECK_THAT(slow.err, Catch::Contains("39 waypoints (legs <= 10 m, within 0.1 m of the path), "
                                       "214040.831 s at its set speeds (the trajectory: "
                                       "214247.780 s)"));
  std::remove(plan.c_str());
  for (const std::string& f : {traj, prof, again}) std::remove(f.c_str());
}

TEST_CASE("pathcheck: an INFEASIBLE run writes no trajectory or mission unless asked to",
          "[pathcheck]") {
  // A trajectory or mission is what a vehicle flies: an infeasible run replaced the file there
  // with one (exit 1, "written to"), which could be uploaded as if checked.
  const std::string base =
      std::string(QPATH_BINARY_DIR) + "/pathcheck_cli_infeasible_" + std::to_string(::getpid());
  const std::string traj = base + ".csv", plan = base + ".plan", bag = base + ".mcap";
  const std::string prof = base + "_profile.csv";
  const std::string kept = "the file from before\n";
  const std::string origin = " --origin 47.3977,8.5456,488";
  const auto put = [&kept](const std::string& file) { std::ofstream(file) << kept; };
  for (const std::string& target : {traj, plan, bag}) {
    put(target);
    const std::string where = target == plan ? origin : "";
    const Run over = run(kTrack + " --speed 9.5 --trajectory " + target + where);
    INFO(over.err);
    CHECK(over.code == 1);
    CHECK_THAT(over.err,
               Catch::Contains(std::string(target == plan ? "mission" : "trajectory") +
                               ": NOT written to " + target + ": this run is INFEASIBLE"));
    CHECK(qpath::read_text_file(target) == kept);
    // Asked to, it is written (still exit 1).
    const Run forced =
        run(kTrack + " --speed 9.5 --trajectory " + target + where + " --write-infeasible");
    CHECK(forced.code == 1);
    CHECK_THAT(forced.err, Catch::Contains("written to " + target));
    CHECK(qpath::read_text_file(target) != kept);
    // A feasible run writes it, as always.
    put(target);
    CHECK(run(kTrack + " --speed 8 --trajectory " + target + where).code == 0);
    CHECK(qpath::read_text_file(target) != kept);
  }
  // A profile without --jerk-max, flown exactly as written by a trajectory (no eq 18 smooths its
  // switches there), is INFEASIBLE: exit 1 (0 before), the profile written, not the trajectory.
  put(traj);
  const Run unplanned =
      run(kTrack + " --start-speed 0 --profile-out " + prof + " --trajectory " + traj);
  INFO(unplanned.err);
  CHECK(unplanned.code == 1);
  CHECK_THAT(unplanned.err, Catch::Contains("it is INFEASIBLE: thrust_rate over by"));
  CHECK_THAT(unplanned.err, Catch::Contains("trajectory: NOT written to " + traj));
  CHECK(qpath::read_text_file(traj) == kept);
  CHECK(qpath::read_text_file(prof).rfind("l_m,speed_mps\n", 0) == 0);
  // The flag without a trajectory would do nothing: refused.
  CHECK(run(kTrack + " --speed 9.5 --write-infeasible").code == 2);
  for (const std::string& f : {traj, plan, bag, prof}) std::remove(f.c_str());
}

TEST_CASE("pathcheck: usage and input errors exit 2", "[pathcheck]") {
  // Numbers that are not numbers, or beyond anything that flies, never pass as FEASIBLE.
  for (const char* flags : {"--speed nan", "--speed 1e155", "--vmax --speed-max 1e308",
                            "--vmax --speed-max nan", "--speed 5 --margin nan"}) {
    INFO(flags);
    const Run r = run(kTrack + " --vehicle " + kHummingbird + " " + flags);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains("expected a number in ["));
  }
  CHECK(run(kTrack + " --vehicle " + kHummingbird).code == 2);  // nothing to do
  const Run built_in = run(kTrack + " --speed 5");  // no --vehicle: the built-in paper's vehicle
  CHECK(built_in.code == 0);
  CHECK_THAT(built_in.err, Catch::Contains("vehicle hummingbird (built in)"));
  CHECK(run(kTrack + " --vehicle " + kHummingbird + " --speed -3").code == 2);
  const Run bad_vehicle =
      run(kTrack + " --vehicle " + kSource + "/tests/data/level_turn.yaml --speed 5");
  CHECK(bad_vehicle.code == 2);
  CHECK_THAT(bad_vehicle.err, Catch::Contains("level_turn.yaml:"));
  CHECK_THAT(bad_vehicle.err, Catch::Contains("unknown key"));
  const Run bad_script = run(kHummingbird + " --vehicle " + kHummingbird + " --speed 5");
  CHECK(bad_script.code == 2);
  CHECK_THAT(bad_script.err, Catch::Contains("hummingbird.yaml:"));
}

TEST_CASE("pathcheck: flags the run would ignore are refused", "[pathcheck]") {
  struct Case {
    std::string flags, message;
  };
  for (const Case& c : {
           Case{"--speed 8 --jerk-max 2", "--jerk-max shapes the speed profile"},
           Case{"--speed 8 --start-speed 0", "expected --profile-out FILE"},
           Case{"--speed 8 --speed-max 5", "expected --profile-out FILE or --vmax"},
           Case{"--speed 8 -v", "expected --vmax"},
           Case{"--vmax --worst 3", "--worst lists the worst places of a check"},
           Case{"--profile-out p.csv --worst 3", "--profile-out with --jerk-max"},
           Case{"--speed 8 --worst 3 -q", "--worst lists the worst places in the report"},
           Case{"--speed 8 --rate 10", "--rate shapes a sampled trajectory"},
           Case{"--speed 8 --trajectory x.plan --origin 47,8,400 --yaw align",
                "a mission's waypoints carry neither"},
           Case{"--speed 8 --trajectory x.csv --chord-tolerance 1", "--chord-tolerance shapes"},
           Case{"--speed 8 --trajectory-format plan", "expected --trajectory FILE"},
           Case{"--speed 8 --trajectory x.mcap --encoding json", "is CDR always"},
           Case{"--speed 8 --trajectory x.mcap --format mcap", "expected -o FILE"},
           Case{"--speed 8 --compression lz4", "or --trajectory FILE.mcap (a ROS 2 bag)"},
           Case{"--speed 8 --trajectory x.csv --format mcap", "expected -o FILE"},
           Case{"--speed 8 -o x.csv --chunk-size 100", "--chunk-size is for MCAP output"},
       }) {
    INFO(c.flags);
    const Run r = run(kTrack + " " + c.flags);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains(c.message));
  }
  // A jerk-limited plan is checked: its worst places are listed where it falls short.
  const std::string plan =
      std::string(QPATH_BINARY_DIR) + "/pathcheck_cli_plan_" + std::to_string(::getpid()) + ".csv";
  CHECK(run(kTrack + " --profile-out " + plan + " --jerk-max 4 --worst 2").code == 0);
  const std::string flip = kSource + "/paths/flip_loop.yaml --profile-out " + plan +
                           " --start-speed 0 --accel-max 8 --jerk-max 500 --worst ";
  const Run one = run(flip + "1"), three = run(flip + "3");
  CHECK(one.code == 1);  // (INFEASIBLE after the rounds: 9.7 rad/s on its first straight)
  // (The flag is heard: one place and "... and 1 more", or both of the plan's places.)
  CHECK_THAT(one.err, Catch::Contains("... and 1 more"));
  CHECK_THAT(three.err, !Catch::Contains("more"));
  std::remove(plan.c_str());
  // --step is for scripts: a path CSV has its samples.
  const std::string path_csv =
      std::string(QPATH_BINARY_DIR) + "/pathcheck_cli_track_" + std::to_string(::getpid()) + ".csv";
  REQUIRE(std::system((QPATH_BINARY_DIR "/apps/pathc -q " + kTrack + " -o " + path_csv).c_str()) ==
          0);
  const Run csv = run(path_csv + " --speed 8 --step 0.1");
  std::remove(path_csv.c_str());
  CHECK(csv.code == 2);
  CHECK_THAT(csv.err, Catch::Contains("--step spaces the samples of a script"));
}

TEST_CASE("pathcheck: --profile-out's verdict is its own --profile-in check's", "[pathcheck]") {
  // A jerk-limited profile was written with exit 0 while its own --profile-in check said
  // INFEASIBLE (the flip loop at J = 60: tilt rate 4.016 vs 3.5 rad/s), and the check used
  // finite differences of v(l), not the plan's accel_mps2, jerk_mps3 that the trajectory flies
  // (the race track from hover at J = 100: FEASIBLE, flown with 5.1 rad/s at t = 0).
  const std::string dir = QPATH_BINARY_DIR;
  const std::string pid = std::to_string(::getpid());
  const std::string prof = dir + "/pathcheck_cli_verdict_" + pid + ".csv";
  for (const std::string& args :
       {kSource + "/paths/flip_loop.yaml --jerk-max 60",
        kSource + "/paths/vertical_loop.yaml --jerk-max 30 --accel-max 1 --start-speed 0",
        kTrack + " --start-speed 0 --jerk-max 100"}) {
    INFO(args);
    const Run out = run(args + " --profile-out " + prof);
    INFO(out.err);
    const std::string path = args.substr(0, args.find(' '));
    const Run in = run(path + " --profile-in " + prof);
    INFO(in.err);
    CHECK((out.code == 0 || out.code == 1));
    CHECK(out.code == in.code);
    if (out.code == 1) {
      CHECK_THAT(out.err, Catch::Contains("INFEASIBLE"));
      CHECK_THAT(out.err, Catch::Contains("written anyway, for inspection"));
    } else {
      CHECK_THAT(in.err, Catch::Contains("  FEASIBLE"));
    }
  }
  std::remove(prof.c_str());
}

TEST_CASE("pathcheck: a profile without --jerk-max says when it is infeasible as written",
          "[pathcheck]") {
  // From hover without a jerk limit, the profile was written with exit 0 and nothing said, while
  // its own --profile-in check said INFEASIBLE (thrust rate over by 369 %): the switches of its
  // acceleration. It is still written (pathsim's eq 18 smooths them), with a note.
  const std::string prof =
      std::string(QPATH_BINARY_DIR) + "/pathcheck_cli_note_" + std::to_string(::getpid()) + ".csv";
  const Run from_hover = run(kTrack + " --start-speed 0 --profile-out " + prof);
  INFO(from_hover.err);
  CHECK(from_hover.code == 0);
  CHECK_THAT(from_hover.err, Catch::Contains("flown exactly as written (as --profile-in checks it) "
                                             "it is INFEASIBLE: thrust_rate over by"));
  const Run in = run(kTrack + " --profile-in " + prof);
  CHECK(in.code == 1);
  // Planned, or feasible as written: no note.
  for (const std::string& args : {std::string(" --start-speed 0 --jerk-max 4"), std::string()}) {
    const Run quiet = run(kTrack + args + " --profile-out " + prof);
    INFO(args << "\n" << quiet.err);
    CHECK(quiet.code == 0);
    CHECK(quiet.err.find("note: without --jerk-max") == std::string::npos);
  }
  std::remove(prof.c_str());
}

TEST_CASE("pathcheck: a mission refuses a takeoff below home and legs under its acceptance",
          "[pathcheck]") {
  const std::string dir = QPATH_BINARY_DIR, pid = std::to_string(::getpid());
  const std::string plan = dir + "/pathcheck_cli_below_" + pid + ".plan";
  const std::string wpl = dir + "/pathcheck_cli_below_" + pid + ".waypoints";
  const std::string below = dir + "/pathcheck_cli_below_" + pid + ".yaml";
  const std::string dips = dir + "/pathcheck_cli_dips_" + pid + ".yaml";
  const std::string origin = " --origin 47.3977,8.5456,488";
  // (z > 0 in NED: 5 m under home at the start; the second starts 2 m up and dives under it.)
  const std::string commands =
      "commands:\n  - straight: {length_m: 30}\n  - climb: {to_deg: -20, radius_m: 20}\n"
      "  - straight: {length_m: 20}\n  - climb: {to_deg: 0, radius_m: 20}\n";
  {
    std::ofstream(below) << "name: below\nstart: {position_m: [100, 50, 5], heading_deg: 90}\n"
                         << commands;
    std::ofstream(dips) << "name: dips\nstart: {position_m: [0, 0, -2], heading_deg: 90}\n"
                        << commands;
  }
  const Run refused = run(below + " --speed 3 --trajectory " + plan + origin);
  CHECK(refused.code == 2);
  CHECK_THAT(refused.err, Catch::Contains("below home"));
  CHECK_FALSE(std::ifstream(plan).good());  // (nothing written)
  const Run warned = run(dips + " --speed 3 -q --trajectory " + plan + origin);
  CHECK(warned.code == 0);
  CHECK_THAT(warned.err, Catch::Contains("warning:") && Catch::Contains("below home"));
  // Legs shorter than the acceptance radius would be skipped.
  const Run spacing =
      run(kTrack + " --speed 8 --trajectory " + plan + origin + " --waypoint-spacing 0.5");
  CHECK(spacing.code == 2);
  CHECK_THAT(spacing.err, Catch::Contains("acceptance radius, 1 m"));
  CHECK(
      run(kTrack + " --speed 8 -q --trajectory " + plan + origin + " --waypoint-spacing 1").code ==
      0);
  // The unset yaw is NaN in WPL as it is null in the .plan (a 0 would be north to PX4).
  REQUIRE(run(kTrack + " --speed 8 -q --trajectory " + wpl + origin).code == 0);
  const std::string text = qpath::read_text_file(wpl);
  CHECK_THAT(text, Catch::Contains("\t22\t0\t0\t0\tNaN\t"));
  CHECK_THAT(qpath::read_text_file(plan), Catch::Contains("\"command\": 16, \"frame\": 3, "
                                                          "\"params\": [0, 1, 0, null,"));
  // Either projection; --mission-projection is a mission's flag only.
  CHECK(run(kTrack + " --speed 8 -q --trajectory " + plan + origin + " --mission-projection px4")
            .code == 0);
  CHECK(run(kTrack + " --speed 8 -q --trajectory /dev/null --mission-projection px4").code == 2);
  for (const std::string& f : {plan, wpl, below, dips}) std::remove(f.c_str());
}

TEST_CASE("pathcheck: a jerk limit whose window is absurd is refused before the path is read",
          "[pathcheck]") {
  // --accel-max 1000 --jerk-max 0.001 (each within its flag's range) averaged over 2e6 s and did
  // not end; the bound is the library's (validate_speed_profile_options), 2 a / j <= 100 s.
  const std::string out = std::string(QPATH_BINARY_DIR) + "/pathcheck_window_profile.csv";
  const Run slow = run(kTrack + " --profile-out " + out + " --accel-max 1000 --jerk-max 0.001");
  CHECK(slow.code == 2);
  CHECK_THAT(slow.err, Catch::Contains("a window of at most 100 s") &&
                           Catch::Contains("a jerk limit of at least 20 m/s^3"));
  const Run missing =
      run(kSource + "/paths/missing.yaml --profile-out " + out + " --accel-max 2 --jerk-max 0.02");
  CHECK(missing.code == 2);
  CHECK_THAT(missing.err, Catch::Contains("window"));  // (not the missing file: refused first)
  const Run edge = run(kTrack + " --profile-out " + out + " --accel-max 2 --jerk-max 0.04 -q");
  CHECK(edge.code == 0);
  std::remove(out.c_str());
}
