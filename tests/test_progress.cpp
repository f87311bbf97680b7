// Long runs show progress on stderr when it is a terminal, and nothing in pipes and CI.
#include <catch2/catch.hpp>

#include "path_test_support.hpp"
#include "tool_runner.hpp"

using namespace qpath::test;

TEST_CASE("pathsim: progress on a terminal only, erased at the end") {
  // Progress appears after QPATH_PROGRESS_DELAY seconds (default 1), here at once; 60 laps of the
  // race track take long enough for some updates (every 200 ms) on any machine.
  const std::string flight = "QPATH_PROGRESS_DELAY=0 " + tool("pathsim") + " " +
                             source_path("paths/race_track.yaml") + " --speed 8 --laps 60";
  const ToolResult piped = run_tool(flight);
  CHECK(piped.exit_code == 0);
  CHECK(piped.err.find('\r') == std::string::npos);
  CHECK(run_tool("script -qec '" + flight + " -q' /dev/null").out.find('\r') == std::string::npos);
  const ToolResult terminal = run_tool("script -qec '" + flight + "' /dev/null");
  CHECK(terminal.exit_code == 0);
  CHECK(terminal.out.find("\rpathsim: ") != std::string::npos);
  CHECK(terminal.out.find(std::string(20, ' ') + "\r") != std::string::npos);  // erased
  CHECK(terminal.out.find("max cross-track") != std::string::npos);
}

TEST_CASE("pathsim --sweep: flights done and the time left on a terminal only") {
  const std::string sweep = "QPATH_PROGRESS_DELAY=0 " + tool("pathsim") + " " +
                            source_path("paths/race_track.yaml") +
                            " --sweep speed=6:13:0.5 --sweep pch=on,off --jobs 1 -o /dev/null";
  const ToolResult piped = run_tool(sweep);
  CHECK(piped.exit_code == 0);
  CHECK(piped.err.find('\r') == std::string::npos);
  const ToolResult terminal = run_tool("script -qec '" + sweep + "' /dev/null");
  CHECK(terminal.exit_code == 0);
  CHECK(terminal.out.find("\rpathsim sweep race_track: ") != std::string::npos);
  CHECK(terminal.out.find("/30 flights, ") != std::string::npos);
  CHECK(terminal.out.find(" s left") != std::string::npos);
  CHECK(terminal.out.find("30 of 30 flights flown") != std::string::npos);
}
