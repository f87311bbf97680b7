// What the three tools share (README, "Conventions"): '-' for every input, one flag name and one
// default for one thing, whole-number flags that take only whole numbers, inputs with CRLF or a
// byte-order mark, and reports that say what they flew.
#include <catch2/catch.hpp>

#include <unistd.h>
#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>

#include "path_test_support.hpp"
#include "process_scratch.hpp"
#include "tool_runner.hpp"

using namespace qpath::test;
namespace fs = std::filesystem;

namespace {

const std::string kTrack = source_path("paths/race_track.yaml");
const std::string kCircle = source_path("paths/circle.yaml");
const std::string kHummingbird = source_path("share/vehicles/hummingbird.yaml");

fs::path scratch(const std::string& name) {
  return qpath::test::process_scratch("conventions") / name;
}

}  // namespace

TEST_CASE("conventions: a profile piped from pathcheck into pathsim, both through '-'") {
  // (In a subshell, so that the runner's redirections apply to the whole pipe.)
  const ToolResult r =
      run_tool(fmt::format("({} {} --profile-out - --accel-max 3 | {} {} --profile-in -)",
                           tool("pathcheck"), kTrack, tool("pathsim"), kTrack));
  CHECK(r.exit_code == 0);
  // The summary says what was flown: vehicle and commanded speed.
  CHECK_THAT(r.err, Catch::Contains("vehicle hummingbird (built in), speed profile <stdin> ("));
  CHECK_THAT(r.err, Catch::Contains("PCH on, reached the end"));
  // The old names still work: pathcheck --profile and pathsim --schedule.
  const fs::path profile = scratch("profile.csv");
  REQUIRE(run_tool(tool("pathcheck") + " " + kTrack + " --profile " + profile.string()).exit_code ==
          0);
  const ToolResult old =
      run_tool(tool("pathsim") + " " + kTrack + " --schedule " + profile.string() + " -q");
  CHECK(old.exit_code == 0);
  fs::remove_all(profile.parent_path());
}

TEST_CASE("conventions: --vehicle - reads standard input, and two inputs cannot both be '-'") {
  const std::string vehicle = qpath::read_text_file(kHummingbird);
  const ToolResult check =
      run_tool(tool("pathcheck") + " " + kTrack + " --vehicle - --speed 8", vehicle);
  CHECK(check.exit_code == 0);
  CHECK_THAT(check.err, Catch::Contains("vehicle hummingbird\n"));  // from the file, not built in
  const ToolResult sim =
      run_tool(tool("pathsim") + " " + kCircle + " --vehicle - --speed 5 -q", vehicle);
  CHECK(sim.exit_code == 0);
  const ToolResult two = run_tool(tool("pathcheck") + " - --vehicle - --speed 8", vehicle);
  CHECK(two.exit_code == 2);
  CHECK_THAT(two.err, Catch::Contains("PATH and --vehicle are both standard input ('-')"));
  // Every tool, by any name of standard input (pathc and pathsim read it twice and blamed the
  // second input: "unknown key 'closed' in the vehicle"); pathc -i reads its commands there.
  const std::string script = qpath::read_text_file(kTrack);
  for (const auto& [command, message] : std::vector<std::pair<std::string, std::string>>{
           {tool("pathc") + " - --vehicle - --speed 8", "SCRIPT and --vehicle"},
           {tool("pathc") + " /dev/stdin --vehicle /dev/fd/0 --speed 8",
            "SCRIPT (/dev/stdin) and --vehicle (/dev/fd/0)"},
           {tool("pathc") + " -i -", "SCRIPT and -i (its commands)"},
           {tool("pathsim") + " - --vehicle - -q", "PATH and --vehicle"},
           {tool("pathsim") + " - --profile-in /dev/stdin -q",
            "PATH (-) and --profile-in (/dev/stdin)"},
           {tool("pathcheck") + " /proc/self/fd/0 --vehicle - --speed 8",
            "PATH (/proc/self/fd/0) and --vehicle"}}) {
    const ToolResult r = run_tool(command, script);
    INFO(command << "\n" << r.err);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains(message) && Catch::Contains("both standard input"));
  }
  const ToolResult outputs =
      run_tool(tool("pathcheck") + " " + kTrack + " --speed 8 -o - --profile-out -");
  CHECK(outputs.exit_code == 2);
  CHECK_THAT(outputs.err, Catch::Contains("are both standard output"));
}

TEST_CASE("conventions: two outputs to standard output by any of its names are refused") {
  // '-' and /dev/stdout (or /dev/fd/1, or the file stdout goes to) wrote two tables into one
  // stream, exit 0.
  const ToolResult check =
      run_tool(tool("pathcheck") + " " + kTrack + " --speed 8 -o /dev/stdout --trajectory -");
  CHECK(check.exit_code == 2);
  CHECK_THAT(check.err,
             Catch::Contains("-o (/dev/stdout) and --trajectory (-) are both standard output; "
                             "only one can be"));
  CHECK(check.out.empty());
  const ToolResult sim =
      run_tool(tool("pathsim") + " " + kCircle + " --compare -o - --output-off /proc/self/fd/1 -q");
  CHECK(sim.exit_code == 2);
  CHECK_THAT(sim.err, Catch::Contains("are both standard output"));
  CHECK(sim.out.empty());
  const ToolResult fit =
      run_tool(tool("pathc") + " " + kTrack + " --speed 8 --fitted /dev/fd/1 -o - -q");
  CHECK(fit.exit_code == 2);
  CHECK_THAT(fit.err, Catch::Contains("-o (-) and --fitted (/dev/fd/1) are both standard output"));
  CHECK(fit.out.empty());
  // The file standard output is redirected to, by its name.
  const fs::path file = scratch("stdout.csv");
  const ToolResult redirected =
      run_tool(fmt::format("({} {} --speed 8 -o {} --profile-out - > {})", tool("pathcheck"),
                           kTrack, file.string(), file.string()));
  CHECK(redirected.exit_code == 2);
  CHECK_THAT(redirected.err,
             Catch::Contains(fmt::format("-o ({}) and --profile-out (-) are both standard output",
                                         file.string())));
  // /dev/null keeps nothing: an output there beside stdout going there too is one output.
  const ToolResult null = run_tool(fmt::format(
      "({} {} --speed 8 -o /dev/null --trajectory - > /dev/null)", tool("pathcheck"), kTrack));
  CHECK(null.exit_code == 0);
  // Another stream by its own name is another output, even on the same file as stdout.
  const ToolResult other = run_tool(fmt::format(
      "({} {} --speed 8 -o /dev/stderr --trajectory - -q 2>&1)", tool("pathcheck"), kTrack));
  CHECK(other.exit_code == 0);
  fs::remove_all(file.parent_path());
}

TEST_CASE("conventions: --vehicle defaults to the built-in paper's vehicle, the same as its file") {
  // Same numbers with the file and without it; only the label says where it came from.
  const ToolResult with_file =
      run_tool(tool("pathcheck") + " " + kTrack + " --vmax --vehicle " + kHummingbird);
  const ToolResult built_in = run_tool(tool("pathcheck") + " " + kTrack + " --vmax");
  REQUIRE(with_file.exit_code == 0);
  REQUIRE(built_in.exit_code == 0);
  const auto after_first_line = [](const std::string& s) { return s.substr(s.find('\n')); };
  CHECK(after_first_line(with_file.err) == after_first_line(built_in.err));
  CHECK_THAT(built_in.err, Catch::Contains("vehicle hummingbird (built in)"));
}

TEST_CASE("conventions: --margin is 0 by default in every tool") {
  for (const char* name : {"pathc", "pathcheck"}) {
    INFO(name);
    const ToolResult help = run_tool(tool(name) + " --help");
    CHECK_THAT(help.out, Catch::Contains("default 0: the limits themselves"));
  }
  // pathcheck at the default margin and at --margin 0 says the same.
  const std::string check = tool("pathcheck") + " " + kTrack + " --speed 9.3";
  CHECK(run_tool(check).err == run_tool(check + " --margin 0").err);
  CHECK(run_tool(check + " --margin 0.1").exit_code == 1);
  // --margin -0 is 0 (it said "margin >= -0 %").
  const ToolResult minus_zero = run_tool(check + " --margin -0");
  CHECK(minus_zero.err == run_tool(check).err);
  CHECK_THAT(minus_zero.err, Catch::Contains("margin >= 0 %"));
}

TEST_CASE("conventions: MCAP to a terminal is refused, naming the flag that asked for it") {
  // (script gives the tool a terminal for its standard output.)
  const std::vector<std::pair<std::string, std::string>> runs = {
      {tool("pathc") + " " + kCircle + " -o - --format mcap", "expected -o FILE.mcap or a pipe"},
      {tool("pathcheck") + " " + kTrack + " --speed 8 --trajectory - --trajectory-format ros2",
       "expected --trajectory FILE.mcap or a pipe"},
  };
  for (const auto& [run, expected] : runs) {
    INFO(run);
    const ToolResult r = run_tool("script -qec '" + run + "' /dev/null");
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.out, Catch::Contains("MCAP is binary and standard output is a terminal") &&
                          Catch::Contains(expected));
    CHECK(r.out.find("MCAP0") == std::string::npos);  // (no byte of MCAP's magic written)
  }
}

TEST_CASE("conventions: a numeric flag given as -0 is stored as 0, in every tool") {
  // Each pair runs the same but for the sign of a zero: the reports are the same bytes.
  const std::vector<std::pair<std::string, std::string>> runs = {
      {tool("pathcheck") + " " + kTrack + " --speed", ""},
      {tool("pathcheck") + " " + kTrack + " --speed 9 --profile-out - --start-speed",
       " > /dev/null"},
      {tool("pathsim") + " " + kCircle + " --speed 8 -o /dev/null --preview --preview-margin", ""},
  };
  for (const auto& [run, tail] : runs) {
    INFO(run);
    const ToolResult zero = run_tool(run + " 0" + tail);
    const ToolResult minus_zero = run_tool(run + " -0" + tail);
    CHECK(zero.exit_code != 2);
    CHECK(minus_zero.exit_code == zero.exit_code);
    CHECK(minus_zero.err == zero.err);
    CHECK(minus_zero.out == zero.out);
  }
}

TEST_CASE("conventions: whole-number flags take decimal digits only, in range") {
  const std::vector<std::string> bad = {
      tool("pathsim") + " " + kCircle + " --laps 0x10",
      tool("pathsim") + " " + kCircle + " --laps 0",
      tool("pathsim") + " " + kCircle + " --laps ''",
      tool("pathsim") + " " + kCircle + " --seed -1",
      tool("pathsim") + " " + kCircle + " --seed 99999999999999999999",
      tool("pathc") + " " + kCircle + " --max-samples -1",
      tool("pathc") + " " + kCircle + " --max-samples 1e3",
      tool("pathcheck") + " " + kCircle + " --speed 5 --worst -1",
  };
  for (const std::string& command : bad) {
    INFO(command);
    const ToolResult r = run_tool(command);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains("expected a whole number in ["));
    CHECK(r.err.size() < 200);  // one readable line, no 300-digit bound
  }
}

TEST_CASE(
    "conventions: an empty --wind, --turbulence, --speed-steps or --origin is an error, not "
    "'none'") {
  for (const char* flag : {"--wind ''", "--turbulence ''", "--speed-steps ''"}) {
    INFO(flag);
    const ToolResult r =
        run_tool(tool("pathsim") + " " + kCircle + " " + std::string(flag) + " -q");
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains("expected"));
  }
  const ToolResult storm = run_tool(tool("pathsim") + " " + kCircle + " --wind 1e300,0,0 -q");
  CHECK(storm.exit_code == 2);
  CHECK_THAT(storm.err, Catch::Contains("--wind: expected a wind of at most 150 m/s"));
  // (--origin '' said the mission "needs --origin")
  const ToolResult nowhere =
      run_tool(tool("pathcheck") + " " + kCircle + " --speed 5 --trajectory x.plan --origin ''");
  CHECK(nowhere.exit_code == 2);
  CHECK_THAT(nowhere.err, Catch::Contains("--origin: expected LAT,LON,ALT"));
}

TEST_CASE("conventions: CSV inputs with CRLF line ends or a byte-order mark read the same") {
  const ToolResult csv = run_tool(tool("pathc") + " " + kCircle + " -q --step 0.1");
  REQUIRE(csv.exit_code == 0);
  std::string crlf;
  for (const char c : csv.out) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const std::string bom = "\xEF\xBB\xBF" + csv.out;
  const std::string check = tool("pathcheck") + " - --speed 5";
  const ToolResult plain = run_tool(check, csv.out);
  REQUIRE(plain.exit_code == 0);
  CHECK(run_tool(check, crlf).err == plain.err);
  CHECK(run_tool(check, bom).err == plain.err);
  const std::string profile = "\xEF\xBB\xBFl_m,speed_mps\r\n0,5\r\n100,6\r\n";
  CHECK(run_tool(tool("pathsim") + " " + kCircle + " --profile-in - -q", profile).exit_code == 0);
  // A quoted header is still recognized as a CSV and named in the error.
  const ToolResult quoted = run_tool(tool("pathsim") + " - -q", "\"l_m\",\"x_m\"\n0,0\n");
  CHECK(quoted.exit_code == 2);
  CHECK_THAT(quoted.err, Catch::Contains("<stdin>:1:"));
  CHECK_THAT(quoted.err, Catch::Contains("l_m"));
}

TEST_CASE("conventions: straight-only summaries, long names and deep nesting read well") {
  const ToolResult straight =
      run_tool(tool("pathc") + " - --no-output", "commands:\n  - straight: {length_m: 10}\n");
  CHECK(straight.exit_code == 0);
  CHECK_THAT(straight.err, Catch::Contains("1 command, "));
  CHECK_THAT(straight.err, Catch::Contains("(straight throughout)"));
  CHECK(straight.err.find("inf") == std::string::npos);
  const ToolResult long_name =
      run_tool(tool("pathc") + " - --no-output",
               "name: " + std::string(100000, 'a') + "\ncommands: [{straight: {length_m: 1}}]\n");
  CHECK(long_name.exit_code == 2);
  CHECK_THAT(long_name.err, Catch::Contains("<stdin>:1:7: expected at most 200 characters"));
  CHECK(long_name.err.size() < 200);  // the name is not echoed
  const ToolResult deep = run_tool(tool("pathc") + " - --no-output", std::string(5000, '['));
  CHECK(deep.exit_code == 2);
  CHECK_THAT(deep.err, Catch::Contains("<stdin>:1:101: nesting deeper than 100 levels"));
}

TEST_CASE("conventions: pathc -i honours -o, --step and --margin, and --watch writes no CSV") {
  const fs::path csv = scratch("session.csv");
  const fs::path saved = scratch("session.yaml");
  const std::string lines = "straight 10\nturn 90\nsave " + saved.string() + "\n";
  const ToolResult r =
      run_tool(tool("pathc") + " -i --step 0.1 --speed 8 --margin 0.1 -o " + csv.string(), lines);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.err, Catch::Contains("wrote the path (259 samples) to " + csv.string()));
  // The path written is the saved script's (at the --step of the session)...
  CHECK(run_tool(tool("pathc") + " -q " + saved.string()).out ==
        qpath::read_text_file(csv.string()));
  // ...and the check used the margin: 8 m/s keeps 10 % on the straight (v_max 8.60 m/s), not in
  // the turn of radius 10 m.
  CHECK_THAT(r.out, Catch::Contains("max design velocity 8.60 m/s"));
  CHECK_THAT(r.out, Catch::Contains("INFEASIBLE"));
  CHECK(run_tool(tool("pathc") + " -i -o -", lines).exit_code == 2);  // would mix with replies
  const ToolResult watch = run_tool("timeout -s INT 3 " + tool("pathc") + " -w " + kCircle);
  CHECK(watch.out.empty());
  CHECK_THAT(watch.err, Catch::Contains("circle: 1 command"));
  fs::remove_all(csv.parent_path());
}

TEST_CASE("conventions: found in the reliability campaign (tests/reliability/campaign.py)") {
  // Hexadecimal is not a decimal number; usage errors are one line.
  for (const std::string& command : {tool("pathc") + " " + kCircle + " --step 0x10 --no-output",
                                     tool("pathsim") + " " + kCircle + " --speed 0x5 -q",
                                     tool("pathsim") + " " + kCircle + " --wind 0x10,0,0 -q"}) {
    INFO(command);
    const ToolResult r = run_tool(command);
    CHECK(r.exit_code == 2);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
  // An empty output name is an error, not "no output".
  for (const std::string& command :
       {tool("pathc") + " " + kCircle + " -o ''", tool("pathc") + " " + kCircle + " --plot ''",
        tool("pathcheck") + " " + kCircle + " --profile-out ''",
        tool("pathsim") + " " + kCircle + " --compare --output-off ''",
        tool("pathsim") + " " + kCircle + " --sweep speed=4 --plot ''",
        tool("pathsim") + " " + kCircle + " --sweep speed=4 --log-dir ''",
        tool("pathsim") + " " + kCircle + " --sweep speed=4 --shard ''",
        tool("pathsim") + " --envelope-of ''"}) {
    INFO(command);
    const ToolResult r = run_tool(command);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains("expected a file name, got ''") ||
                          Catch::Contains("expected I/N, got ''"));
  }
  // A gust's start is one number.
  CHECK(run_tool(tool("pathsim") + " " + kCircle + " --gust 1,5:1:0,3,0 -q").exit_code == 2);
  // A name too long for the file system fails before the other output is replaced.
  const fs::path kept = scratch("kept.yaml");
  { std::ofstream(kept) << "old\n"; }
  const std::string long_name = scratch(std::string(300, 'x') + ".csv").string();
  const ToolResult too_long = run_tool(tool("pathc") + " " + kCircle + " --speed 5 -q --fitted " +
                                       kept.string() + " -o " + long_name);
  CHECK(too_long.exit_code == 2);
  CHECK_THAT(too_long.err, Catch::Contains("file name longer than"));
  CHECK(qpath::read_text_file(kept.string()) == "old\n");
  // So does a plot folder that cannot be made.
  const ToolResult bad_plot = run_tool(tool("pathc") + " " + kCircle + " -q -o " + kept.string() +
                                       " --plot " + kept.string() + "/plots");
  CHECK(bad_plot.exit_code == 2);
  CHECK(qpath::read_text_file(kept.string()) == "old\n");
  // And one whose name is too long (a file system error is the user's input, not internal).
  const ToolResult long_plot =
      run_tool(tool("pathc") + " " + kCircle + " -q -o " + kept.string() + " --plot " + long_name);
  CHECK(long_plot.exit_code == 2);
  CHECK_THAT(long_plot.err, Catch::Contains("File name too long"));
  CHECK(qpath::read_text_file(kept.string()) == "old\n");
  // Outputs may go into the plot folder the run makes (pathc --help shows it; so may a sweep's).
  const fs::path fresh = scratch("fresh_plots");
  fs::remove_all(fresh);
  const ToolResult into = run_tool(tool("pathc") + " " + kCircle + " -q --plot " + fresh.string() +
                                   " -o " + (fresh / "circle.csv").string());
  CHECK(into.exit_code == 0);
  CHECK(fs::file_size(fresh / "circle.csv") > 1000000);
  const fs::path swept = scratch("fresh_sweep");
  fs::remove_all(swept);
  const ToolResult sweep =
      run_tool(tool("pathsim") + " " + kCircle + " -q --sweep speed=4,5 --plot " + swept.string() +
               " -o " + (swept / "table.csv").string());
  CHECK(sweep.exit_code == 0);
  CHECK(fs::exists(swept / "table.csv"));
  // A run that fails leaves no plot folder behind, nor the folders it made for it.
  const fs::path failed = scratch("failed_plots");
  fs::remove_all(failed);
  const ToolResult bad_script =
      run_tool(tool("pathc") + " - -q --plot " + (failed / "a" / "b").string() + " -o " +
                   (failed / "a" / "b" / "x.csv").string(),
               "commands:\n  - turn: {angle_deg: 90, axis: [1, 0, 0]}\n");
  CHECK(bad_script.exit_code == 2);
  CHECK_FALSE(fs::exists(failed));
  // A signal ignored by the caller (nohup) stays ignored: the output is complete.
  const fs::path out = scratch("hup.csv");
  const ToolResult hup = run_tool("(trap '' HUP; " + tool("pathc") + " " + kCircle + " -q -o " +
                                  out.string() + " & pid=$!; kill -HUP $pid; wait $pid)");
  CHECK(hup.exit_code == 0);
  CHECK(fs::file_size(out) > 1000000);
  fs::remove_all(out.parent_path());
}

TEST_CASE("conventions: pathcheck -q says it with the exit code; a session cannot save over -o") {
  const ToolResult quiet = run_tool(tool("pathcheck") + " " + kCircle + " --speed 5 -q");
  CHECK(quiet.exit_code == 0);
  CHECK(quiet.err.empty());
  CHECK(run_tool(tool("pathcheck") + " " + kCircle + " --speed 9.7 -q").exit_code == 1);
  const fs::path out = scratch("session_out.csv");
  const ToolResult r = run_tool(tool("pathc") + " -i -o " + out.string(),
                                "straight 10\nsave " + out.string() + "\n");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("is where -o writes the path"));
  CHECK(qpath::read_text_file(out.string()).rfind("l_m,", 0) == 0);  // the path, not a script
  fs::remove_all(out.parent_path());
}

TEST_CASE("conventions: a zero is written without its sign, in CSV and JSON") {
  // The circle's k2 is -0 at every sample (12,568 "-0" in its CSV, and in its JSON MCAP); the
  // race track's trajectory has -0 body rates. Each reads as 0, which pandas prints as -0.0.
  const auto has_negative_zero = [](const std::string& text) {
    for (const char* pattern : {",-0,", ",-0\n", "\n-0,", ":-0,", ":-0}", "[-0,", ",-0]", "[-0]"}) {
      if (text.find(pattern) != std::string::npos) return true;
    }
    return false;
  };
  const ToolResult path = run_tool(tool("pathc") + " " + kCircle + " -q");
  REQUIRE(path.exit_code == 0);
  CHECK_FALSE(has_negative_zero(path.out));
  const ToolResult trajectory =
      run_tool(tool("pathcheck") + " " + source_path("paths/race_track.yaml") +
               " --speed 8 --trajectory - -q");
  REQUIRE(trajectory.exit_code == 0);
  CHECK_FALSE(has_negative_zero(trajectory.out));
  const ToolResult json = run_tool(tool("pathc") + " " + kCircle +
                                   " -q --format mcap --encoding json --compression none");
  REQUIRE(json.exit_code == 0);
  CHECK_FALSE(has_negative_zero(json.out));
  // (The requirements, the speed profile and a sweep's table write their numbers the same way.)
  const ToolResult requirements =
      run_tool(tool("pathcheck") + " " + kCircle + " --speed 5 -o - -q --profile-out /dev/null");
  REQUIRE(requirements.exit_code == 0);
  CHECK_FALSE(has_negative_zero(requirements.out));
}

TEST_CASE("conventions: an output's extension is read in any case") {
  const fs::path upper = scratch("circle.MCAP");
  REQUIRE(run_tool(tool("pathc") + " " + kCircle + " -q -o " + upper.string()).exit_code == 0);
  std::ifstream in(upper, std::ios::binary);
  std::string magic(8, '\0');
  in.read(magic.data(), 8);
  CHECK(magic == std::string("\x89MCAP0\r\n", 8));  // MCAP, not a CSV named .MCAP
}

TEST_CASE("conventions: an unknown flag is named, with the nearest of the tool's own") {
  // CLI11 said "The following arguments were not expected: 8 --spede", its value first.
  const std::array<std::array<std::string, 3>, 4> cases = {{
      {"pathc", "--stpe 0.1", "unknown flag --stpe; did you mean --step?"},
      {"pathcheck", "--spede 8", "unknown flag --spede; did you mean --speed?"},
      {"pathcheck", "--speed 8 --trajectroy=t.csv",
       "unknown flag --trajectroy; did you mean "
       "--trajectory?"},
      {"pathsim", "--lap 2", "unknown flag --lap; did you mean --laps?"},
  }};
  for (const auto& [program, flags, said] : cases) {
    const ToolResult r = run_tool(tool(program) + " " + kTrack + " " + flags);
    INFO(program << " " << flags << "\n" << r.err);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains(said + " (see --help)"));
  }
  // Nothing near: the name alone; not a flag at all: CLI11's own words.
  const ToolResult far = run_tool(tool("pathcheck") + " " + kTrack + " --laps 2");
  CHECK(far.exit_code == 2);
  CHECK_THAT(far.err, Catch::Contains("error: unknown flag --laps (see --help)"));
  const ToolResult extra = run_tool(tool("pathc") + " " + kTrack + " extra.yaml");
  CHECK(extra.exit_code == 2);
  CHECK_THAT(extra.err, Catch::Contains("not expected: extra.yaml"));
}
