// Vehicle files: parse, defaults, round trip and file:line:column errors.
#include <catch2/catch.hpp>

#include <algorithm>
#include <string>

#include <fmt/format.h>

#include "qpath/io/yaml/vehicle_yaml.hpp"

namespace {

std::string error_of(const std::string& text) {
  try {
    qpath::parse_vehicle(text, "v.yaml");
  } catch (const qpath::InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("load_vehicle: hummingbird.yaml holds the documented defaults", "[vehicle]") {
  const qpath::Vehicle v = qpath::load_vehicle(QPATH_SOURCE_DIR "/share/vehicles/hummingbird.yaml");
  const qpath::Vehicle d;
  CHECK(v.name == d.name);
  CHECK(v.a_z_mps2 == -22.0);
  CHECK(v.delta_T_min == 0.2);
  CHECK(v.delta_T_max == 1.0);
  CHECK(v.c_d_1ps == 2.0);
  CHECK(v.rate_loop_omega_radps == 40.0);
  CHECK(v.poles.omega_radps == 1.7);
  CHECK(v.poles.zeta == 0.7);
  CHECK(v.poles.real_radps == 1.6);
  CHECK(v.rpm_min == 3000.0);
  CHECK(v.rpm_max == 6000.0);
  // Every field equals the struct default.
  CHECK(qpath::format_vehicle(v) == qpath::format_vehicle(d));
}

TEST_CASE("load_vehicle: racer.yaml has lower drag", "[vehicle]") {
  const qpath::Vehicle v = qpath::load_vehicle(QPATH_SOURCE_DIR "/share/vehicles/racer.yaml");
  CHECK(v.name == "racer");
  CHECK(v.c_d_1ps >= 0.3);
  CHECK(v.c_d_1ps <= 0.5);
}

TEST_CASE("format_vehicle: YAML -> struct -> identical YAML", "[vehicle]") {
  qpath::Vehicle v;
  v.name = "odd";
  v.c_d_1ps = 0.1 + 0.2;  // not exactly representable in short decimal form
  v.poles.zeta = 0.9;
  const std::string text = qpath::format_vehicle(v);
  const qpath::Vehicle back = qpath::parse_vehicle(text, "x.yaml");
  CHECK(back.c_d_1ps == v.c_d_1ps);
  CHECK(back.poles.zeta == 0.9);
  CHECK(qpath::format_vehicle(back) == text);
}

TEST_CASE("format_vehicle: a name with quotes, backslashes or unicode reads back", "[vehicle]") {
  // It was written between quotes as it was: `name: "say "hi""` is not YAML.
  for (const std::string name :
       {"say \"hi\"", "C:\\vehicles\\x500", "\\\"\\", "ünï \u0085 \u2028"}) {
    qpath::Vehicle v;
    v.name = name;
    CHECK(qpath::parse_vehicle(qpath::format_vehicle(v), "x.yaml").name == name);
  }
  qpath::Vehicle v;
  v.name = "C:\\x\"";
  CHECK(qpath::format_vehicle(v).rfind("name: \"C:\\\\x\\\"\"\n", 0) == 0);
}

TEST_CASE("parse_vehicle: errors name file:line:column", "[vehicle]") {
  const std::string good = qpath::format_vehicle(qpath::Vehicle{});
  CHECK(error_of(good) == "no error");

  SECTION("unknown key") {
    CHECK_THAT(error_of(good + "wings: 2\n"),
               Catch::StartsWith("v.yaml:19:1: unknown key 'wings' in the vehicle"));
  }
  SECTION("missing key") {
    CHECK_THAT(error_of(replace(good, "c_d_1ps: 2\n", "")),
               Catch::Contains("missing key c_d_1ps in the vehicle"));
  }
  SECTION("not a number") {
    CHECK_THAT(error_of(replace(good, "c_d_1ps: 2", "c_d_1ps: lots")),
               Catch::StartsWith("v.yaml:5:10: expected a number for c_d_1ps, got 'lots'"));
  }
  SECTION("out of range") {
    CHECK_THAT(error_of(replace(good, "a_z_mps2: -22", "a_z_mps2: 22")),
               Catch::StartsWith("v.yaml:2:11: expected a_z_mps2 in [-10000, 0), got 22"));
    // The first-order motor lag needs a time constant (pathsim divides by it).
    CHECK_THAT(error_of(replace(good, "motor_time_constant_s: 0.02", "motor_time_constant_s: -0")),
               Catch::Contains("expected motor_time_constant_s in (0, 1000], got -0"));
    CHECK_THAT(error_of(replace(good, "delta_T_max: 1", "delta_T_max: 0.1")),
               Catch::StartsWith("v.yaml:4:14: expected delta_T_max > delta_T_min"));
    // Upper bounds far beyond any multirotor: a drag of 1e308 made every margin NaN, and the
    // check said FEASIBLE.
    CHECK_THAT(error_of(replace(good, "c_d_1ps: 2", "c_d_1ps: 1e308")),
               Catch::StartsWith("v.yaml:5:10: expected c_d_1ps in [0, 1000], got 1e+308"));
    CHECK_THAT(error_of(replace(good, "  zeta: 0.7", "  zeta: 1e300")),
               Catch::Contains("expected zeta in (0, 1000]"));
  }
  SECTION("validate_vehicle: the same ranges for a vehicle built in code") {
    qpath::Vehicle v;
    v.c_d_1ps = 1e308;
    CHECK_THROWS_WITH(qpath::validate_vehicle(v),
                      Catch::Contains("c_d_1ps = 1e+308 is out of range [0, 1000]"));
    v = qpath::Vehicle{};
    v.poles.real_radps = -1.0;
    CHECK_THROWS_WITH(qpath::validate_vehicle(v), Catch::Contains("real_radps"));
    CHECK_NOTHROW(qpath::validate_vehicle(qpath::Vehicle{}));
  }
  SECTION("cannot hover") {
    CHECK_THAT(error_of(replace(good, "a_z_mps2: -22", "a_z_mps2: -9")),
               Catch::Contains("cannot hover"));
  }
  SECTION("pole missing or bad") {
    CHECK_THAT(error_of(replace(good, "  zeta: 0.7\n", "")),
               Catch::Contains("missing key zeta in poles"));
    CHECK_THAT(error_of(replace(good, "  zeta: 0.7", "  zeta: -1")), Catch::StartsWith("v.yaml:"));
    // An empty poles: at its key (it was placed at the file's end, past its last line).
    const std::string no_poles = good.substr(0, good.find("poles:")) + "poles:\n";
    const int line = static_cast<int>(std::count(no_poles.begin(), no_poles.end(), '\n'));
    CHECK(error_of(no_poles) ==
          fmt::format("v.yaml:{}:1: expected a mapping for poles, got an empty value", line));
  }
  SECTION("invalid YAML") {
    CHECK_THAT(error_of("name: [a\n"), Catch::StartsWith("v.yaml:"));
    // (yaml-cpp 0.7's LoadAll never returns on these; found by fuzz_vehicle.)
    CHECK(error_of(",\n") == "v.yaml:1:1: invalid YAML: unexpected ','");
    CHECK(error_of("# a comment\n,omma: 1\n") == "v.yaml:2:1: invalid YAML: unexpected ','");
  }
  SECTION("not a mapping") {
    CHECK_THAT(error_of("- 1\n"), Catch::StartsWith("v.yaml:1:1"));
  }
}
