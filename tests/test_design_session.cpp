// The interactive design session: the script vocabulary line by line, undo, set, and checks.
#include <catch2/catch.hpp>

#include "path_test_support.hpp"
#include "qpath/design_session.hpp"
#include "qpath/io/script_yaml.hpp"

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
  CHECK_THROWS_WITH(command_line_to_yaml("turn 90 axis 0 1"), "'axis' needs 3 values");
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
