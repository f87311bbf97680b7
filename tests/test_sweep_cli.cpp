// pathsim --sweep on the command line: a row per flight, the same flight's row alone, shards that
// merge into the whole table (by hand, with GNU parallel and through the Slurm script), Ctrl-C
// that keeps the finished flights in a table marked incomplete, per-flight logs equal to
// single-flight logs, the envelope of a merged table, the envelope plots' names, and bad flags as
// exit 2.
#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <fmt/format.h>

#include "tool_runner.hpp"

using qpath::read_text_file;
using qpath::test::run_tool;
using qpath::test::tool;

namespace {

namespace fs = std::filesystem;

// A scratch folder of this process (ctest runs tests in parallel), removed at the end.
struct Scratch {
  fs::path dir;
  explicit Scratch(const std::string& name)
      : dir(fs::temp_directory_path() / fmt::format("qpath_sweep_{}_{}", ::getpid(), name)) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() { fs::remove_all(dir); }
  std::string operator/(const std::string& file) const { return (dir / file).string(); }
};

std::string src(const std::string& relative) {
  return std::string(QPATH_SOURCE_DIR) + "/" + relative;
}

// A short path (flights of a few ms) written into the scratch folder.
std::string short_path(const Scratch& s) {
  const std::string file = s / "short.yaml";
  std::FILE* f = std::fopen(file.c_str(), "w");
  std::fputs(
      "name: short\ncommands:\n  - straight: {length_m: 15}\n"
      "  - turn: {angle_deg: 90, radius_m: 8}\n  - straight: {length_m: 15}\n",
      f);
  std::fclose(f);
  return file;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

const char* kSweep = " --turbulence 0.5 --sweep speed=6,8,10 --sweep seed=1:3 --sweep pch=on,off";

}  // namespace

TEST_CASE("pathsim --sweep: a row per flight, and a flight's row is the same alone") {
  const Scratch s("rows");
  const std::string path = short_path(s);
  const auto r = run_tool(tool("pathsim") + " " + path + kSweep + " -o " + (s / "t.csv"));
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.err, Catch::Contains("18 of 18 flights flown"));
  const std::vector<std::string> rows = lines_of(read_text_file(s / "t.csv"));
  REQUIRE(rows.size() == 19);
  CHECK(rows[0].rfind("flight,speed_mps,pch,seed,vmax_mps,reached_end,", 0) == 0);
  // Flight 9: 8 m/s, seed 2, PCH off; alone, as a one-flight sweep with the plain flags.
  CHECK(rows[10].rfind("9,8,off,2,", 0) == 0);
  const auto alone = run_tool(tool("pathsim") + " " + path +
                              " --turbulence 0.5 --seed 2 --pch off " + "--sweep speed=8 -q");
  REQUIRE(alone.exit_code == 0);
  const std::vector<std::string> alone_rows = lines_of(alone.out);
  REQUIRE(alone_rows.size() == 2);
  // (Its row has no seed column, the seed not being swept there.)
  CHECK(alone_rows[1] == "0,8,off," + rows[10].substr(std::string("9,8,off,2,").size()));
  // The same sweep on one thread: the same bytes.
  const auto one = run_tool(tool("pathsim") + " " + path + kSweep + " --jobs 1 -q");
  CHECK(one.out == read_text_file(s / "t.csv"));
  // A vehicle on standard input is read once (it was read again for the sweep, and empty).
  const std::string racer = src("share/vehicles/racer.yaml");
  const auto file =
      run_tool(tool("pathsim") + " " + path + " --sweep speed=6 -q --vehicle " + racer);
  const auto piped = run_tool(tool("pathsim") + " " + path + " --sweep speed=6 -q --vehicle -",
                              read_text_file(racer));
  INFO(piped.err);
  CHECK(piped.exit_code == 0);
  CHECK(piped.out == file.out);
}

TEST_CASE("pathsim --shard: shards merge into the whole table, by hand, with GNU parallel, Slurm") {
  const Scratch s("shards");
  const std::string path = short_path(s);
  const std::string sweep = tool("pathsim") + " " + path + kSweep + " -q";
  REQUIRE(run_tool(sweep + " -o " + (s / "whole.csv")).exit_code == 0);
  const std::string whole = read_text_file(s / "whole.csv");
  const std::string merge = src("share/cluster/merge-sweep");
  // By hand, 4 shards of 18 flights (4 or 5 each).
  std::string shards;
  for (int i = 0; i < 4; ++i) {
    const std::string out = s / fmt::format("hand_{}.csv", i);
    REQUIRE(run_tool(sweep + fmt::format(" --shard {}/4 -o ", i) + out).exit_code == 0);
    shards += " " + out;
  }
  const auto merged = run_tool(merge + shards);
  INFO(merged.err);
  REQUIRE(merged.exit_code == 0);
  CHECK(merged.out == whole);
  // With GNU parallel, two at a time; through --sshlogin, as over machines (':' is this one, so
  // no ssh is needed here).
  const auto parallel = run_tool(fmt::format(
      "parallel --sshlogin 2/: {} --shard {{}}/5 -o {}/par_{{}}.csv ::: 0 1 2 3 4 && {} -o {} "
      "{}/par_0.csv "
      "{}/par_1.csv {}/par_2.csv {}/par_3.csv {}/par_4.csv",
      sweep, s.dir.string(), merge, s / "par.csv", s.dir.string(), s.dir.string(), s.dir.string(),
      s.dir.string(), s.dir.string()));
  INFO(parallel.err);
  REQUIRE(parallel.exit_code == 0);
  CHECK(read_text_file(s / "par.csv") == whole);
  const auto local = run_tool(
      fmt::format("parallel -j2 {} --shard {{}}/3 -o {}/loc_{{}}.csv ::: 0 1 2 && {} {}/loc_0.csv "
                  "{}/loc_1.csv {}/loc_2.csv",
                  sweep, s.dir.string(), merge, s.dir.string(), s.dir.string(), s.dir.string()));
  INFO(local.err);
  REQUIRE(local.exit_code == 0);
  CHECK(local.out == whole);
  // The Slurm array script, as three array tasks 1-3 would run it.
  std::string slurm;
  for (int task = 1; task <= 3; ++task) {
    slurm += fmt::format(
        "SLURM_ARRAY_TASK_ID={} SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_COUNT=3 "
        "SLURM_CPUS_PER_TASK=1 PATHSIM={} {} {} {}{} && ",
        task, tool("pathsim"), src("share/cluster/sweep.sbatch"), s / "campaign", path, kSweep);
  }
  const auto array = run_tool(slurm + merge + " " + (s / "campaign") + "/shard_*.csv");
  INFO(array.err);
  REQUIRE(array.exit_code == 0);
  CHECK(array.out == whole);
  // merge-sweep refuses shards out of order, an incomplete one and a missing one.
  const auto reversed = run_tool(merge + " " + (s / "hand_1.csv") + " " + (s / "hand_0.csv"));
  CHECK(reversed.exit_code == 1);
  CHECK_THAT(reversed.err, Catch::Contains("out of order"));
  const auto missing = run_tool(merge + " " + (s / "hand_0.csv") + " " + (s / "nope.csv"));
  CHECK(missing.exit_code == 1);
  CHECK_THAT(missing.err, Catch::Contains("missing or empty"));
  // The last shard missing (a lost array task) is caught too: each table says which shard of
  // how many flights it is. So are the shards of another sweep.
  const auto short_of_last = run_tool(merge + " " + (s / "hand_0.csv") + " " + (s / "hand_1.csv") +
                                      " " + (s / "hand_2.csv"));
  CHECK(short_of_last.exit_code == 1);
  CHECK(short_of_last.out.empty());  // (no half table on standard output)
  CHECK_THAT(short_of_last.err, Catch::Contains("shard 0/4, but 3 tables were given"));
  REQUIRE(run_tool(tool("pathsim") + " " + src("paths/circle.yaml") + kSweep +
                   " -q --shard 3/4 -o " + (s / "other_3.csv"))
              .exit_code == 0);
  const auto other = run_tool(merge + " " + (s / "hand_0.csv") + " " + (s / "hand_1.csv") + " " +
                              (s / "hand_2.csv") + " " + (s / "other_3.csv"));
  CHECK(other.exit_code == 1);
  CHECK_THAT(other.err, Catch::Contains("a shard of another sweep"));
  // A shard flown with another flag (a wind) was merged as one of the sweep's: refused, by the
  // digest of the flags on each shard's line. Another order of the other flags and another
  // --jobs are the same sweep.
  REQUIRE(run_tool(sweep + " --wind 1,0,0 --shard 3/4 -o " + (s / "windy_3.csv")).exit_code == 0);
  const auto windy = run_tool(merge + " " + (s / "hand_0.csv") + " " + (s / "hand_1.csv") + " " +
                              (s / "hand_2.csv") + " " + (s / "windy_3.csv"));
  CHECK(windy.exit_code == 1);
  CHECK_THAT(windy.err, Catch::Contains("flown with other flags"));
  const auto envelope_windy =
      run_tool("cat " + (s / "hand_0.csv") + " " + (s / "hand_1.csv") + " " + (s / "hand_2.csv") +
               " " + (s / "windy_3.csv") + " > " + (s / "windy.csv") + " && " + tool("pathsim") +
               " --envelope-of " + (s / "windy.csv") + " --envelope " + (s / "env.csv") + " -q");
  CHECK(envelope_windy.exit_code == 2);
  CHECK_THAT(envelope_windy.err, Catch::Contains("flown with other flags"));
  // (And numbers by value: --turbulence 0.50 is 0.5, --hedge-gain 4.0 its default 4.)
  REQUIRE(run_tool(tool("pathsim") + " -q -j 1 --shard 3/4 " + path +
                   " --sweep speed=6,8,10 --sweep seed=1:3 --sweep pch=on,off --turbulence 0.50 "
                   "--hedge-gain 4.0 -o " +
                   (s / "reordered_3.csv"))
              .exit_code == 0);
  const auto reordered = run_tool(merge + " " + (s / "hand_0.csv") + " " + (s / "hand_1.csv") +
                                  " " + (s / "hand_2.csv") + " " + (s / "reordered_3.csv"));
  INFO(reordered.err);
  CHECK(reordered.exit_code == 0);
  CHECK(reordered.out == whole);
  // The vehicle counts as read: from standard input, the racer for one shard and hummingbird
  // for the others had one digest (and the table mixed their v_max).
  const std::string stdin_sweep = tool("pathsim") + " " + path + kSweep + " -q --vehicle -";
  const auto shard_from_stdin = [&](int i, const char* vehicle, const std::string& out) {
    return run_tool(stdin_sweep + fmt::format(" --shard {}/4 -o ", i) + out,
                    read_text_file(src(fmt::format("share/vehicles/{}.yaml", vehicle))))
        .exit_code;
  };
  for (int i = 0; i < 4; ++i) {
    REQUIRE(shard_from_stdin(i, i == 3 ? "racer" : "hummingbird",
                             s / fmt::format("stdin_{}.csv", i)) == 0);
  }
  const auto mixed = run_tool(merge + " " + (s / "stdin_0.csv") + " " + (s / "stdin_1.csv") + " " +
                              (s / "stdin_2.csv") + " " + (s / "stdin_3.csv"));
  CHECK(mixed.exit_code == 1);
  CHECK_THAT(mixed.err, Catch::Contains("flown with other flags or inputs"));
  REQUIRE(shard_from_stdin(3, "hummingbird", s / "stdin_3b.csv") == 0);
  const auto same_vehicle = run_tool(merge + " " + (s / "stdin_0.csv") + " " + (s / "stdin_1.csv") +
                                     " " + (s / "stdin_2.csv") + " " + (s / "stdin_3b.csv"));
  INFO(same_vehicle.err);
  CHECK(same_vehicle.exit_code == 0);
  // So does the path: the same name, samples and length turning left instead of right (review:
  // merged, the table mixing two courses).
  fs::create_directory(s / "left");
  {
    std::ofstream(s / "left/short.yaml")
        << "name: short\ncommands:\n  - straight: {length_m: 15}\n"
           "  - turn: {angle_deg: -90, radius_m: 8}\n  - straight: {length_m: 15}\n";
  }
  REQUIRE(run_tool(tool("pathsim") + " " + (s / "left/short.yaml") + kSweep +
                   " -q --shard 3/4 -o " + (s / "left_3.csv"))
              .exit_code == 0);
  const auto left = run_tool(merge + " " + (s / "hand_0.csv") + " " + (s / "hand_1.csv") + " " +
                             (s / "hand_2.csv") + " " + (s / "left_3.csv"));
  CHECK(left.exit_code == 1);
  CHECK_THAT(left.err, Catch::Contains("flown with other flags or inputs"));
  // -o as pathsim's outputs: a symlink's target is written (the link stays), a folder refused.
  { std::ofstream(s / "target.csv") << "old\n"; }
  fs::create_symlink(s / "target.csv", s / "link.csv");
  REQUIRE(run_tool(merge + " -o " + (s / "link.csv") + shards).exit_code == 0);
  CHECK(fs::is_symlink(s / "link.csv"));
  CHECK(read_text_file(s / "target.csv") == whole);
  fs::create_directory(s / "folder");
  const auto folder = run_tool(merge + " -o " + (s / "folder") + shards);
  CHECK(folder.exit_code == 2);
  CHECK(fs::is_empty(s / "folder"));
  // An output that is one of the shards (by name or through a symlink) would be replaced by the
  // merge: refused, the shard kept. So is a symlink into a folder that does not exist (it had
  // exited 1 without a word).
  const std::string shard_0 = read_text_file(s / "hand_0.csv");
  fs::create_symlink(s / "hand_0.csv", s / "to_shard.csv");
  for (const std::string& out : {s / "hand_0.csv", s / "to_shard.csv"}) {
    const auto over_input = run_tool(merge + " -o " + out + shards);
    CHECK(over_input.exit_code == 2);
    CHECK_THAT(over_input.err, Catch::Contains("is also an input"));
    CHECK(read_text_file(s / "hand_0.csv") == shard_0);
  }
  fs::create_symlink(s / "no_folder/m.csv", s / "dangling.csv");
  const auto dangling = run_tool(merge + " -o " + (s / "dangling.csv") + shards);
  CHECK(dangling.exit_code == 2);
  CHECK_THAT(dangling.err, Catch::Contains("leads into no folder"));
  std::FILE* f = std::fopen((s / "hand_3.csv").c_str(), "a");
  std::fputs("# incomplete: 3 of 4 flights\n", f);
  std::fclose(f);
  const auto incomplete = run_tool(merge + " -o " + (s / "m.csv") + shards);
  CHECK(incomplete.exit_code == 1);
  CHECK_THAT(incomplete.err, Catch::Contains("incomplete"));
  CHECK_FALSE(fs::exists(s / "m.csv"));
  // The envelope of the merged table is the whole sweep's.
  REQUIRE(run_tool(sweep + " -o /dev/null --envelope " + (s / "env.csv")).exit_code == 0);
  const auto of = run_tool(tool("pathsim") + " --envelope-of " + (s / "par.csv") + " --envelope " +
                           (s / "env_of.csv"));
  INFO(of.err);
  REQUIRE(of.exit_code == 0);
  CHECK(read_text_file(s / "env_of.csv") == read_text_file(s / "env.csv"));
  CHECK(lines_of(read_text_file(s / "env.csv")).size() == 1 + 3 * 2);
}

TEST_CASE("pathsim --sweep: Ctrl-C keeps the finished flights in a table marked incomplete") {
  const Scratch s("interrupt");
  // 240 race-track flights on one thread, each logged into logs/ when it finishes; the stop comes
  // once the second log is there (however fast the machine or the build). It is SIGTERM, which
  // pathsim treats as Ctrl-C's SIGINT: a shell script's background job ignores SIGINT (POSIX),
  // and pathsim leaves an ignored signal ignored.
  const std::string logs = s / "logs";
  const std::string command = fmt::format(
      "{} {} --turbulence 0.5 --sweep speed=6:13:0.5 --sweep seed=1:8 --sweep pch=on,off "
      "--jobs 1 -o {} --log-dir {} & pid=$!; i=0; while [ ! -e {}/flight_0001.csv ] && "
      "[ $i -lt 3000 ]; do sleep 0.1; i=$((i+1)); done; kill -TERM $pid; wait $pid; echo rc=$?",
      tool("pathsim"), src("paths/race_track.yaml"), s / "t.csv", logs, logs);
  const auto r = run_tool("sh -c '" + command + "'");
  INFO(r.err);
  CHECK_THAT(r.out, Catch::Contains("rc=130"));
  CHECK_THAT(r.err, Catch::Contains("interrupted"));
  const std::vector<std::string> lines = lines_of(read_text_file(s / "t.csv"));
  REQUIRE(lines.size() >= 2);
  CHECK(lines.front().rfind("flight,speed_mps,", 0) == 0);
  CHECK(lines.back().rfind("# incomplete: ", 0) == 0);
  const std::size_t rows = lines.size() - 2;
  CHECK(rows >= 2);
  CHECK(rows < 240);
  CHECK_THAT(lines.back(), Catch::Contains(fmt::format("{} of 240 flights", rows)));
  // The rows are the first flights in order, whole; each has its log, and the flight that was
  // stopped left none (nor any temporary file).
  for (std::size_t i = 0; i < rows; ++i) CHECK(lines[i + 1].rfind(fmt::format("{},", i), 0) == 0);
  std::size_t log_files = 0;
  for (const auto& entry : fs::directory_iterator(logs)) {
    CHECK(entry.path().filename().string().rfind("flight_", 0) == 0);
    ++log_files;
  }
  CHECK(log_files == rows);
  for (const auto& entry : fs::directory_iterator(s.dir)) {
    CHECK(entry.path().filename().string().rfind(".t.csv", 0) != 0);
  }
}

TEST_CASE("pathsim --sweep --log-dir: each flight's log is the single flight's") {
  const Scratch s("logs");
  const std::string path = short_path(s);
  const auto r =
      run_tool(tool("pathsim") + " " + path +
               " --sweep speed=6,9 --sweep pch=on,off -q -o /dev/null --log-dir " + (s / "logs"));
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto single =
      run_tool(tool("pathsim") + " " + path + " --speed 9 --pch on -q -o " + (s / "single.csv"));
  REQUIRE(single.exit_code == 0);
  CHECK(read_text_file(s / "logs/flight_0002.csv") == read_text_file(s / "single.csv"));
  CHECK(fs::exists(s / "logs/flight_0003.csv"));
  const auto mcap =
      run_tool(tool("pathsim") + " " + path +
               " --sweep speed=6 -q -o /dev/null --format mcap --log-dir " + (s / "mcap"));
  REQUIRE(mcap.exit_code == 0);
  CHECK(read_text_file(s / "mcap/flight_0000.mcap").substr(1, 4) == "MCAP");
  // The table or the envelope named as one of the logs is refused (the table replaced the log).
  for (const std::string& table :
       {s / "logs/flight_0001.csv", s / "logs/../logs//flight_0000.csv"}) {
    const auto clash = run_tool(tool("pathsim") + " " + path + " --sweep speed=6,9 -q -o " + table +
                                " --log-dir " + (s / "logs"));
    INFO(clash.err);
    CHECK(clash.exit_code == 2);
    CHECK_THAT(clash.err, Catch::Contains("is also a flight's log"));
  }
  CHECK(read_text_file(s / "logs/flight_0001.csv").substr(0, 4) == "t_s,");  // still the log
  // Logs of another sweep (more flights, other digits, the other format) are refused, not left
  // beside this sweep's as if they were its flights; a shard of the same sweep may write there.
  const std::string before = read_text_file(s / "logs/flight_0003.csv");
  for (const std::string& other :
       {std::string(" --sweep speed=6,9"),
        std::string(" --sweep speed=6,9 --sweep pch=on,off --format mcap")}) {
    const auto refused = run_tool(tool("pathsim") + " " + path + other +
                                  " -q -o /dev/null --log-dir " + (s / "logs"));
    INFO(refused.err);
    CHECK(refused.exit_code == 2);
    CHECK_THAT(refused.err, Catch::Contains("flight_0000.csv to flight_0003.csv") ||
                                Catch::Contains("flight_0002.csv to flight_0003.csv"));
    CHECK_THAT(refused.err, Catch::Contains("of another sweep"));
  }
  CHECK(read_text_file(s / "logs/flight_0003.csv") == before);
  const auto shard = run_tool(tool("pathsim") + " " + path +
                              " --sweep speed=6,9 --sweep pch=on,off --shard 1/2 -q -o /dev/null "
                              "--log-dir " +
                              (s / "logs"));
  INFO(shard.err);
  CHECK(shard.exit_code == 0);
  CHECK(read_text_file(s / "logs/flight_0003.csv") == before);
}

TEST_CASE("pathsim --sweep: a turbulence axis flies --seed's seed") {
  const Scratch s("turbulence_seed");
  const std::string sweep =
      tool("pathsim") + " " + short_path(s) + " --speed 8 -q --sweep turbulence=1,2";
  const auto table = [&](const std::string& flags) {
    const auto r = run_tool(sweep + flags);
    INFO(r.err);
    CHECK(r.exit_code == 0);
    return r.out;
  };
  const std::string seed_1 = table(""), seed_7 = table(" --seed 7");
  CHECK(seed_7 != seed_1);
  CHECK(table(" --seed 1") == seed_1);  // 1 is the default seed
  CHECK(lines_of(seed_7).size() == 3);
  // The same flights as with the default scale length given: the axis replaces only sigma.
  CHECK(table(" --turbulence 5:50 --seed 7") == seed_7);
}

TEST_CASE("pathsim --sweep: bad flags are exit 2 with what was expected") {
  const Scratch s("errors");
  const std::string path = short_path(s);
  const std::string pathsim = tool("pathsim") + " " + path;
  const auto expect = [](const qpath::test::ToolResult& r, const std::string& text) {
    INFO(r.err);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains(text));
  };
  expect(run_tool(pathsim + " --sweep velocity=1:2:1"), "NAME one of speed");
  const auto seed_alone = run_tool(pathsim + " --sweep seed=1:3");
  expect(seed_alone, "--turbulence");
  CHECK_THAT(seed_alone.err, !Catch::Contains("flights on"));  // refused before the banner
  expect(run_tool(pathsim + " --sweep speed=5 --shard 4/4"), "0 <= I < N");
  expect(run_tool(pathsim + " --shard 0/2"), "only meaningful with --sweep");
  expect(run_tool(pathsim + " --sweep pch=on,off --compare"), "--sweep pch=on,off");
  expect(run_tool(pathsim + " --sweep speed=5 -o " + (s / "t.mcap")), "table is CSV");
  expect(run_tool(pathsim + " --sweep speed=5 --vehicle " + src("share/vehicles/hummingbird.yaml") +
                  " --sweep vehicle=" + src("share/vehicles/hummingbird.yaml")),
         "both name the vehicle");
  expect(run_tool(pathsim + " --speed 5 --sweep speed=6,7"), "replaces --speed");
  expect(run_tool(pathsim + " --gust 1:1:0,1,0 --sweep gust=none"), "replaces --gust");
  expect(run_tool(pathsim + " --wind 1,0,0 --sweep wind=0,1,0"), "replaces --wind");
  expect(run_tool(pathsim + " --pch off --sweep pch=on"), "replaces --pch");
  expect(run_tool(pathsim + " --turbulence 1 --seed 99 --sweep seed=3"), "replaces --seed");
  expect(run_tool(pathsim + " --sweep speed=5 --log-rate 10"), "expected --log-dir DIR");
  expect(run_tool(pathsim + " --sweep speed=5 --format mcap"), "expected --log-dir DIR");
  expect(run_tool(pathsim + " --sweep speed=5 --log-dir " + (s / "logs") + " --encoding json"),
         "--encoding is for MCAP output");
  expect(run_tool(tool("pathsim") + " --envelope-of t.csv --envelope e.csv -j 2"),
         "--jobs is not used by --envelope-of");
  expect(run_tool(tool("pathsim") + " --envelope-of " + (s / "none.csv") + " --envelope x.csv"),
         "cannot read");
  expect(run_tool(tool("pathsim") + " --envelope-of " + path), "--envelope FILE.csv or --plot");
  // An envelope that cannot be written fails before any flight, and the table is not replaced.
  std::FILE* f = std::fopen((s / "old.csv").c_str(), "w");
  std::fputs("old\n", f);
  std::fclose(f);
  expect(run_tool(pathsim + " --sweep speed=5 -o " + (s / "old.csv") + " --envelope " +
                  (s / "no/such/folder/e.csv")),
         "e.csv");
  CHECK(read_text_file(s / "old.csv") == "old\n");
  // A sweep at scheduled speeds has a table but no envelope.
  const auto steps = run_tool(pathsim + " --speed-steps 0:5 --sweep pch=on,off -q");
  CHECK(steps.exit_code == 0);
  CHECK(lines_of(steps.out).size() == 3);
  expect(run_tool(pathsim + " --speed-steps 0:5 --sweep pch=on,off -q --envelope " + (s / "e.csv")),
         "over constant speeds");
  // A bad value fails before any flight, and the table is not written.
  expect(run_tool(pathsim + " --sweep speed=5,2000 -o " + (s / "t.csv")), "2000");
  CHECK_FALSE(fs::exists(s / "t.csv"));
}

namespace {

// The files in a folder, by name.
std::vector<std::string> files_in(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

TEST_CASE("pathsim --sweep --plot: NAME_envelope, one per vehicle named after its file") {
  const Scratch s("plot");
  const std::string path = short_path(s);
  const std::string pathsim = tool("pathsim") + " " + path + " -q -o /dev/null --sweep speed=5,7 ";
  const auto one = run_tool(pathsim + "--plot " + (s / "one"));
  INFO(one.err);
  REQUIRE(one.exit_code == 0);
  CHECK(files_in(s / "one") ==
        std::vector<std::string>{"short_envelope.csv", "short_envelope.png", "short_envelope.svg"});
  const std::string vehicles =
      src("share/vehicles/hummingbird.yaml") + "," + src("share/vehicles/racer.yaml");
  const auto two = run_tool(pathsim + "--sweep vehicle=" + vehicles + " --plot " + (s / "two"));
  INFO(two.err);
  REQUIRE(two.exit_code == 0);
  CHECK(files_in(s / "two") ==
        std::vector<std::string>{"short_envelope_hummingbird.csv", "short_envelope_hummingbird.png",
                                 "short_envelope_hummingbird.svg", "short_envelope_racer.csv",
                                 "short_envelope_racer.png", "short_envelope_racer.svg"});
  // The racer's plot has the racer's rows only.
  CHECK(read_text_file(s / "two/short_envelope_racer.csv").find("hummingbird") ==
        std::string::npos);
  // Two files of one name: numbered in the axis's order.
  fs::create_directories(s / "a");
  fs::create_directories(s / "b");
  fs::copy_file(src("share/vehicles/hummingbird.yaml"), s / "a/v.yaml");
  fs::copy_file(src("share/vehicles/racer.yaml"), s / "b/v.yaml");
  const auto same = run_tool(pathsim + "--sweep vehicle=" + (s / "a/v.yaml") + "," +
                             (s / "b/v.yaml") + " --plot " + (s / "same"));
  INFO(same.err);
  REQUIRE(same.exit_code == 0);
  CHECK(files_in(s / "same") ==
        std::vector<std::string>{"short_envelope_1.csv", "short_envelope_1.png",
                                 "short_envelope_1.svg", "short_envelope_2.csv",
                                 "short_envelope_2.png", "short_envelope_2.svg"});
  CHECK(read_text_file(s / "same/short_envelope_2.csv").find("b/v.yaml") != std::string::npos);
  // One speed swept: drawn without gnuplot's warnings (an empty x range, twice), and its SVG
  // has no v_max line beyond its axis (the short path's v_max is far above 5 m/s).
  const auto single = run_tool(tool("pathsim") + " " + path + " -q -o /dev/null --sweep speed=5 " +
                               "--plot " + (s / "single"));
  REQUIRE(single.exit_code == 0);
  CHECK(single.err.empty());
  const std::string svg = read_text_file(s / "single/short_envelope.svg");
  CHECK(svg.find("v_max") == std::string::npos);
  CHECK(svg.find("PCH, median") != std::string::npos);
}

TEST_CASE("sweep.sbatch: a stepped array flies every shard once; a list of tasks is refused") {
  const Scratch s("stepped");
  const std::string path = short_path(s);
  const std::string whole = run_tool(tool("pathsim") + " " + path + kSweep + " -q").out;
  REQUIRE(!whole.empty());
  // --array=0-4:2 runs tasks 0, 2, 4 (3 shards); --array=1-7:3 runs 1, 4, 7. The shard was
  // TASK_ID - MIN: shards 0, 2 and 4 of 3, the last two refused by pathsim, shard 1 never flown.
  struct Array {
    int min, max, step;
  };
  for (const Array a : {Array{0, 4, 2}, Array{1, 7, 3}}) {
    const std::string campaign = s / fmt::format("campaign_{}_{}", a.min, a.step);
    std::string script;
    for (int task = a.min; task <= a.max; task += a.step) {
      script += fmt::format(
          "SLURM_ARRAY_TASK_ID={} SLURM_ARRAY_TASK_MIN={} SLURM_ARRAY_TASK_MAX={} "
          "SLURM_ARRAY_TASK_STEP={} SLURM_ARRAY_TASK_COUNT=3 SLURM_CPUS_PER_TASK=1 PATHSIM={} "
          "{} {} {}{} && ",
          task, a.min, a.max, a.step, tool("pathsim"), src("share/cluster/sweep.sbatch"), campaign,
          path, kSweep);
    }
    const auto merged =
        run_tool(script + src("share/cluster/merge-sweep") + " " + campaign + "/shard_*.csv");
    INFO(merged.err);
    REQUIRE(merged.exit_code == 0);
    CHECK(merged.out == whole);
  }
  // --array=1,4,9 (not evenly stepped) and a task off the step: refused, nothing flown.
  for (const std::string vars : {"SLURM_ARRAY_TASK_ID=4 SLURM_ARRAY_TASK_MIN=1 "
                                 "SLURM_ARRAY_TASK_MAX=9 SLURM_ARRAY_TASK_COUNT=3",
                                 "SLURM_ARRAY_TASK_ID=3 SLURM_ARRAY_TASK_MIN=0 "
                                 "SLURM_ARRAY_TASK_MAX=4 SLURM_ARRAY_TASK_STEP=2 "
                                 "SLURM_ARRAY_TASK_COUNT=3"}) {
    const auto refused =
        run_tool(vars + " PATHSIM=" + tool("pathsim") + " " + src("share/cluster/sweep.sbatch") +
                 " " + (s / "refused") + " " + path + kSweep);
    INFO(vars);
    CHECK(refused.exit_code == 2);
    CHECK_THAT(refused.err, Catch::Contains("expected evenly stepped tasks"));
    CHECK_FALSE(fs::exists(s / "refused"));
  }
}

TEST_CASE("merge-sweep: shards in a folder named NAME=VALUE, paths ./x and x of one sweep") {
  const Scratch s("names");
  const std::string path = short_path(s);
  const std::string whole = run_tool(tool("pathsim") + " " + path + kSweep + " -q").out;
  fs::create_directory(s.dir / "speed=8");
  // From the scratch folder: the path as short.yaml and as ./short.yaml (one sweep), the shards as
  // speed=8/s_I.csv, which awk took for assignments (and then read standard input).
  const std::string cd = "cd " + s.dir.string() + " && ";
  for (const auto& [shard, name] : {std::pair{0, "short.yaml"}, {1, "./short.yaml"}}) {
    REQUIRE(run_tool(cd + tool("pathsim") + " " + name + kSweep +
                     fmt::format(" -q --shard {}/2 -o speed=8/s_{}.csv", shard, shard))
                .exit_code == 0);
  }
  const auto merged = run_tool(cd + src("share/cluster/merge-sweep") +
                               " speed=8/s_0.csv speed=8/s_1.csv < /dev/null");
  INFO(merged.err);
  REQUIRE(merged.exit_code == 0);
  CHECK(merged.out == whole);
  // Another path is still another sweep.
  REQUIRE(run_tool(cd + tool("pathsim") + " " + src("paths/circle.yaml") + kSweep +
                   " -q --shard 1/2 -o speed=8/c_1.csv")
              .exit_code == 0);
  const auto other = run_tool(cd + src("share/cluster/merge-sweep") +
                              " speed=8/s_0.csv speed=8/c_1.csv < /dev/null");
  CHECK(other.exit_code == 1);
  CHECK_THAT(other.err, Catch::Contains("a shard of another sweep"));
}

TEST_CASE(
    "pathsim --envelope-of: NaN, negative and non-numeric values are refused at their place") {
  const Scratch s("nonfinite");
  const std::string path = short_path(s);
  REQUIRE(run_tool(tool("pathsim") + " " + path + kSweep + " -q -o " + (s / "t.csv")).exit_code ==
          0);
  const std::vector<std::string> lines = lines_of(read_text_file(s / "t.csv"));
  const auto fields_of = [](const std::string& line) {
    std::vector<std::string> fields;
    std::stringstream in(line);
    for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
    return fields;
  };
  const std::vector<std::string> header = fields_of(lines[0]);
  const auto index_of = [&header](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  // The column (from 1) where field `name` of a line starts.
  const auto column_of = [&](const std::string& line, const std::string& name) {
    std::size_t at = 0;
    for (std::size_t i = 0; i < index_of(name); ++i) at = line.find(',', at) + 1;
    return at + 1;
  };
  // Writes bad.csv: the table with field `name` of its second flight set to value; its row.
  const auto with = [&](const std::string& name, const std::string& value) {
    std::vector<std::string> fields = fields_of(lines[2]);
    fields[index_of(name)] = value;
    std::string row;
    for (const std::string& f : fields) row += (row.empty() ? "" : ",") + f;
    std::string text;
    for (std::size_t i = 0; i < lines.size(); ++i) text += (i == 2 ? row : lines[i]) + "\n";
    std::ofstream(s / "bad.csv") << text;
    return row;
  };
  for (const auto& [name, value] : {std::pair{"max_cross_track_m", "nan"},
                                    {"max_cross_track_m", "-inf"},
                                    {"max_cross_track_m", "-0.5"},
                                    {"speed_mps", "nan"},
                                    {"speed_mps", "inf"},
                                    {"vmax_mps", "-1"},
                                    {"max_cross_track_m", "0.1x"}}) {
    const std::string row = with(name, value);
    const auto r = run_tool(tool("pathsim") + " --envelope-of " + (s / "bad.csv") + " --envelope " +
                            (s / "e.csv"));
    INFO(name << " = " << value << ": " << r.err);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains(fmt::format("bad.csv:3:{}:", column_of(row, name))) &&
                          Catch::Contains(name));
    CHECK_FALSE(fs::exists(s / "e.csv"));
  }
  // A diverged flight's infinite error is an error still, and taken.
  with("max_cross_track_m", "inf");
  CHECK(run_tool(tool("pathsim") + " --envelope-of " + (s / "bad.csv") + " --envelope " +
                 (s / "e.csv"))
            .exit_code == 0);
}

TEST_CASE("pathsim --envelope-of: shard tables back to back are every shard once, or refused") {
  // An audit: shards 0, 1 and 3 of 4 cat'ed together gave an envelope of 3 flights, exit 0.
  const Scratch s("envelope_shards");
  const std::string path = short_path(s);
  const std::string sweep = tool("pathsim") + " " + path + " --sweep speed=5,7 --sweep pch=on,off";
  std::vector<std::string> shard(4);
  for (int i = 0; i < 4; ++i) {
    const auto r = run_tool(sweep + fmt::format(" -q --shard {}/4", i));
    REQUIRE(r.exit_code == 0);
    shard[static_cast<std::size_t>(i)] = r.out;
  }
  const auto whole = run_tool(sweep + " -q -o /dev/null --envelope -");
  REQUIRE(whole.exit_code == 0);
  const auto envelope_of = [&](const std::string& table) {
    return run_tool(tool("pathsim") + " --envelope-of - --envelope - -q", table);
  };
  const auto all = envelope_of(shard[0] + shard[1] + shard[2] + shard[3]);
  CHECK(all.exit_code == 0);
  CHECK(all.out == whole.out);
  const auto missing = envelope_of(shard[0] + shard[1] + shard[3]);
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.err, Catch::Contains("3 of its 4 shards, 3 of 4 flights"));
  const auto twice = envelope_of(shard[0] + shard[1] + shard[1] + shard[2] + shard[3]);
  CHECK(twice.exit_code == 2);
  CHECK_THAT(twice.err, Catch::Contains("shard 1/4 twice"));
  // A row deleted from a shard is named as a row (it was blamed on a missing shard): each
  // shard's table is its header, its flight's row and its shard line.
  const auto without_row = [](std::string table) {
    const std::size_t row = table.find('\n') + 1;
    return table.erase(row, table.find('\n', row) + 1 - row);
  };
  const auto gap = envelope_of(shard[0] + shard[1] + without_row(shard[2]) + shard[3]);
  CHECK(gap.exit_code == 2);
  CHECK_THAT(gap.err, Catch::Contains("no row of flight 2, though flight 3 is there"));
  const auto last = envelope_of(shard[0] + shard[1] + shard[2] + without_row(shard[3]));
  CHECK(last.exit_code == 2);
  CHECK_THAT(last.err, Catch::Contains("every one of its 4 shards, but 3 of their 4 flights"));
}
