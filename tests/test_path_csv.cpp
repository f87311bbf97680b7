// The path CSV: written exactly, read back exactly, malformed input rejected with a location.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <span>
#include <string>

#include <unistd.h>

#include "path_test_support.hpp"
#include "qpath/io/csv/path_csv.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/path/path_generator.hpp"
#include "tool_runner.hpp"

using namespace qpath;

namespace {

// (The file name is the process's own: ctest runs this file's test cases side by side.)
std::string csv_of(const Path& path) {
  const std::string file = (std::filesystem::temp_directory_path() /
                            ("qpath_test_path_csv_" + std::to_string(::getpid()) + ".csv"))
                               .string();
  {
    OutputFile out(file);
    write_path_csv(path, out);
    out.commit();
  }
  std::string text = read_text_file(file);
  std::filesystem::remove(file);
  return text;
}

}  // namespace

TEST_CASE("write_path_csv: header and one row per sample") {
  const Path path = test::compile("commands:\n  - straight: {length_m: 1}\n");
  const std::string text = csv_of(path);
  CHECK(text.substr(0, text.find('\n')) == path_csv_header());
  CHECK(std::count(text.begin(), text.end(), '\n') == 102);
  CHECK(text.find("\n0.5,0.5,0,0,1,0,0,0,1,0,0,0,1,0,0,0,1,0,0,0,0,0,0,0\n") != std::string::npos);
}

TEST_CASE("PathCsvWriter: the same bytes in chunks as write_path_csv at once") {
  const Path path = generate_path(load_script(test::source_path("paths/helix.yaml")));
  const std::string whole = csv_of(path);
  for (const std::size_t chunk : {std::size_t{1}, std::size_t{333}, std::size_t{50000}}) {
    const std::string file = (std::filesystem::temp_directory_path() /
                              ("qpath_test_path_csv_chunks_" + std::to_string(::getpid()) + ".csv"))
                                 .string();
    {
      OutputFile out(file);
      PathCsvWriter writer(out);
      const std::span<const PathSample> all(path.samples);
      for (std::size_t at = 0; at < all.size(); at += chunk) {
        writer.write(all.subspan(at, std::min(chunk, all.size() - at)));
      }
      writer.finish();
      out.commit();
    }
    INFO("chunks of " << chunk);
    CHECK(read_text_file(file) == whole);
    std::filesystem::remove(file);
  }
}

TEST_CASE("parse_path_csv: reads back exactly what was written") {
  const Path path = generate_path(load_script(test::source_path("paths/race_track.yaml")));
  const Path back = parse_path_csv(csv_of(path), "race.csv");
  REQUIRE(back.samples.size() == path.samples.size());
  for (std::size_t i = 0; i < path.samples.size(); ++i) {
    const PathSample& a = path.samples[i];
    const PathSample& b = back.samples[i];
    REQUIRE(a.l_m == b.l_m);
    REQUIRE(a.r_N == b.r_N);
    REQUIRE(a.q_NF.coeffs() == b.q_NF.coeffs());
    REQUIRE(a.ddk1 == b.ddk1);
    REQUIRE(a.command == b.command);
  }
  CHECK(back.closed);
  CHECK(back.step_m == Approx(0.01).epsilon(1e-12));
  CHECK(back.commands.size() == 5);
  CHECK(back.commands[1].l_start_m == Approx(path.commands[1].l_start_m).margin(0.01));
}

TEST_CASE("parse_path_csv: an open path is not taken for closed") {
  const Path path = test::compile("commands:\n  - turn: {angle_deg: 90}\n");
  CHECK_FALSE(parse_path_csv(csv_of(path), "open.csv").closed);
}

TEST_CASE("parse_path_csv: malformed input names line and column") {
  const std::string header = path_csv_header() + "\n";
  const std::string row = "0,0,0,0,1,0,0,0,1,0,0,0,1,0,0,0,1,0,0,0,0,0,0,0\n";
  const std::string row2 = "0.01,0.01,0,0,1,0,0,0,1,0,0,0,1,0,0,0,1,0,0,0,0,0,0,0\n";
  CHECK_THROWS_WITH(parse_path_csv("", "p.csv"), "p.csv:1:1: empty file; expected a path CSV");
  CHECK_THROWS_WITH(parse_path_csv("l_m,x_m\n", "p.csv"),
                    Catch::StartsWith("p.csv:1:1: missing column 'y_m'"));
  CHECK_THROWS_WITH(parse_path_csv(header + row + "0.01,abc,0\n", "p.csv"),
                    "p.csv:3:1: expected 24 fields, got 3");
  CHECK_THROWS_WITH(
      parse_path_csv(header + row + "0.01,x,0,0,1,0,0,0,1,0,0,0,1,0,0,0,1,0,0,0,0,0,0,0\n",
                     "p.csv"),
      "p.csv:3:6: expected a finite number in column x_m, got 'x'");
  CHECK_THROWS_WITH(parse_path_csv(header + row + row, "p.csv"),
                    "p.csv:3:1: expected l_m to increase from row to row");
  CHECK_THROWS_WITH(
      parse_path_csv(header + row + "0.01,0,0,0,2,0,0,0,1,0,0,0,1,0,0,0,1,0,0,0,0,0,0,0\n",
                     "p.csv"),
      "p.csv:3:12: expected a unit quaternion in qw, qx, qy, qz");
  CHECK_THROWS_WITH(parse_path_csv(header + row, "p.csv"),
                    "p.csv:2:1: expected at least two samples");
  CHECK_NOTHROW(parse_path_csv(header + row + row2, "p.csv"));
}

TEST_CASE("parse_path_csv: a CSV that is not a sampled path is refused, with the place") {
  const std::string header = path_csv_header() + "\n";
  const std::string row = "0,0,0,0,1,0,0,0,1,0,0,0,1,0,0,0,1,0,0,0,0,0,0,0\n";
  const std::string row2 = "0.01,0.01,0,0,1,0,0,0,1,0,0,0,1,0,0,0,1,0,0,0,0,0,0,0\n";
  // l_m must start at 0.
  CHECK_THROWS_WITH(
      parse_path_csv(header + "5,0,0,0,1,0,0,0,1,0,0,0,1,0,0,0,1,0,0,0,0,0,0,0\n" + row2, "p.csv"),
      "p.csv:2:1: expected the first sample at l_m = 0");
  // A position jump of 1000 m over 1 cm.
  CHECK_THROWS_WITH(
      parse_path_csv(header + row + "0.01,1000,0,0,1,0,0,0,1,0,0,0,1,0,0,0,1,0,0,0,0,0,0,0\n",
                     "p.csv"),
      Catch::StartsWith("p.csv:3:6: position jumps by 1000 m"));
  // One beyond the doubles (it said "jumps by inf m"): named by its ends.
  CHECK_THROWS_WITH(
      parse_path_csv(header + "0,-1e308,0,0,1,0,0,0,1,0,0,0,1,0,0,0,1,0,0,0,0,0,0,0\n" +
                         "0.01,1e308,0,0,1,0,0,0,1,0,0,0,1,0,0,0,1,0,0,0,0,0,0,0\n",
                     "p.csv"),
      "p.csv:3:6: position jumps from (-1e+308, 0, 0) m to (1e+308, 0, 0) m over 0.01 m of "
      "arclength; expected a continuous path sampled by arclength");
  // A command index of two billion (would allocate that many spans) or going back.
  CHECK_THROWS_WITH(
      parse_path_csv(
          header + row + "0.01,0.01,0,0,1,0,0,0,1,0,0,0,1,0,0,0,1,0,0,0,0,0,0,2000000000\n",
          "p.csv"),
      Catch::StartsWith("p.csv:3:") && Catch::Contains("expected a command index counting up"));
  // The same column twice.
  CHECK_THROWS_WITH(parse_path_csv("l_m,l_m\n", "p.csv"),
                    "p.csv:1:1: column 'l_m' appears twice; expected each column once");
}

TEST_CASE("parse_path_csv: a closed path sampled coarsely still counts as closed") {
  const Path coarse =
      qpath::test::compile(read_text_file(qpath::test::source_path("paths/race_track.yaml")), 0.7);
  CHECK(parse_path_csv(csv_of(coarse), "coarse.csv").closed);
  const Path open = qpath::test::compile(
      read_text_file(qpath::test::source_path("paths/vertical_loop.yaml")), 0.7);
  CHECK_FALSE(parse_path_csv(csv_of(open), "open.csv").closed);
}

TEST_CASE("parse_path_csv: pathc's CSV of every example reads back, at any step") {
  // The reader refused a chord shorter than half the arc, which a coarse step gives on a curve:
  // mixed_3d at --step 50 was "position jumps by 20.9293 m over 50 m of arclength".
  const std::string file = (std::filesystem::temp_directory_path() /
                            ("qpath_test_path_csv_steps_" + std::to_string(::getpid()) + ".csv"))
                               .string();
  std::size_t examples = 0;
  for (const auto& entry : std::filesystem::directory_iterator(qpath::test::source_path("paths"))) {
    if (entry.path().extension() != ".yaml") continue;
    ++examples;
    for (const char* step : {"0.01", "1", "50", "200"}) {
      INFO(entry.path().filename().string() << " --step " << step);
      std::filesystem::remove(file);
      const auto r =
          qpath::test::run_tool(qpath::test::tool("pathc") + " " + entry.path().string() +
                                " --step " + step + " -q -o " + file);
      // (1: the free values of gate_course and figure_eight_free do not meet their constraints
      // at some coarse steps; pathc writes the path all the same.)
      REQUIRE((r.exit_code == 0 || r.exit_code == 1));
      REQUIRE(std::filesystem::exists(file));
      const std::string text = read_text_file(file);
      Path path;
      REQUIRE_NOTHROW(path = parse_path_csv(text, "p.csv"));
      CHECK(path.step_m == Approx(std::min(std::stod(step), path.samples.back().l_m)));
    }
  }
  CHECK(examples >= 9);
  std::filesystem::remove(file);
  // A jump longer than the arclength is still refused: 1.5 m over 1 m.
  const std::string header = path_csv_header() + "\n";
  CHECK_THROWS_WITH(parse_path_csv(header + "0,0,0,0,1,0,0,0,1,0,0,0,1,0,0,0,1,0,0,0,0,0,0,0\n" +
                                       "1,1.5,0,0,1,0,0,0,1,0,0,0,1,0,0,0,1,0,0,0,0,0,0,0\n",
                                   "p.csv"),
                    Catch::StartsWith("p.csv:3:3: position jumps by 1.5 m over 1 m of arclength"));
  // A chord of zero over a whole lap is a path (a circle sampled once per lap).
  CHECK_NOTHROW(
      parse_path_csv(header + "0,0,0,0,1,0,0,0,1,0,0,0,1,0,0,0,1,0,0,0,0,0,0,0\n" +
                         "6.283185307179586,0,0,0,1,0,0,0,1,0,0,0,1,0,0,0,1,0,0,0,0,0,0,0\n",
                     "p.csv"));
}
