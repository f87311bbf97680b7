// pathc --interactive through a pipe and in a pseudo-terminal, pathc --watch, and plots.
#include <catch2/catch.hpp>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>

#include <fmt/format.h>

#include "path_test_support.hpp"
#include "qpath/io/csv/path_csv.hpp"
#include "tool_runner.hpp"

using namespace qpath::test;
namespace fs = std::filesystem;

namespace {
fs::path scratch_dir() {
  const fs::path dir =
      fs::temp_directory_path() / ("qpath_interactive_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}
void write(const fs::path& file, const std::string& text) {
  std::ofstream(file) << text;
}
}  // namespace

TEST_CASE("pathc -i: a scripted session through a pipe, and save reproduces the path") {
  const fs::path dir = scratch_dir();
  const std::string saved = (dir / "session.yaml").string();
  const ToolResult r = run_tool(tool("pathc") + " -i",
                                "straight 30\nturn 180 radius 15\n"
                                "straight -1\nstraight 60\nturn 180 radius 15\n"
                                "straight 30\nsave " +
                                    saved + "\nquit\n");
  CHECK(r.exit_code == 2);  // a scripted session with a bad line fails, after doing the rest
  CHECK(r.err.find("error: expected length_m > 0, got -1") != std::string::npos);
  CHECK(r.err.find("1 line of the session had errors") != std::string::npos);
  CHECK(r.out.find("error") == std::string::npos);  // errors go to stderr only
  CHECK(r.out.find("length 214.248 m") != std::string::npos);
  CHECK(r.out.find("saved 5 commands to " + saved) != std::string::npos);
  CHECK(r.out.find("pathc> ") == std::string::npos);  // no prompt through a pipe
  // The saved script compiles to the very path of the session.
  const ToolResult compiled = run_tool(tool("pathc") + " -q " + saved);
  const ToolResult session_path = run_tool(tool("pathc") + " -i -q",
                                           "straight 30\nturn 180 radius 15\nstraight 60\n"
                                           "turn 180 radius 15\nstraight 30\nplot " +
                                               dir.string() + "\nquit\n");
  CHECK(compiled.exit_code == 0);
  CHECK(qpath::read_text_file((dir / "session_path.csv").string()) == compiled.out);
  for (const char* view : {"top", "side", "3d", "curvature"}) {
    INFO(view);
    CHECK(fs::file_size(dir / (std::string("session_path_") + view + ".png")) > 10'000);
    CHECK(fs::file_size(dir / (std::string("session_path_") + view + ".svg")) > 10'000);
  }
  fs::remove_all(dir);
}

TEST_CASE(
    "pathc -i: free values and a gate are solved, and the saved script compiles to the path") {
  const fs::path dir = scratch_dir();
  const std::string saved = (dir / "solved.yaml").string();
  const std::string csv = (dir / "session.csv").string();
  // The gate: 10 m before the end of the path with the known values, and its direction there.
  const qpath::Path known = compile(
      "commands: [{straight: {length_m: 20}}, {turn: {angle_deg: 90, radius_m: 20}}, "
      "{straight: {length_m: 30}}]");
  const qpath::PathSample g = known.at(known.length_m() - 10.0);
  const std::string gate =
      fmt::format("gate {} {} {} direction {} {} {} tolerance 1e-6\n", g.r_N.x(), g.r_N.y(),
                  g.r_N.z(), g.T().x(), g.T().y(), g.T().z());
  const ToolResult r = run_tool(tool("pathc") + " -i -o " + csv,
                                "straight 20\nturn 90 radius 20\nstraight 30\n"
                                "free 0 length 10 40 start 25\nfree 1 angle 45 135 start 80\n" +
                                    gate + "solve\ngates\nsave " + saved + "\nquit\n");
  INFO(r.out);
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(r.out.find("solve: 2 free values, 2 equations") != std::string::npos);
  CHECK(r.out.find("NOT SOLVED") == std::string::npos);
  CHECK(r.out.find("command 0 straight (<input>:1): length_m = 20") != std::string::npos);
  CHECK(r.out.find("gate 1 direction at l = ") != std::string::npos);
  CHECK(r.out.find("saved 3 commands to " + saved) != std::string::npos);
  // The saved script has the free ranges and the gate: pathc solves it again, to the same path.
  const std::string text = qpath::read_text_file(saved);
  CHECK(text.find("length_m: {free: [10, 40], start: ") != std::string::npos);
  CHECK(text.find("gates:") != std::string::npos);
  const ToolResult compiled = run_tool(tool("pathc") + " " + saved);
  CHECK(compiled.exit_code == 0);
  CHECK(compiled.err.find(": SOLVED") != std::string::npos);
  const qpath::Path session_path = qpath::parse_path_csv(qpath::read_text_file(csv), csv);
  const qpath::Path compiled_path = qpath::parse_path_csv(compiled.out, "compiled.csv");
  REQUIRE(compiled_path.samples.size() == session_path.samples.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < compiled_path.samples.size(); ++i) {
    worst = std::max(worst, (compiled_path.samples[i].r_N - session_path.samples[i].r_N).norm());
  }
  CHECK(worst < 1e-6);
  fs::remove_all(dir);
}

TEST_CASE("pathc -i: --max-samples bounds the session's paths, -q keeps stderr quiet") {
  const ToolResult r =
      run_tool(tool("pathc") + " -i -q --max-samples 5001", "straight 50\nstraight 10\nlist\n");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("more than the limit of 5001") != std::string::npos);
  CHECK(r.out.find("length 50.000 m") != std::string::npos);
  // -q: no "wrote the path" at the end; the session's answers are its output on stdout.
  const std::string csv = (scratch_dir() / "quiet.csv").string();
  const ToolResult quiet = run_tool(tool("pathc") + " -i -q -o " + csv, "straight 5\n");
  CHECK(quiet.exit_code == 0);
  CHECK(quiet.err.empty());
  CHECK(quiet.out.find("length 5.000 m") != std::string::npos);
  CHECK(fs::exists(csv));
  fs::remove_all(scratch_dir());
}

TEST_CASE(
    "pathc -i: -o that cannot be written fails before the session, a late failure keeps the "
    "script") {
  // It failed only after the whole session (exit 2), and the design was lost unless saved.
  const std::string missing = (scratch_dir() / "no_such_folder" / "x.csv").string();
  const ToolResult early = run_tool(tool("pathc") + " -i -o " + missing, "straight 10\n");
  CHECK(early.exit_code == 2);
  CHECK_THAT(early.err, Catch::Contains("cannot create output file"));
  CHECK(early.out.find("straight") == std::string::npos);  // no command was read
  // /dev/full fails only when written: the session's script goes to stderr, and compiles.
  const ToolResult late =
      run_tool(tool("pathc") + " -i -o /dev/full", "straight 10\nturn 90 radius 12\n");
  CHECK(late.exit_code == 2);
  const std::string marker = "the session's script, which compiles to its path:\n";
  const std::size_t at = late.err.find(marker);
  REQUIRE(at != std::string::npos);
  const qpath::Script again =
      qpath::parse_script(late.err.substr(at + marker.size()), "from_stderr.yaml");
  CHECK(again.commands.size() == 2);
  fs::remove_all(scratch_dir());
}

TEST_CASE("pathc -i: in a pseudo-terminal it prompts and edits lines") {
  // `script` runs pathc on a pty; the input still comes from the pipe behind it.
  const ToolResult r =
      run_tool("script -qec '" + tool("pathc") + " -i' /dev/null", "straight 5\nquit\n");
  CHECK(r.exit_code == 0);
  CHECK(r.out.find("qpath design session") != std::string::npos);
  CHECK(r.out.find("pathc> ") != std::string::npos);
  CHECK(r.out.find("length 5.000 m") != std::string::npos);
}

TEST_CASE("pathc --watch: recompiles when the script changes and stops on SIGINT") {
  const fs::path dir = scratch_dir();
  const fs::path script = dir / "watched.yaml";
  const fs::path log = dir / "watch.log";
  write(script, "commands:\n  - straight: {length_m: 10}\n");
  const std::string command = tool("pathc") + " --watch " + script.string() + " --no-output 2>" +
                              log.string() + " & echo $!";
  std::FILE* p = ::popen(command.c_str(), "r");
  int pid = 0;
  REQUIRE(std::fscanf(p, "%d", &pid) == 1);
  ::pclose(p);
  const auto wait_for = [&](const std::string& text) {
    for (int i = 0; i < 100; ++i) {
      std::ifstream in(log);
      const std::string seen((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
      if (seen.find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  };
  CHECK(wait_for("length 10.000 m"));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  write(script, "commands:\n  - straight: {length_m: 25}\n");
  CHECK(wait_for("length 25.000 m"));
  write(script, "commands:\n  - straight: {length_m: -2}\n");
  CHECK(wait_for(script.string() + ":2:26: expected length_m > 0, got -2"));
  ::kill(pid, SIGINT);
  CHECK(wait_for("stopped watching"));
  fs::remove_all(dir);
}

TEST_CASE("pathc --watch: Ctrl-C while it plots stops the watch, not as a plotting failure") {
  const fs::path dir = scratch_dir();
  const fs::path script = dir / "watched.yaml";
  const fs::path log = dir / "watch.log";
  // A plot script that is still drawing when Ctrl-C comes (and dies of it, as gnuplot does).
  fs::create_directories(dir / "share" / "plot");
  write(dir / "share" / "plot" / "qpath-plot", "#!/bin/sh\necho drawing >&2\nexec sleep 30\n");
  fs::permissions(dir / "share" / "plot" / "qpath-plot", fs::perms::owner_all);
  write(script, "commands:\n  - straight: {length_m: 10}\n");
  // (setsid: Ctrl-C reaches the whole process group, the plot script too.)
  const std::string command = "QPATH_SHARE_DIR=" + (dir / "share").string() + " setsid " +
                              tool("pathc") + " --watch " + script.string() + " --plot " +
                              (dir / "plots").string() + " 2>" + log.string() + " & echo $!";
  std::FILE* p = ::popen(command.c_str(), "r");
  int pid = 0;
  REQUIRE(std::fscanf(p, "%d", &pid) == 1);
  ::pclose(p);
  const auto seen = [&] {
    std::ifstream in(log);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const auto wait_for = [&](const std::string& text) {
    for (int i = 0; i < 200; ++i) {
      if (seen().find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  };
  REQUIRE(wait_for("drawing"));
  ::kill(-pid, SIGINT);
  CHECK(wait_for("stopped watching"));
  CHECK_THAT(seen(), Catch::Contains("the compile stopped by Ctrl-C did not finish"));
  CHECK_THAT(seen(), !Catch::Contains("pathc: error"));
  fs::remove_all(dir);
}

TEST_CASE("pathc --plot: plots every example, non-empty") {
  const fs::path dir = scratch_dir() / "plots";
  for (const char* name :
       {"race_track", "figure_eight", "vertical_loop", "helix", "circle", "mixed_3d"}) {
    INFO(name);
    const ToolResult r = run_tool(tool("pathc") + " -q --no-output --plot " + dir.string() + " " +
                                  source_path(std::string("paths/") + name + ".yaml"));
    CHECK(r.exit_code == 0);
    for (const char* view : {"top", "side", "3d", "curvature"}) {
      CHECK(fs::file_size(dir / (std::string(name) + "_path_" + view + ".png")) > 10'000);
    }
  }
  fs::remove_all(dir.parent_path());
}
