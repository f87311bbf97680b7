// Reading scripts: every malformed input gets one clear error naming file:line:column.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "path_test_support.hpp"
#include "qpath/io/yaml/vehicle_yaml.hpp"

using namespace qpath;

namespace {

// A name for a message: every byte outside printable ASCII as \xNN.
std::string testing_escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    out += u >= 0x20 && u < 0x7F ? std::string(1, c) : fmt::format("\\x{:02X}", u);
  }
  return out;
}

// The message of the InputError that parsing and compiling the script throws ("" if none).
std::string error_of(const std::string& yaml, std::size_t max_samples = 50'000'000) {
  try {
    GenerateOptions options;
    options.max_samples = max_samples;
    generate_path(parse_script(yaml, "bad.yaml"), options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("parse_script: reads every documented key") {
  const Script s = parse_script(R"(
name: demo
closed: true
start: {position_m: [1, 2, -3], heading_deg: 45, climb_deg: 5, settled: true}
defaults: {radius_m: 20, omega_n_1pm: 2, ramp_m: 1.5, step_m: 0.02}
commands:
  - straight: {length_m: 10}
  - turn: {angle_deg: -90, axis: [0, 1, 0], kmax_1pm: 0.25, omega_n_1pm: 3, ramp_m: 0}
  - climb: {by_deg: 10}
  - climb: {to_deg: 0, radius_m: 40}
  - helix: {angle_deg: 360, cylinder_radius_m: 12, axis: [0, 0, -1]}
)",
                                "demo.yaml");
  CHECK(s.name == "demo");
  CHECK(s.closed);
  CHECK(s.start.position_m == Eigen::Vector3d(1, 2, -3));
  CHECK(s.start.heading_deg == 45.0);
  CHECK(s.start.settled);
  CHECK(s.defaults.kmax_1pm == 1.0 / 20.0);
  CHECK(s.defaults.step_m == 0.02);
  REQUIRE(s.commands.size() == 5);
  const auto& turn = std::get<Turn>(s.commands[1].kind);
  CHECK(turn.angle_deg == -90.0);
  CHECK(turn.axis_N == Eigen::Vector3d(0, 1, 0));
  CHECK(*s.commands[1].overrides.kmax_1pm == 0.25);
  CHECK(*s.commands[1].overrides.ramp_m == 0.0);
  CHECK(s.commands[1].where.line == 8);
  CHECK(s.commands[1].where.column == 5);
  CHECK(*std::get<Climb>(s.commands[3].kind).to_deg == 0.0);
  CHECK(*s.commands[3].overrides.kmax_1pm == 1.0 / 40.0);
  CHECK(std::get<Helix>(s.commands[4].kind).cylinder_radius_m == 12.0);
}

TEST_CASE("parse_script: the defaults are the documented ones") {
  const Script s = parse_script("commands:\n  - straight: {length_m: 1}\n", "d.yaml");
  CHECK(s.defaults.kmax_1pm == 0.1);
  CHECK(s.defaults.omega_n_1pm == 1.0);
  CHECK(s.defaults.ramp_m == 0.0);
  CHECK(s.defaults.step_m == 0.01);
  CHECK(s.start.position_m == Eigen::Vector3d::Zero());
  CHECK_FALSE(s.closed);
}

TEST_CASE("format_script: writes a script that compiles to the identical path") {
  const Script original = load_script(test::source_path("paths/mixed_3d.yaml"));
  const std::string text = format_script(original);
  const Script again = parse_script(text, "again.yaml");
  CHECK(format_script(again) == text);
  const Path a = generate_path(original);
  const Path b = generate_path(again);
  REQUIRE(a.samples.size() == b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    REQUIRE(a.samples[i].r_N == b.samples[i].r_N);
    REQUIRE(a.samples[i].k1 == b.samples[i].k1);
  }
}

namespace {

std::string utf8(char32_t cp) {
  std::string out;
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
  return out;
}

// Whether a name holds an ASCII control character (C0 or DEL), which names may not hold: the
// reader refuses them (names are echoed on terminals), with its own message.
bool has_control(const std::string& name) {
  return std::any_of(name.begin(), name.end(), [](char c) {
    return static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) == 0x7F;
  });
}

// Names: YAML's special characters, unicode (with the C1 controls and the characters YAML does
// not take as they are), every ASCII control character alone and inside a name, and 2000 seeded
// random names from all of those, 500 of them with a control character.
std::vector<std::string> awkward_names() {
  std::vector<std::string> names = {"say \"hi\"",
                                    "C:\\paths\\track",
                                    "\\",
                                    "\"",
                                    "\\\"",
                                    "\\x41 is not an escape",
                                    "'single' quotes",
                                    "# not a comment",
                                    "key: value",
                                    "- not a list",
                                    "{flow}, [seq]",
                                    "  spaces around  ",
                                    "&anchor *alias !tag %directive @ `",
                                    "null",
                                    "true",
                                    "ünïcödé ✈ 🚁 路径",
                                    utf8(0x85) + utf8(0xA0) + utf8(0x2028) + utf8(0x2029) +
                                        utf8(0xFEFF) + utf8(0xFFFE) + utf8(0xFFFF)};
  for (char32_t c = 0; c < 0x20; ++c) {
    names.push_back(std::string(1, static_cast<char>(c)));
    std::string inside = "a";  // (append, not "a" + ...: GCC 12 warns -Wrestrict on that)
    inside += static_cast<char>(c);
    inside += 'b';
    names.push_back(inside);
  }
  names.push_back("\x7F");
  for (char32_t c = 0x80; c <= 0x9F; ++c) names.push_back("c1 " + utf8(c));
  const std::vector<char32_t> pool = {'"',    '\\',   '\'',   ':',    '#',    ' ',     '{',
                                      '[',    '&',    0x85,   0xA0,   0xE9,   0x2028,  0x2029,
                                      0xFEFF, 0xFFFD, 0xFFFE, 0xFFFF, 0x4E2D, 0x1F681, 0x10FFFF};
  std::mt19937 random(20261224);
  std::uniform_int_distribution<int> kind(0, 2), length(1, 24), printable(0x20, 0x7E),
      control(0, 0x20), c1(0x80, 0x9F);
  std::uniform_int_distribution<std::size_t> from_pool(0, pool.size() - 1);
  for (int n = 0; n < 2000; ++n) {
    std::string name;
    for (int i = length(random); i > 0; --i) {
      const int k = kind(random);
      name += utf8(k == 0   ? static_cast<char32_t>(printable(random))
                   : k == 1 ? static_cast<char32_t>(c1(random))
                            : pool[from_pool(random)]);
    }
    if (n % 4 == 0) {  // a control character somewhere (0x20 stands for DEL)
      const int c = control(random);
      name.insert(name.size() / 2, 1, static_cast<char>(c == 0x20 ? 0x7F : c));
    }
    names.push_back(name);
  }
  return names;
}

}  // namespace

TEST_CASE("format_script, format_vehicle: any name reads back as the same bytes") {
  // A name with a quote or a backslash wrote `name: "say "hi""`, which did not compile back.
  Script script = parse_script("commands:\n  - straight: {length_m: 10}\n", "s.yaml");
  script.name = "say \"hi\"";
  CHECK_THAT(format_script(script), Catch::StartsWith("name: \"say \\\"hi\\\"\"\n"));
  script.name = "C:\\paths\\track";
  CHECK_THAT(format_script(script), Catch::StartsWith("name: \"C:\\\\paths\\\\track\"\n"));
  script.name = std::string("\0\x1F\x7F\t\n\r", 6) + utf8(0x85) + utf8(0x2028) + utf8(0xFEFF);
  CHECK_THAT(format_script(script),
             Catch::StartsWith("name: \"\\x00\\x1F\\x7F\\t\\n\\r\\x85\\u2028\\uFEFF\"\n"));
  script.name = "ordinary name, écrit ✈";  // written as it was
  CHECK_THAT(format_script(script), Catch::StartsWith("name: \"ordinary name, écrit ✈\"\n"));

  // Every name reads back as the same bytes, but one with an ASCII control character: its YAML
  // is valid and the reader refuses the name itself, as in any script (names are echoed on
  // terminals), at the name and not as a YAML syntax error.
  std::size_t script_failures = 0, vehicle_failures = 0, same = 0, refused = 0;
  const auto read_back = [](const auto& parse, const std::string& text, const char* file) {
    try {
      return parse(text, file).name;
    } catch (const InputError& e) {
      return std::string("error: ") + e.what();
    }
  };
  for (const std::string& name : awkward_names()) {
    const bool control = has_control(name);
    (control ? refused : same) += 1;
    script.name = name;
    Vehicle vehicle;
    vehicle.name = name;
    const std::string script_back =
        read_back([](const std::string& t, const char* f) { return parse_script(t, f); },
                  format_script(script), "n.yaml");
    const std::string vehicle_back =
        read_back([](const std::string& t, const char* f) { return parse_vehicle(t, f); },
                  format_vehicle(vehicle), "v.yaml");
    const auto expected = [&](const char* file) {
      return control ? fmt::format(
                           "error: {}:1:7: expected name on one line without control "
                           "characters",
                           file)
                     : name;
    };
    if (script_back != expected("n.yaml")) {
      ++script_failures;
      UNSCOPED_INFO("script name " << testing_escape(name) << " read back as "
                                   << testing_escape(script_back));
    }
    if (vehicle_back != expected("v.yaml")) {
      ++vehicle_failures;
      UNSCOPED_INFO("vehicle name " << testing_escape(name) << " read back as "
                                    << testing_escape(vehicle_back));
    }
  }
  CHECK(script_failures == 0);
  CHECK(vehicle_failures == 0);
  CHECK(same > 1500);
  CHECK(refused > 500);
}

TEST_CASE("parse_script: bad input names file:line:column and what was expected") {
  struct Case {
    const char* what;
    std::string yaml;
    std::string expected;  // the start of the message
  };
  const std::string head = "commands:\n";
  const std::vector<Case> cases = {
      {"unknown key", head + "  - straight: {length_m: 10, lenght_m: 3}\n",
       "bad.yaml:2:30: unknown key 'lenght_m' in straight; expected one of: length_m"},
      {"unknown command", head + "  - jump: {height_m: 3}\n",
       "bad.yaml:2:5: unknown key 'jump' in a command; expected one of: climb, helix, straight"},
      {"unknown top-level key", "comands:\n  - straight: {length_m: 1}\n",
       "bad.yaml:1:1: unknown key 'comands' in the script"},
      {"wrong type", head + "  - straight: {length_m: ten}\n",
       "bad.yaml:2:26: expected a number for length_m, got 'ten'"},
      {"wrong type (list)", head + "  - straight: {length_m: [1, 2]}\n",
       "bad.yaml:2:26: expected a number for length_m"},
      {"missing value", head + "  - turn: {axis: [0, 0, 1]}\n",
       "bad.yaml:2:11: missing key 'angle_deg' in turn"},
      {"missing commands", "name: x\n", "bad.yaml:1:1: missing key 'commands'"},
      {"empty command list", "commands: []\n",
       "bad.yaml:1:11: expected a non-empty list of commands"},
      {"negative length", head + "  - straight: {length_m: -5}\n",
       "bad.yaml:2:26: expected length_m > 0, got -5"},
      {"zero length", head + "  - straight: {length_m: 0}\n",
       "bad.yaml:2:26: expected length_m > 0, got 0"},
      {"zero curvature", head + "  - turn: {angle_deg: 90, kmax_1pm: 0}\n",
       "bad.yaml:2:37: expected kmax_1pm > 0, got 0"},
      {"negative radius", "defaults: {radius_m: -3}\n" + head + "  - straight: {length_m: 1}\n",
       "bad.yaml:1:22: expected radius_m > 0, got -3"},
      {"zero angle", head + "  - turn: {angle_deg: 0}\n",
       "bad.yaml:2:23: expected a nonzero angle_deg"},
      {"NaN", head + "  - straight: {length_m: .nan}\n",
       "bad.yaml:2:26: expected a finite number for length_m, got '.nan'"},
      {"infinity", head + "  - turn: {angle_deg: .inf}\n",
       "bad.yaml:2:23: expected a finite number for angle_deg, got '.inf'"},
      {"zero axis", head + "  - turn: {angle_deg: 90, axis: [0, 0, 0]}\n",
       "bad.yaml:2:33: expected a nonzero vector for axis"},
      {"short axis", head + "  - turn: {angle_deg: 90, axis: [0, 1]}\n",
       "bad.yaml:2:33: expected a list of three numbers [x, y, z] for axis"},
      {"axis parallel to the tangent", head + "  - turn: {angle_deg: 90, axis: [2, 0, 0]}\n",
       "bad.yaml:2:5: turn axis is parallel to the direction of flight at l = 0.000 m"},
      {"helix axis parallel",
       "start: {climb_deg: 90}\n" + head + "  - helix: {angle_deg: 90, cylinder_radius_m: 5}\n",
       "bad.yaml:3:5: helix axis is parallel to the direction of flight"},
      {"both radius and kmax", head + "  - turn: {angle_deg: 9, radius_m: 5, kmax_1pm: 0.2}\n",
       "bad.yaml:2:36: give either kmax_1pm or radius_m, not both"},
      {"duplicate key", head + "  - straight: {length_m: 1, length_m: 2}\n",
       "bad.yaml:2:29: duplicate key 'length_m'"},
      {"two commands in one entry", head + "  - {straight: {length_m: 1}, turn: {angle_deg: 9}}\n",
       "bad.yaml:2:5: expected exactly one command per list entry"},
      {"ramps longer than the turn", head + "  - turn: {angle_deg: 10, radius_m: 10, ramp_m: 5}\n",
       "bad.yaml:2:5: turn of 10 deg is too short for clothoid ramps of 5 m"},
      {"climb past vertical", head + "  - climb: {by_deg: 100}\n",
       "bad.yaml:2:5: climb would reach 100 deg"},
      {"invalid YAML", head + "  - straight: {length_m: 1\n",
       "bad.yaml:3:1: invalid YAML: end of map flow not found; expected a '}' closing"},
      // (yaml-cpp 0.7's LoadAll never returns on a stream its next token stops; fuzz_script.)
      {"a lone comma", "# a comment\n,\n", "bad.yaml:2:1: invalid YAML: unexpected ','"},
      {"a second document", head + "  - straight: {length_m: 1}\n---\nname: x\n",
       "bad.yaml:4:1: a second YAML document; expected one per file"},
      {"not a mapping", "- 1\n- 2\n", "bad.yaml:1:1: expected a mapping with at least"},
      {"too many samples", head + "  - straight: {length_m: 1000}\n  - straight: {length_m: 1e6}\n",
       "bad.yaml:3:5: by the end of this command the path would need at least 1.001e+08 samples at "
       "step 0.01 m, more than the limit"},
      {"beyond anything flown", head + "  - straight: {length_m: 1e9}\n",
       "bad.yaml:2:26: expected length_m <= 1e+07 m, got 1e+09"},
      {"gate beyond anything flown",
       "gates:\n  - {position_m: [1e9, 0, 0]}\n" + head + "  - straight: {length_m: 1}\n",
       "bad.yaml:2:18: expected a gate position within 1e7 m of the origin"},
      {"end beyond anything flown",
       "end: {position_m: [0, -2e7, 0]}\n" + head + "  - straight: {length_m: 1}\n",
       "bad.yaml:1:19: expected an end position within 1e7 m of the origin"},
      // An empty value is placed at its key (yaml-cpp marks it at the next token: the next
      // line's command, a key lines below, or past the file's end).
      {"empty number", head + "  - straight:\n      length_m:\n  - turn: {angle_deg: 90}\n",
       "bad.yaml:3:7: expected a number for length_m, got an empty value"},
      {"empty command list", "commands:\n\n\n# c\nname: x\n",
       "bad.yaml:1:1: expected a non-empty list of commands"},
      {"empty command", head + "  - straight: {length_m: 5}\n  - turn:\n",
       "bad.yaml:3:5: expected a mapping for turn, got an empty value"},
      {"empty name", "name:\n" + head + "  - straight: {length_m: 5}\n",
       "bad.yaml:1:1: expected a string for name, got an empty value"},
      {"empty start", "start:\n" + head + "  - straight: {length_m: 5}\n",
       "bad.yaml:1:1: expected a mapping for start, got an empty value"},
      {"empty defaults", head + "  - straight: {length_m: 5}\ndefaults:\n",
       "bad.yaml:3:1: expected a mapping for defaults, got an empty value"},
      // An empty list entry at its '-' (it was blamed on the next entry, or a line past the end).
      {"empty list entry", head + "  - straight: {length_m: 5}\n  -   # later\n\n  - turn: {}\n",
       "bad.yaml:3:3: expected a command, got an empty list entry"},
      {"empty last entry", head + "  - straight: {length_m: 5}\n  -",
       "bad.yaml:3:3: expected a command, got an empty list entry"},
      {"empty gate", "gates:\n  -\n" + head + "  - straight: {length_m: 5}\n",
       "bad.yaml:2:3: expected a gate, got an empty list entry"},
      {"a null entry", head + "  - ~\n", "bad.yaml:2:5: expected a mapping for a command"},
      // A quote left open: yaml-cpp took the text's end as its close (the name "abc "), or the
      // lines up to a later quote as the text ("missing key 'commands'" at 1:1).
      // Bytes YAML does not take, named where they are (a NUL was "bad character found while
      // scanning hex number" a line later).
      {"a NUL", head + "  - straight: {length_m: 5}\nclosed: tr" + std::string(1, '\0') + "ue\n",
       "bad.yaml:3:11: a control character (0x00); expected text"},
      {"an escape character", head + "\x1b  - straight: {length_m: 5}\n",
       "bad.yaml:2:1: a control character (0x1B); expected text"},
      {"a tab in the indentation",
       "defaults:\n\tradius_m: 15\n  omega_n_1pm: 1.0\n" + head + "  - straight: {length_m: 5}\n",
       "bad.yaml:2:10: invalid YAML: illegal map value; expected spaces: its line is indented with "
       "a tab"},
      {"a no-break space after a colon", head + "  - straight: {length_m:\u00a05}\n",
       "bad.yaml:2:16: unknown key 'length_m:\u00a05' in straight (it holds a no-break space"},
      {"heading beyond anything flown",
       "start: {heading_deg: 1e300}\n" + head + "  - straight: {length_m: 1}\n",
       "bad.yaml:1:22: expected heading_deg in [-100000, 100000], got 1e+300"},
      {"open quote at the end", head + "  - straight: {length_m: 5}\nname: \"abc\n",
       "bad.yaml:3:7: a quoted text without its closing quote on its line"},
      {"open quote before the commands", "name: 'abc\n" + head + "  - straight: {length_m: 5}\n",
       "bad.yaml:1:7: a quoted text without its closing quote on its line"},
  };
  for (const Case& c : cases) {
    INFO(c.what << "\n" << c.yaml);
    const std::string message = error_of(c.yaml);
    CHECK(message.substr(0, c.expected.size()) == c.expected);
    CHECK(message.find('\n') == std::string::npos);  // one line
  }
}

TEST_CASE("parse_script: quoted texts close on their line, with their escapes") {
  const std::string commands = "commands:\n  - \"straight\": {'length_m': 5}\n";
  CHECK(parse_script("name: 'it''s'\n" + commands, "q.yaml").name == "it's");
  CHECK(parse_script("name: \"a \\\" b\"\n" + commands, "q.yaml").name == "a \" b");
  CHECK(parse_script("name: \"a \\\\\"\n" + commands, "q.yaml").name == "a \\");
  CHECK_THROWS_WITH(parse_script("name: \"a \\\"\n" + commands, "q.yaml"),
                    Catch::StartsWith("q.yaml:1:7: a quoted text without its closing quote"));
}

TEST_CASE("load_script: a missing file is an input error naming the file") {
  CHECK_THROWS_WITH(load_script("/nonexistent/x.yaml"),
                    "/nonexistent/x.yaml: cannot open file for reading: No such file or directory");
}
