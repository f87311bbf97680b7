// pathsim command line: summaries, --compare, logs (byte-identical for equal inputs and seed),
// path CSV on stdin, exit code 2 with a message on bad input.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include "qpath/io/csv/sim_log_csv.hpp"
#include "qpath/io/output_file.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "tool_runner.hpp"

using qpath::test::run_tool;
using qpath::test::tool;

namespace {

std::string src(const std::string& relative) {
  return std::string(QPATH_SOURCE_DIR) + "/" + relative;
}

std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("qpath_sim_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

// The number after a label in a summary on stderr (NaN if the label is missing).
double summary_value(const std::string& text, const std::string& label) {
  const std::size_t at = text.find(label);
  if (at == std::string::npos) return std::nan("");
  return std::stod(text.substr(at + label.size()));
}

}  // namespace

TEST_CASE("pathsim: --compare prints both summaries side by side", "[sim]") {
  const auto r =
      run_tool(tool("pathsim") + " " + src("paths/race_track.yaml") + " --speed 12 --compare");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("PCH on") != std::string::npos);
  CHECK(r.err.find("PCH off") != std::string::npos);
  CHECK(r.err.find("max cross-track") != std::string::npos);
  CHECK(r.err.find("thrust saturated") != std::string::npos);
}

TEST_CASE("pathsim: the log has the documented header and is byte-identical per seed", "[sim]") {
  const std::string a = temp("a.csv"), b = temp("b.csv"), c = temp("c.csv");
  const std::string args = fmt::format(" {}", src("paths/race_track.yaml")) +
                           " --speed 9 --turbulence 1:40 --gust 3:2:0,5,0 --duration 8 -q -o ";
  REQUIRE(run_tool(tool("pathsim") + args + a + " --seed 3").exit_code == 0);
  REQUIRE(run_tool(tool("pathsim") + args + b + " --seed 3").exit_code == 0);
  REQUIRE(run_tool(tool("pathsim") + args + c + " --seed 4").exit_code == 0);
  const std::string ta = qpath::read_text_file(a), tb = qpath::read_text_file(b);
  CHECK(ta == tb);
  CHECK(ta != qpath::read_text_file(c));
  CHECK(ta.substr(0, ta.find('\n')) == qpath::sim_log_csv_header());
  CHECK(ta.rfind("t_s,lap,l_m,ldot_mps,", 0) == 0);
  // 8 s at the default 100 Hz log rate: 801 rows plus the header.
  CHECK(std::count(ta.begin(), ta.end(), '\n') == 802);
  for (const auto& f : {a, b, c}) std::filesystem::remove(f);
}

TEST_CASE("pathsim: a path CSV from pathc on standard input", "[sim]") {
  const std::string csv = temp("track.csv");
  REQUIRE(run_tool(fmt::format("{} {} -q -o {}", tool("pathc"), src("paths/race_track.yaml"), csv))
              .exit_code == 0);
  const auto r = run_tool(tool("pathsim") + " - --speed 8 --laps 2", qpath::read_text_file(csv));
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("reached the end") != std::string::npos);
  std::filesystem::remove(csv);
}

TEST_CASE("pathsim: speed profile, speed steps, vehicle file and --compare logs", "[sim]") {
  const std::string profile = temp("profile.csv"), on = temp("on.csv"), off = temp("off.csv");
  {
    qpath::OutputFile out(profile);
    out.write("l_m,speed_mps\n0,4\n100,6\n214.3,6\n");
    out.commit();
  }
  const std::string track = fmt::format(" {}", src("paths/race_track.yaml"));
  auto r = run_tool(tool("pathsim") + track + " --schedule " + profile + " -o " + on);
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(summary_value(r.err, "max reference speed") == Approx(6.0).margin(1e-3));
  CHECK(r.err.find("note: the profile runs") == std::string::npos);  // it covers the path
  // A profile that stops short of the path's end is flown at its last speed, and says so.
  r = run_tool(tool("pathsim") + track + " --profile-in - -o /dev/null",
               "l_m,speed_mps\n0,4\n100,6\n");
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("note: the profile runs from l = 0 to 100 m") != std::string::npos);
  r = run_tool(tool("pathsim") + track + " --speed-steps 0:3,5:7 --duration 20");
  CHECK(r.exit_code == 0);
  CHECK(summary_value(r.err, "max reference speed") == Approx(7.0).margin(1e-3));
  r = run_tool(fmt::format("{}{} --vehicle {} --speed 12 --compare -o {} --output-off {} -q",
                           tool("pathsim"), track, src("share/vehicles/hummingbird.yaml"), on,
                           off));
  CHECK(r.exit_code == 0);
  const std::string ton = qpath::read_text_file(on), toff = qpath::read_text_file(off);
  CHECK(ton.rfind("t_s,", 0) == 0);
  CHECK(toff.rfind("t_s,", 0) == 0);
  CHECK(ton != toff);
  for (const auto& f : {profile, on, off}) std::filesystem::remove(f);
}

TEST_CASE("pathsim: bad input exits 2 with a message", "[sim]") {
  const std::string track = fmt::format(" {}", src("paths/race_track.yaml"));
  struct Case {
    std::string args, message;
  };
  for (const Case& c :
       {Case{track + " --wind 1,2", "--wind"}, Case{track + " --gust 1:0:0,5,0", "duration"},
        Case{track + " --speed-steps 5:1,2:3", "times must increase"},
        Case{track + " --control-rate 300", "control rate"},
        Case{fmt::format(" {} --laps 2", src("tests/data/sim_short_straight.yaml")), "closed path"},
        Case{track + " --pch maybe", "pch"},
        Case{track + " --speed 5 --speed-steps 0:3", "excludes"},
        Case{track + " --hedge thrust,wings", "--hedge: expected thrust, rates, motor"},
        Case{track + " --hedge rates,rates", "given twice"},
        Case{track + " --paper-loop --wind-estimator on", "excludes"},
        Case{track + " --limit-thrust-rate --no-limit-thrust-rate", "excludes"},
        Case{track + " --wind-estimator maybe", "wind-estimator"},
        Case{track + " --turbulence dryden:stormy", "unknown severity"},
        Case{track + " --preview-jerk-max 8", "requires --preview"},
        Case{track + " --preview --preview-margin 1", "--preview-margin"},
        Case{" /nonexistent/path.yaml", "nonexistent"},
        // Flags the flight would ignore.
        Case{track + " --seed 3", "--seed seeds the turbulence"},
        Case{track + " --compare --pch off", "--pch is set by --compare"},
        Case{track + " --pch off --hedge-gain 2", "--hedge-gain shapes pseudo control hedging"},
        Case{track + " --pch off --two-sided-hedging", "--two-sided-hedging shapes"},
        Case{track + " -j 2", "--jobs is only meaningful with --sweep"},
        Case{track + " --log-rate 10", "--log-rate sets a log's rows per second; expected -o"},
        Case{track + " --format mcap", "--format chooses the output's format"},
        Case{track + " --encoding json -o x.csv", "--encoding is for MCAP output"},
        Case{track + " --compare --chunk-size 100 -o x.csv --output-off y.csv", "--chunk-size is"},
        Case{" --envelope-of t.csv --envelope e.csv --speed 3", "--speed is not used by"}}) {
    const auto r = run_tool(tool("pathsim") + c.args + " -q");
    INFO(c.args << "\n" << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(c.message) != std::string::npos);
  }
}

TEST_CASE("pathsim: the paper's loop, the wind estimate in the log", "[sim]") {
  const std::string track = fmt::format("{} {}", tool("pathsim"), src("paths/race_track.yaml"));
  // --paper-loop flies the paper's figures: 0.452 m with PCH, 11.450 m without.
  const auto paper = run_tool(track + " --speed 12 --compare --paper-loop");
  INFO(paper.err);
  REQUIRE(paper.exit_code == 0);
  CHECK(paper.err.find("max cross-track           0.452     11.450 m") != std::string::npos);
  // In a steady 3 m/s wind the logged estimate converges to it; in the paper's loop it is zero.
  const std::string log = temp("wind_est.csv"), paper_log = temp("wind_est_paper.csv");
  REQUIRE(run_tool(track + " --speed 6 --wind 0,3,0 --duration 10 -q -o " + log).exit_code == 0);
  REQUIRE(run_tool(track + " --speed 6 --wind 0,3,0 --duration 10 -q --paper-loop -o " + paper_log)
              .exit_code == 0);
  const auto last_row = [](const std::string& file) {
    const std::string text = qpath::read_text_file(file);
    const std::size_t end = text.find_last_of('\n', text.size() - 2);
    std::vector<double> row;
    std::size_t at = end + 1;
    while (at < text.size()) {
      std::size_t used = 0;
      row.push_back(std::stod(text.substr(at), &used));
      at += used + 1;
    }
    return row;
  };
  const auto& columns = qpath::sim_log_columns();
  const auto column = [&](const char* name) {
    return static_cast<std::size_t>(std::find(columns.begin(), columns.end(), name) -
                                    columns.begin());
  };
  const std::vector<double> row = last_row(log), paper_row = last_row(paper_log);
  REQUIRE(row.size() == columns.size());
  CHECK(row[column("wind_est_x_mps")] == Approx(0.0).margin(1e-3));
  CHECK(row[column("wind_est_y_mps")] == Approx(3.0).margin(1e-3));
  CHECK(row[column("wind_est_z_mps")] == Approx(0.0).margin(1e-3));
  CHECK(paper_row[column("wind_est_y_mps")] == 0.0);
  std::filesystem::remove(log);
  std::filesystem::remove(paper_log);
}

TEST_CASE("pathsim: --preview flies the tight flip loop at 6 m/s on the path", "[sim]") {
  const std::string loop =
      fmt::format("{} {} --speed 6", tool("pathsim"), src("paths/flip_loop.yaml"));
  const auto blind = run_tool(loop);
  const auto previewed = run_tool(loop + " --preview --compare");
  INFO(blind.err << previewed.err);
  REQUIRE(blind.exit_code == 0);
  REQUIRE(previewed.exit_code == 0);
  CHECK(previewed.err.find("previewed: at most 2.431 to 6.000 m/s") != std::string::npos);
  // Hedging alone: 0.97 m (the rate limit binds over the top); the preview: 0.03 m, PCH or not.
  CHECK(summary_value(blind.err, "max cross-track") > 0.7);
  const std::size_t at = previewed.err.find("max cross-track");
  REQUIRE(at != std::string::npos);
  std::size_t used = 0;
  const double on = std::stod(previewed.err.substr(at + 15), &used);
  const double off = std::stod(previewed.err.substr(at + 15 + used));
  CHECK(on < 0.1);
  CHECK(off < 0.1);
}

TEST_CASE("pathsim: without a log any plant rate flies; with one the log rate must divide it",
          "[sim]") {
  const std::string flight = fmt::format(" {} --plant-rate 150 --control-rate 150 --duration 1 -q",
                                         src("paths/circle.yaml"));
  CHECK(run_tool(tool("pathsim") + flight).exit_code == 0);
  const auto logged = run_tool(tool("pathsim") + flight + " -o /dev/null");
  CHECK(logged.exit_code == 2);
  CHECK_THAT(logged.err, Catch::Contains("log rate must divide the plant rate (150 Hz)"));
  CHECK(run_tool(tool("pathsim") + flight + " -o /dev/null --log-rate 50").exit_code == 0);
}

TEST_CASE("pathsim: a flight that does not get there exits 1 and says why") {
  const std::string circle = std::string(QPATH_SOURCE_DIR) + "/paths/circle.yaml";
  // The time limit cuts the flight.
  const auto capped = run_tool(tool("pathsim") + " " + circle + " --speed 5 --max-duration 5");
  CHECK(capped.exit_code == 1);
  CHECK(capped.err.find("stopped at the time limit of 5 s") != std::string::npos);
  // A wind the vehicle cannot fly against blows it away from the path until it is 1000 m off.
  // (Vehicles too fast for the plant step, whose state stopped being a number, are refused at
  // the start now: test_simulator.)
  const auto blown = run_tool(tool("pathsim") + " " + circle + " --wind 100,0,0");
  INFO(blown.err);
  CHECK(blown.exit_code == 1);
  CHECK(blown.err.find("did NOT reach the end") != std::string::npos);
  CHECK(blown.err.find("diverged at t = ") != std::string::npos);
  CHECK(blown.err.find("1000.01 m off the path (more than 1000 m)") != std::string::npos);
  CHECK(blown.err.find("nan") == std::string::npos);
  // The reference arrives and the vehicle, beyond its thrust without hedging, is left behind.
  const auto behind = run_tool(tool("pathsim") + " " + src("paths/race_track.yaml") +
                               " --speed 12 --pch off --wind 0,10,0");
  CHECK(behind.exit_code == 1);
  CHECK(behind.err.find("but the vehicle flew only") != std::string::npos);  // and why
  // On a closed path the end is the start: a vehicle that cannot turn (body rates of 1e-6
  // rad/s) hovered there while the reference went round, and "reached the end" (exit 0).
  const std::string stuck = std::string(QPATH_BINARY_DIR) + "/sim_cli_stuck_vehicle.yaml";
  {
    std::string text = qpath::read_text_file(src("share/vehicles/hummingbird.yaml"));
    const std::string key = "body_rate_max_radps: 3.5";
    REQUIRE(text.find(key) != std::string::npos);
    text.replace(text.find(key), key.size(), "body_rate_max_radps: 0.000001");
    std::ofstream(stuck) << text;
  }
  const auto hovered = run_tool(tool("pathsim") + " " + circle + " --vehicle " + stuck);
  INFO(hovered.err);
  CHECK(hovered.exit_code == 1);
  CHECK(hovered.err.find("the vehicle flew only 0.00 m of the 125.66 m") != std::string::npos);
  std::remove(stuck.c_str());
  // A fixed duration flown without a stop is fine, and says how far it got.
  const auto timed = run_tool(tool("pathsim") + " " + circle + " --duration 3");
  CHECK(timed.exit_code == 0);
  CHECK(timed.err.find("flew the set duration of 3 s") != std::string::npos);
  // It sets the time itself: a time limit with it is refused, not ignored.
  CHECK(
      run_tool(tool("pathsim") + " " + circle + " --duration 100 --max-duration 10 -q").exit_code ==
      2);
  // Rates and durations that would overflow or fly nothing are refused.
  for (const char* args :
       {"--duration 1e19", "--plant-rate 1e300", "--control-rate 3.5e-7", "--speed 1e300"}) {
    INFO(args);
    CHECK(run_tool(tool("pathsim") + " " + circle + " " + args).exit_code == 2);
  }
}

TEST_CASE("qpath-plot sim: top and side views of the flight, speed, thrust, cross-track") {
  // A loop is a line from above; the side view (from the east, altitude up) shows it.
  const std::string log = temp("plotted_loop.csv");
  const std::string prefix = temp("plotted_loop");
  const auto flown =
      run_tool(tool("pathsim") + " " + src("paths/vertical_loop.yaml") + " --speed 6 -q -o " + log);
  REQUIRE(flown.exit_code == 0);
  const auto plotted = run_tool(src("share/plot/qpath-plot") + " sim " + log + " " + prefix +
                                " loop " + log + " one two");
  INFO(plotted.err);
  REQUIRE(plotted.exit_code == 0);
  CHECK(plotted.err.empty());  // (no gnuplot warnings)
  const std::string side = qpath::read_text_file(prefix + "_side.svg");
  CHECK(side.find("loop - desired path and flown track, side view from the east") !=
        std::string::npos);
  CHECK(side.find("altitude -z [m]") != std::string::npos);
  for (const char* kind : {"track", "side", "speed", "thrust", "cross_track"}) {
    for (const char* format : {"png", "svg"}) {
      const std::string file = fmt::format("{}_{}.{}", prefix, kind, format);
      INFO(file);
      CHECK(std::filesystem::file_size(file) > 1000);
      std::filesystem::remove(file);
    }
  }
  // A log given as a path is named as the wrong kind (gnuplot had failed on a variable).
  const auto wrong = run_tool(src("share/plot/qpath-plot") + " path " + log + " " + prefix);
  CHECK(wrong.exit_code == 2);
  CHECK_THAT(wrong.err, Catch::Contains("expected a path CSV (pathc)"));
  std::filesystem::remove(log);
}
