// pathc as a user runs it: exit codes, messages, stdin, and no half-written files.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "path_test_support.hpp"
#include "process_scratch.hpp"
#include "qpath/io/csv/path_csv.hpp"
#include "qpath/path/path_summary.hpp"
#include "tool_runner.hpp"

using namespace qpath::test;
namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& name) {
  return qpath::test::process_scratch("pathc_cli") / name;
}
void write(const fs::path& file, const std::string& text) {
  std::ofstream(file) << text;
}
}  // namespace

TEST_CASE("pathc: compiles an example to CSV with a summary on stderr") {
  const fs::path out = scratch("race.csv");
  const ToolResult r =
      run_tool(tool("pathc") + " " + source_path("paths/race_track.yaml") + " -o " + out.string());
  CHECK(r.exit_code == 0);
  CHECK(r.out.empty());
  CHECK(r.err.find("race_track: 5 commands, length 214.248 m, 21426 samples") != std::string::npos);
  CHECK(r.err.find("closed path: closure error") != std::string::npos);
  CHECK(fs::file_size(out) > 1'000'000);
  // Nothing temporary left next to the output.
  for (const auto& entry : fs::directory_iterator(out.parent_path())) {
    CHECK(entry.path().filename().string().find(".tmp.") == std::string::npos);
  }
}

TEST_CASE("pathc: a path CSV given for a script is named as what it is") {
  const ToolResult path =
      run_tool(tool("pathc") + " - --step 0.5 -q", "commands:\n  - straight: {length_m: 2}\n");
  REQUIRE(path.exit_code == 0);
  const ToolResult r = run_tool(tool("pathc") + " - -o /dev/null", path.out);
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("<stdin>: a path CSV (pathc's output), not a script") != std::string::npos);
}

TEST_CASE("pathc: a path that ends still turning says where it settles") {
  const ToolResult r = run_tool(tool("pathc") + " - -o /dev/null",
                                "commands:\n  - turn: {angle_deg: 90, radius_m: 15}\n");
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("heading 82.360563 deg") != std::string::npos);
  CHECK(r.err.find("still turning at the end (the curvature filter's lag): settles at heading "
                   "90.000000 deg, climb 0.000000 deg") != std::string::npos);
}

TEST_CASE("pathc: reads the script from stdin and writes CSV to stdout") {
  const ToolResult r =
      run_tool(tool("pathc") + " - --step 0.5 -q", "commands:\n  - straight: {length_m: 2}\n");
  CHECK(r.exit_code == 0);
  CHECK(r.err.empty());
  CHECK(r.out.substr(0, 8) == "l_m,x_m,");
  CHECK(std::count(r.out.begin(), r.out.end(), '\n') == 6);  // header + l = 0, 0.5, ..., 2
}

TEST_CASE("pathc: a script that fails half-way writes nothing, not even to a pipe") {
  // 2 km of straight (200,000 samples: a stream would have written twelve chunks of 16,384, some
  // 12 MB, far beyond a pipe's buffer) before a turn that cannot be built.
  const fs::path script = scratch("late.yaml");
  write(script,
        "commands:\n  - straight: {length_m: 2000}\n"
        "  - turn: {angle_deg: 90, axis: [1, 0, 0]}\n");
  const fs::path out = scratch("late.csv");
  write(out, "previous content\n");
  const ToolResult file = run_tool(tool("pathc") + " " + script.string() + " -o " + out.string());
  CHECK(file.exit_code == 2);
  CHECK(qpath::read_text_file(out.string()) == "previous content\n");
  const ToolResult piped = run_tool(tool("pathc") + " " + script.string());  // to stdout
  CHECK(piped.exit_code == 2);
  CHECK(piped.out.empty());
  CHECK(piped.err.find("late.yaml:3:5: turn axis is parallel") != std::string::npos);
  const ToolResult checked =
      run_tool(tool("pathcheck") + " " + script.string() + " --speed 5 -o -");
  CHECK(checked.exit_code == 2);
  CHECK(checked.out.empty());
}

TEST_CASE("pathc: a bad script is exit code 2 with file:line:column, and the old output stays") {
  const fs::path script = scratch("bad.yaml");
  const fs::path out = scratch("keep.csv");
  write(script, "commands:\n  - straight: {length_m: -1}\n");
  write(out, "previous content\n");
  const ToolResult r = run_tool(tool("pathc") + " " + script.string() + " -o " + out.string());
  CHECK(r.exit_code == 2);
  CHECK(r.err == "pathc: error: " + script.string() + ":2:26: expected length_m > 0, got -1\n");
  CHECK(qpath::read_text_file(out.string()) == "previous content\n");
}

TEST_CASE("pathc: usage errors are exit code 2, --help teaches and exits 0") {
  CHECK(run_tool(tool("pathc")).exit_code == 2);
  CHECK(run_tool(tool("pathc") + " x.yaml --step -1").exit_code == 2);
  CHECK(run_tool(tool("pathc") + " x.yaml --bogus").exit_code == 2);
  const ToolResult missing = run_tool(tool("pathc") + " /nonexistent.yaml");
  CHECK(missing.exit_code == 2);
  CHECK(
      missing.err ==
      "pathc: error: /nonexistent.yaml: cannot open file for reading: No such file or directory\n");
  // --watch writes its output again at every save: a stream would get one CSV after another.
  const ToolResult watch =
      run_tool(tool("pathc") + " -w " + source_path("paths/circle.yaml") + " -o -");
  CHECK(watch.exit_code == 2);
  CHECK(watch.err.find("expected -o FILE") != std::string::npos);
  const ToolResult help = run_tool(tool("pathc") + " --help");
  CHECK(help.exit_code == 0);
  CHECK(help.out.find("[m]") != std::string::npos);
  CHECK(help.out.find("Exit codes") != std::string::npos);
}

TEST_CASE("pathc: an unwritable output is exit code 2 and leaves nothing behind") {
  const ToolResult r = run_tool(tool("pathc") + " " + source_path("paths/circle.yaml") +
                                " -o /nonexistent-dir/x.csv");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("/nonexistent-dir/x.csv: cannot create output file") != std::string::npos);
}

TEST_CASE("pathc: the same script gives byte-identical output") {
  const std::string command = tool("pathc") + " -q " + source_path("paths/mixed_3d.yaml");
  CHECK(run_tool(command).out == run_tool(command).out);
}

TEST_CASE("pathc: the streamed CSV is the held path's, byte for byte") {
  // -o CSV streams the path (pathc never holds it whole); the library writes the held one.
  const fs::path streamed = scratch("streamed.csv"), held = scratch("held.csv");
  const std::string script = source_path("paths/mixed_3d.yaml");
  const ToolResult r = run_tool(tool("pathc") + " " + script + " -o " + streamed.string());
  REQUIRE(r.exit_code == 0);
  const qpath::Path path = qpath::generate_path(qpath::load_script(script));
  {
    qpath::OutputFile out(held.string());
    qpath::write_path_csv(path, out);
    out.commit();
  }
  CHECK(qpath::read_text_file(streamed.string()) == qpath::read_text_file(held.string()));
  CHECK(r.err == qpath::format_summary(qpath::summarize(path), "mixed_3d"));
}

TEST_CASE("pathc: MCAP by extension or --format, with the chosen compression") {
  const fs::path out = scratch("race.mcap");
  const ToolResult by_name = run_tool(tool("pathc") + " -q " +
                                      source_path("paths/race_track.yaml") + " -o " + out.string());
  CHECK(by_name.exit_code == 0);
  const std::string file = qpath::read_text_file(out.string());
  const std::string magic = "\x89MCAP0\r\n";
  CHECK(file.substr(0, 8) == magic);
  CHECK(file.substr(file.size() - 8) == magic);
  CHECK(file.find("zstd") != std::string::npos);
  const ToolResult piped = run_tool(tool("pathc") + " -q --format mcap --compression lz4 " +
                                    source_path("paths/circle.yaml"));
  CHECK(piped.exit_code == 0);
  CHECK(piped.out.substr(0, 8) == magic);
  CHECK(piped.out.find("lz4") != std::string::npos);
  CHECK(run_tool(tool("pathc") + " x.yaml --format xml").exit_code == 2);
}

TEST_CASE("pathc: every kind of bad script is exit code 2 with its one-line error") {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"commands:\n  - straight: {length_m: 10, lenght_m: 3}\n", ":2:30: unknown key 'lenght_m'"},
      {"commands:\n  - straight: {length_m: ten}\n", ":2:26: expected a number for length_m"},
      {"commands:\n  - turn: {axis: [0, 0, 1]}\n", ":2:11: missing key 'angle_deg' in turn"},
      {"commands:\n  - straight: {length_m: 0}\n", ":2:26: expected length_m > 0, got 0"},
      {"commands:\n  - turn: {angle_deg: 90, radius_m: -2}\n", ":2:37: expected radius_m > 0"},
      {"commands:\n  - straight: {length_m: .inf}\n", ":2:26: expected a finite number"},
      {"commands:\n  - turn: {angle_deg: 90, axis: [0, 0, 0]}\n",
       ":2:33: expected a nonzero vector"},
      {"commands:\n  - turn: {angle_deg: 90, axis: [1, 0, 0]}\n", ":2:5: turn axis is parallel"},
      {"commands:\n  - straight: {length_m: 1e12}\n", ":2:26: expected length_m <= 1e+07 m"},
      {"commands:\n  - straight: {length_m: 1e6}\n",
       ":2:5: by the end of this command the path would need at least 1e+08 samples"},
      {"commands: [\n", ":2:1: invalid YAML"},
  };
  const fs::path script = scratch("case.yaml");
  for (const auto& [yaml, expected] : cases) {
    INFO(yaml);
    write(script, yaml);
    const ToolResult r = run_tool(tool("pathc") + " --no-output " + script.string());
    CHECK(r.exit_code == 2);
    CHECK(r.err.rfind("pathc: error: " + script.string() + expected, 0) == 0);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
}

TEST_CASE(
    "pathc --vehicle --speed: fits the turns, writes the fitted script, exit 1 if it cannot") {
  const fs::path fitted = scratch("fitted.yaml");
  const fs::path csv = scratch("fitted.csv");
  const std::string vehicle = source_path("share/vehicles/hummingbird.yaml");
  const ToolResult ok =
      run_tool(tool("pathc") + " " + source_path("paths/race_track.yaml") + " --vehicle " +
               vehicle + " --speed 8 --fitted " + fitted.string() + " -o " + csv.string());
  CHECK(ok.exit_code == 0);
  CHECK(ok.err.find("FEASIBLE") != std::string::npos);
  CHECK(ok.err.find("closure error") != std::string::npos);
  // The fitted script compiles to the path that was written.
  CHECK(run_tool(tool("pathc") + " -q " + fitted.string()).out ==
        qpath::read_text_file(csv.string()));
  // At 9.9 m/s even level flight needs more than the full thrust (9.847 m/s is its limit): no
  // curvature makes the path feasible, even with the default margin of 0.
  const ToolResult no =
      run_tool(tool("pathc") + " --no-output " + source_path("paths/race_track.yaml") +
               " --vehicle " + vehicle + " --speed 9.9");
  CHECK(no.exit_code == 1);
  CHECK(no.err.find("INFEASIBLE") != std::string::npos);
  const ToolResult no_speed =
      run_tool(tool("pathc") + " " + source_path("paths/circle.yaml") + " --vehicle " + vehicle);
  CHECK(no_speed.exit_code == 2);
  CHECK_THAT(no_speed.err, Catch::Contains("--vehicle needs --speed"));
  // Flags that would be ignored are refused: a margin without a fit or check, no output with
  // an output, interactive with watch or with one compile's outputs and reports, and a fitted
  // script from --watch, which checks but does not fit.
  for (const char* flags :
       {" --margin 0.1", " --no-output -o x.csv", " -i -w", " -i --speed 8 --fitted x.yaml",
        " -i --solved x.yaml", " -i -v", " -w --speed 8 --fitted x.yaml",
        " --encoding json -o x.csv", " --no-output --format mcap", " -i --compression lz4"}) {
    INFO(flags);
    CHECK(run_tool(tool("pathc") + " " + source_path("paths/circle.yaml") + flags).exit_code == 2);
  }
  CHECK_THAT(run_tool(tool("pathc") + " -i --fitted x.yaml").err,
             Catch::Contains("'save FILE' writes the script"));
  // -v without a fit or a solve printed nothing and exited 0; with free values it reports.
  CHECK_THAT(run_tool(tool("pathc") + " " + source_path("paths/circle.yaml") + " -v").err,
             Catch::Contains("--verbose prints the fit's and the solve's Ceres reports"));
  const ToolResult solve_verbose =
      run_tool(tool("pathc") + " --no-output -v " + source_path("paths/figure_eight_free.yaml"));
  CHECK(solve_verbose.exit_code == 0);
  CHECK_THAT(solve_verbose.err, Catch::Contains("ceres: "));
  // In the interactive session the speed may come later ('set speed'): the margin is for it.
  const ToolResult session =
      run_tool(tool("pathc") + " -i --margin 0.1 " + source_path("paths/race_track.yaml"),
               "set speed 8\nfit\nquit\n");
  INFO(session.err);
  CHECK(session.exit_code == 0);
  // The session names the vehicle as the other tools do (it said "(vehicle hummingbird)").
  CHECK_THAT(session.out, Catch::Contains("(vehicle hummingbird (built in))"));
  CHECK_THAT(session.out, Catch::Contains("at 8 m/s on hummingbird (built in): "));
  // Without --vehicle the fit is for the built-in paper's vehicle, and says so; with a margin
  // of 0.1 the fitted turns are wider than with the default 0.
  const ToolResult built_in = run_tool(tool("pathc") + " --no-output " +
                                       source_path("paths/race_track.yaml") + " --speed 8");
  CHECK(built_in.exit_code == 0);
  CHECK_THAT(built_in.err, Catch::Contains("(vehicle hummingbird (built in))"));
  CHECK_THAT(built_in.err, Catch::Contains("margin 0 %"));
  const ToolResult with_margin =
      run_tool(tool("pathc") + " --no-output " + source_path("paths/race_track.yaml") +
               " --speed 8 --margin 0.1");
  CHECK_THAT(with_margin.err, Catch::Contains("margin 10 %"));
}

TEST_CASE("pathc --step coarser than 1 cm: the design runs at 1 cm, the path is written coarser") {
  // At --step 1 the fit saw only metre samples and said FEASIBLE for a path whose tilt rate was
  // 49.9 % over between them; --fitted and --solved recorded step_m 0.01 instead of the step.
  const fs::path fitted = scratch("coarse_fitted.yaml");
  const fs::path csv = scratch("coarse.csv");
  const ToolResult fit =
      run_tool(tool("pathc") + " " + source_path("paths/race_track.yaml") +
               " --speed 8 --step 1 --fitted " + fitted.string() + " -o " + csv.string());
  INFO(fit.err);
  CHECK(fit.exit_code == 0);
  CHECK_THAT(fit.err, Catch::Contains("designed on samples every 0.01 m"));
  // The fitted script compiles to the path written, and at 1 cm it holds the limits.
  CHECK(run_tool(tool("pathc") + " -q " + fitted.string()).out ==
        qpath::read_text_file(csv.string()));
  const ToolResult fine =
      run_tool(tool("pathcheck") + " " + fitted.string() + " --step 0.01 --speed 8");
  INFO(fine.err);
  CHECK(fine.exit_code == 0);
  CHECK_THAT(fine.err, !Catch::Contains("checked at the path's samples only"));
  // A check of the metre samples says what it cannot see.
  const ToolResult coarse = run_tool(tool("pathcheck") + " " + csv.string() + " --speed 8");
  CHECK_THAT(coarse.err, Catch::Contains("checked at the path's samples only, every 1 m"));
  // The gate course solves at 0.3 m (it missed gate 5 by 7.5 cm, NOT SOLVED).
  const ToolResult gates =
      run_tool(tool("pathc") + " --no-output --step 0.3 " + source_path("paths/gate_course.yaml"));
  INFO(gates.err);
  CHECK(gates.exit_code == 0);
  CHECK_THAT(gates.err, Catch::Contains("SOLVED"));
  CHECK_THAT(gates.err, !Catch::Contains("NOT SOLVED"));
}

TEST_CASE("pathc: endless, folder and binary inputs are refused with a clear message") {
  const std::string pathc = qpath::test::tool("pathc");
  const auto zero = qpath::test::run_tool("timeout 60 " + pathc + " /dev/zero --no-output");
  CHECK(zero.exit_code == 2);
  CHECK(zero.err.find("/dev/zero: larger than 64 MiB") != std::string::npos);
  const auto folder = qpath::test::run_tool(pathc + " " + qpath::test::source_path("paths"));
  CHECK(folder.exit_code == 2);
  CHECK(folder.err.find("is a folder; expected a file") != std::string::npos);
  const std::string mcap = std::string(QPATH_BINARY_DIR) + "/test_binary_input.mcap";
  REQUIRE(qpath::test::run_tool(pathc + " " + qpath::test::source_path("paths/circle.yaml") +
                                " -q -o " + mcap)
              .exit_code == 0);
  const auto binary = qpath::test::run_tool(pathc + " " + mcap);
  CHECK(binary.exit_code == 2);
  CHECK(binary.err.find("is an MCAP file; expected text") != std::string::npos);
}

TEST_CASE("pathc --plot: a plot that fails replaces none of the outputs and leaves nothing") {
  // (The outputs were committed before the plot, so a gnuplot failure replaced -o and --fitted
  // and exited 2, leaving the plot folder with its CSV.)
  const fs::path bin = scratch("failing_gnuplot");
  fs::create_directories(bin);
  {
    std::ofstream gnuplot(bin / "gnuplot");
    gnuplot << "#!/bin/sh\necho 'gnuplot: simulated failure' >&2\nexit 1\n";
  }
  fs::permissions(bin / "gnuplot", fs::perms::owner_all);
  const fs::path out = scratch("plotted.csv"), fitted = scratch("plotted.yaml");
  const fs::path plots = scratch("plots_of_a_failure");
  for (const fs::path& f : {out, fitted}) std::ofstream(f) << "old\n";
  fs::remove_all(plots);
  const ToolResult r =
      run_tool("PATH=" + bin.string() + ":$PATH " + tool("pathc") + " " +
               source_path("paths/circle.yaml") + " --speed 5 --plot " + plots.string() + " -o " +
               out.string() + " --fitted " + fitted.string());
  INFO(r.err);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("plotting failed"));
  CHECK(qpath::read_text_file(out.string()) == "old\n");
  CHECK(qpath::read_text_file(fitted.string()) == "old\n");
  CHECK_FALSE(fs::exists(plots));
}

TEST_CASE("pathc --plot: the views and the path CSV they are drawn from, as --help says") {
  const fs::path plots = scratch("documented_plots");
  fs::remove_all(plots);
  const ToolResult r = run_tool(tool("pathc") + " " + source_path("paths/circle.yaml") +
                                " -q --no-output --plot " + plots.string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(plots)) files.push_back(entry.path().filename());
  std::sort(files.begin(), files.end());
  CHECK(files == std::vector<std::string>{"circle_path.csv", "circle_path_3d.png",
                                          "circle_path_3d.svg", "circle_path_curvature.png",
                                          "circle_path_curvature.svg", "circle_path_side.png",
                                          "circle_path_side.svg", "circle_path_top.png",
                                          "circle_path_top.svg"});
  // The CSV is the path itself, as -o writes it.
  const ToolResult csv = run_tool(tool("pathc") + " " + source_path("paths/circle.yaml") + " -q");
  CHECK(qpath::read_text_file((plots / "circle_path.csv").string()) == csv.out);
  const ToolResult help = run_tool(tool("pathc") + " --help");
  CHECK(help.out.find("NAME_path.csv") != std::string::npos);
  fs::remove_all(plots);
}
