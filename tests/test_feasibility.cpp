// Feasibility requirements (paper eq 5, 8, 12-15): closed forms, derivatives, reports, CSV.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <span>
#include <string>

#include <fmt/format.h>

#include "path_test_support.hpp"
#include "qpath/feasibility/feasibility.hpp"
#include "qpath/feasibility/jerk_limit.hpp"
#include "qpath/feasibility/speed_profile.hpp"
#include "qpath/feasibility/streamed_check.hpp"
#include "qpath/flight/trajectory.hpp"
#include "qpath/io/csv/feasibility_csv.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/path/path_generator.hpp"

namespace {

qpath::Path compile_file(const std::string& relative) {
  return qpath::generate_path(qpath::load_script(std::string(QPATH_SOURCE_DIR) + "/" + relative));
}

// A level sample heading north, curving right (east) with curvature k.
qpath::SampleGeometry level(double k) {
  qpath::SampleGeometry g;
  g.T_N = Eigen::Vector3d::UnitX();
  g.kappa_N = k * Eigen::Vector3d::UnitY();
  g.eta_N = -k * k * g.T_N;
  return g;
}

}  // namespace

TEST_CASE("requirement_at: hover, level straight and level turn closed forms", "[feasibility]") {
  const qpath::Vehicle v;
  const double g = v.gravity_mps2, c = v.c_d_1ps, az = std::abs(v.a_z_mps2);
  SECTION("hover needs g / |a_z|, no rates") {
    const auto r = qpath::requirement_at(level(0.0), {0.0, 0.0, 0.0}, v);
    CHECK(r.delta_T == Approx(g / az));
    CHECK(r.tilt_rate_radps == 0.0);
    CHECK(r.thrust_rate_1ps == 0.0);
    CHECK(r.margins[0] == Approx(1.0 - g / az));
  }
  SECTION("level straight: delta_T = sqrt((c_d V)^2 + g^2) / |a_z|") {
    for (const double V : {1.0, 5.0, 9.0, 12.0}) {
      const auto r = qpath::requirement_at(level(0.0), {V, 0.0, 0.0}, v);
      CHECK(r.delta_T == Approx(std::hypot(c * V, g) / az).epsilon(1e-12));
      CHECK(r.tilt_rate_radps == Approx(0.0).margin(1e-12));
    }
  }
  SECTION("level turn: |t| = sqrt((c_d V)^2 + (k V^2)^2 + g^2), tilt rate = V k sin(bank)") {
    const double k = 0.05, V = 8.0;
    const auto r = qpath::requirement_at(level(k), {V, 0.0, 0.0}, v);
    const double t = std::sqrt(std::pow(c * V, 2) + std::pow(k * V * V, 2) + g * g);
    CHECK(r.delta_T == Approx(t / az).epsilon(1e-12));
    // The thrust vector turns about the vertical at the yaw rate V k; its tilt from vertical is
    // acos(g / |t|), so the tilt rate is V k sin(tilt).
    CHECK(r.tilt_rate_radps == Approx(V * k * std::sqrt(1.0 - g * g / (t * t))).epsilon(1e-9));
    CHECK(r.thrust_rate_1ps == Approx(0.0).margin(1e-12));
  }
  SECTION("accelerating on a level straight adds l_ddot along T") {
    const auto r = qpath::requirement_at(level(0.0), {5.0, 2.0, 0.0}, v);
    CHECK(r.delta_T == Approx(std::hypot(c * 5.0 + 2.0, g) / az).epsilon(1e-12));
  }
}

TEST_CASE("requirement_at: over the top of a fast vertical loop the thrust points down (flip)",
          "[feasibility]") {
  const qpath::Vehicle v;
  // At the top, flying south, curving down (+z) with k: t = k V^2 z - g z + c V T.
  qpath::SampleGeometry top;
  top.T_N = -Eigen::Vector3d::UnitX();
  const double k = 0.1;
  top.kappa_N = k * Eigen::Vector3d::UnitZ();
  top.eta_N = -k * k * top.T_N;
  for (const double V : {5.0, 15.0}) {
    const Eigen::Vector3d t =
        V * V * top.kappa_N + v.c_d_1ps * V * top.T_N - Eigen::Vector3d(0.0, 0.0, v.gravity_mps2);
    CHECK((t.z() > 0.0) == (k * V * V > v.gravity_mps2));
    const auto r = qpath::requirement_at(top, {V, 0.0, 0.0}, v);
    CHECK(r.delta_T == Approx(t.norm() / 22.0).epsilon(1e-12));
  }
}

TEST_CASE("margins_at_speed: values match requirement_at, derivatives match central differences",
          "[feasibility]") {
  const qpath::Vehicle v;
  const qpath::Path path = compile_file("tests/data/vertical_loop.yaml");
  const auto geometry = qpath::sample_geometry(path);
  int compared = 0;
  for (std::size_t i = 0; i < geometry.size(); i += 97) {
    for (const double V : {0.7, 3.0, 6.5, 11.0}) {
      const auto m = qpath::margins_at_speed(geometry[i], V, v);
      const auto r = qpath::requirement_at(geometry[i], {V, 0.0, 0.0}, v);
      const double h = 1e-6 * V;
      const auto up = qpath::margins_at_speed(geometry[i], V + h, v);
      const auto down = qpath::margins_at_speed(geometry[i], V - h, v);
      for (std::size_t k = 0; k < qpath::kLimitCount; ++k) {
        CHECK(m.value[k] == Approx(r.margins[k]).epsilon(1e-12).margin(1e-12));
        const double numeric = (up.value[k] - down.value[k]) / (2.0 * h);
        // Skip kinks: |thrust rate| at a sign change.
        if (std::abs(up.d_dspeed[k] - down.d_dspeed[k]) > 1e-3 * (1.0 + std::abs(numeric)))
          continue;
        CHECK(m.d_dspeed[k] == Approx(numeric).epsilon(1e-5).margin(1e-6));
        ++compared;
      }
    }
  }
  CHECK(compared > 100);
}

TEST_CASE("constant_speed_margin: bit for bit requirement_at's worst margin (seeded)",
          "[feasibility]") {
  // Random geometry (straights, turns, dives, zero vectors), speeds and vehicles with and
  // without drag: the searches over speed must decide exactly what the check decides.
  std::mt19937 rng(1217);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), speed(0.0, 40.0);
  const auto vector = [&](double scale, bool zero) {
    return zero ? Eigen::Vector3d::Zero().eval()
                : Eigen::Vector3d(unit(rng), unit(rng), unit(rng)) * scale;
  };
  int compared = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    qpath::Vehicle v;
    v.c_d_1ps = trial % 3 == 0 ? 0.0 : 0.5 * (1.0 + unit(rng));
    v.delta_T_max *= 1.0 + 0.5 * unit(rng);
    qpath::SampleGeometry g;
    g.T_N = vector(1.0, false).normalized();
    if (trial % 5 == 0) g.T_N = Eigen::Vector3d::UnitX();
    g.kappa_N = vector(0.5, trial % 4 == 0);
    g.eta_N = vector(0.2, trial % 6 == 0);
    const double V = trial % 7 == 0 ? 0.0 : speed(rng);
    const double expected = qpath::requirement_at(g, {V, 0.0, 0.0}, v).worst_margin();
    const double got = qpath::constant_speed_margin(g, V, v);
    if (got != expected) FAIL_CHECK(fmt::format("trial {}: {} != {}", trial, got, expected));
    ++compared;
  }
  CHECK(compared == 20000);
}

TEST_CASE("check_constant_speed: worst places name the command and the limit", "[feasibility]") {
  const qpath::Vehicle v;
  const qpath::Path path = compile_file("tests/data/level_turn.yaml");
  const auto ok = qpath::check_constant_speed(path, v, 5.0);
  CHECK(ok.feasible);
  CHECK(ok.violations.empty());
  CHECK(ok.samples.size() == path.samples.size());
  const auto bad = qpath::check_constant_speed(path, v, 9.7);
  CHECK_FALSE(bad.feasible);
  REQUIRE_FALSE(bad.violations.empty());
  const auto& worst = bad.violations.front();
  CHECK(worst.limit == qpath::Limit::kThrustMax);
  CHECK(worst.command == 1);  // the turn; the straights fly 9.7 m/s
  CHECK(worst.value > 1.0);
  CHECK(worst.margin < 0.0);
  CHECK(worst.l_m > path.commands[1].l_start_m);
  CHECK(worst.l_m <= path.commands[1].l_end_m);
  const std::string text = qpath::format_check_report(bad, path);
  CHECK_THAT(text, Catch::Contains("INFEASIBLE"));
  CHECK_THAT(text, Catch::Contains("command 1 (turn, "));
  CHECK_THAT(text, Catch::Contains("level_turn.yaml:12:5"));
  CHECK_THAT(text, Catch::Contains("thrust_max"));
  // A margin turns a feasible check into one that falls short.
  CHECK_FALSE(qpath::check_constant_speed(path, v, 8.5, {0.1, false}).feasible);
  CHECK(qpath::check_constant_speed(path, v, 8.5, {0.0, false}).feasible);
  // A requirement that is not a number never passes (a drag of 1e308, which vehicle files
  // refuse, made every margin NaN, and NaN < margin is false).
  qpath::Vehicle overflowing;
  overflowing.c_d_1ps = 1e308;
  const auto nan = qpath::check_constant_speed(path, overflowing, 5.0);
  CHECK_FALSE(nan.feasible);
  CHECK(nan.worst_margin == -INFINITY);
}

TEST_CASE(
    "speed_profile: stays under the pointwise limits, respects the acceleration limit and is "
    "feasible when checked",
    "[feasibility]") {
  const qpath::Vehicle v;
  const qpath::Path path = compile_file("paths/race_track.yaml");
  qpath::SpeedProfileOptions o;
  o.accel_max_mps2 = 1.5;
  {  // from hover: starts at 0 m/s and accelerates at the limit
    qpath::SpeedProfileOptions hover = o;
    hover.start_speed_mps = 0.0;
    const auto result = qpath::speed_profile(path, v, hover);
    CHECK(result.profile.speed_mps.front() == 0.0);
    CHECK(result.profile.speed_mps[1] == Approx(std::sqrt(2.0 * 1.5 * path.step_m)));
  }
  const auto result = qpath::speed_profile(path, v, o);
  const auto& p = result.profile;
  REQUIRE(p.l_m.size() == path.samples.size());
  // A closed path: the profile wraps around.
  CHECK(p.speed_mps.front() == Approx(p.speed_mps.back()).epsilon(1e-9));
  CHECK(p.speed_mps.front() == p.speed_mps.back());  // exactly: l = 0 and l = L are one place
  CHECK(result.min_speed_mps < 9.5);                 // slows for the turns (v_max 9.40 m/s)
  for (std::size_t i = 0; i + 1 < p.l_m.size(); ++i) {
    CHECK(p.speed_mps[i] <= result.limit_speed_mps[i] + 1e-12);
    const double accel = (std::pow(p.speed_mps[i + 1], 2) - std::pow(p.speed_mps[i], 2)) /
                         (2.0 * (p.l_m[i + 1] - p.l_m[i]));
    if (std::abs(accel) > o.accel_max_mps2 * (1.0 + 1e-9)) FAIL("acceleration " << accel);
  }
  // On the level straight the limit is the closed form 9.85 m/s.
  CHECK(result.limit_speed_mps[100] == Approx(9.8467).epsilon(1e-4));
  const auto check = qpath::check_progression(path, v, qpath::progression_along(path, p));
  CHECK(check.feasible);
  // The profile CSV reads back.
  const std::string csv = [&] {
    std::string out = qpath::speed_profile_csv_header() + "\n";
    for (std::size_t i = 0; i < 3; ++i) out += fmt::format("{},{}\n", p.l_m[i], p.speed_mps[i]);
    return out;
  }();
  const auto back = qpath::parse_speed_profile_csv(csv, "p.csv");
  REQUIRE(back.l_m.size() == 3);
  CHECK(back.speed_mps[2] == p.speed_mps[2]);
  CHECK(back.speed_at(0.5 * (p.l_m[1] + p.l_m[2])) ==
        Approx(0.5 * (p.speed_mps[1] + p.speed_mps[2])));
}

TEST_CASE("parse_speed_profile_csv: errors name file:line:column", "[feasibility]") {
  const auto error_of = [](const std::string& text) -> std::string {
    try {
      qpath::parse_speed_profile_csv(text, "p.csv");
    } catch (const qpath::InputError& e) {
      return e.what();
    }
    return "no error";
  };
  CHECK(error_of("l_m,speed_mps\n0,1\n1,2\n") == "no error");
  CHECK_THAT(error_of("a,b\n0,1\n"), Catch::StartsWith("p.csv:1:1: expected a speed profile CSV"));
  CHECK_THAT(error_of("l_m,speed_mps\n0,1\n1,x\n"),
             Catch::StartsWith("p.csv:3:3: expected a finite"));
  CHECK_THAT(error_of("l_m,speed_mps\n0,1\n0,2\n"),
             Catch::StartsWith("p.csv:3:1: expected l_m to increase"));
  CHECK_THAT(error_of("l_m,speed_mps\n0,-1\n"),
             Catch::StartsWith("p.csv:2:3: expected speed_mps in [0, 1000], got -1"));
  CHECK_THAT(error_of(""), Catch::StartsWith("p.csv:1:1: empty file"));
  // A plan's acceleration and jerk within pathcheck's ranges (a jerk of 1e308 gave a
  // trajectory of nan, exit 1; an acceleration of 1e10 a lap flown in 0.0002 s).
  const std::string planned = "l_m,speed_mps,accel_mps2,jerk_mps3\n0,5,";
  CHECK(error_of(planned + "-1000,1000000.0000001\n1,5,0,0\n") == "no error");  // (rounding)
  CHECK_THAT(error_of(planned + "-1000.01,0\n1,5,0,0\n"), Catch::Contains("expected accel_mps2"));
  CHECK_THAT(error_of(planned + "0,1e308\n1,5,0,0\n"),
             Catch::StartsWith("p.csv:2:7: expected jerk_mps3 in [-1e+06, 1e+06] m/s^3"));
  CHECK_THAT(error_of(planned + "-1e10,0\n1,5,0,0\n"),
             Catch::StartsWith("p.csv:2:5: expected accel_mps2 in [-1000, 1000] m/s^2"));
}

TEST_CASE("average_in_time: seeded random profiles keep |a| and get |j| <= 2 a / tau, exactly",
          "[feasibility]") {
  // Random profiles whose v^2 is piecewise linear in l (piecewise constant acceleration, within
  // a_max), from rest or moving, averaged over random windows.
  std::mt19937 random(20261217);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    const double a_max = 0.5 + 3.0 * uniform(random), window = 0.2 + 1.5 * uniform(random);
    const double step = 0.01;
    qpath::SpeedProfile p;
    double v2 = trial % 2 == 0 ? 0.0 : 25.0 * uniform(random);
    double a = a_max;
    for (int i = 0; i < 3000; ++i) {
      if (i % 300 == 0 && i > 0) a = a_max * (2.0 * uniform(random) - 1.0);
      p.l_m.push_back(i * step);
      p.speed_mps.push_back(std::sqrt(v2));
      if (v2 + 2.0 * a * step < 1.0 && a < 0.0) a = -a;  // keeps moving inside
      v2 += 2.0 * a * step;
    }
    const qpath::AveragedMotion m = qpath::average_in_time(p, window, false);
    const qpath::SpeedProfile& q = m.profile;
    INFO("trial " << trial << ", a_max " << a_max << ", window " << window);
    REQUIRE(q.planned());
    REQUIRE(q.l_m == p.l_m);
    if (trial % 2 == 0) {  // from rest: no speed, no acceleration, the jerk a / window
      CHECK(q.speed_mps.front() == 0.0);
      CHECK(q.accel_mps2.front() == Approx(0.0).margin(1e-12));
      CHECK(q.jerk_mps3.front() == Approx(a_max / window));
    }
    for (std::size_t i = 0; i < q.l_m.size(); ++i) {
      if (std::abs(q.accel_mps2[i]) > a_max * (1.0 + 1e-9)) FAIL("accel " << q.accel_mps2[i]);
      if (std::abs(q.jerk_mps3[i]) > 2.0 * a_max / window * (1.0 + 1e-9)) FAIL("jerk at " << i);
    }
    // The acceleration is the speed's: l_ddot = v dv/dl (central differences where it moves
    // at 1 m/s or more; nearer rest v grows as l^(2/3) and the differences are poor).
    for (std::size_t i = 1; i + 1 < q.l_m.size(); ++i) {
      if (q.speed_mps[i] < 1.0) continue;
      const double dv = (q.speed_mps[i + 1] - q.speed_mps[i - 1]) / (q.l_m[i + 1] - q.l_m[i - 1]);
      if (std::abs(q.speed_mps[i] * dv - q.accel_mps2[i]) > 1e-2 * (1.0 + a_max)) {
        FAIL("l_ddot " << q.accel_mps2[i] << " vs v dv/dl " << q.speed_mps[i] * dv << " at " << i);
      }
    }
    CHECK(m.duration_s > 0.0);
  }
}

TEST_CASE(
    "speed_profile: with --jerk-max a profile from hover is third order, under the limits and "
    "feasible where the accel-only one is not",
    "[feasibility]") {
  const qpath::Vehicle v;
  const qpath::Path path = compile_file("paths/race_track.yaml");
  qpath::SpeedProfileOptions o;
  o.start_speed_mps = 0.0;
  const auto accel_only = qpath::speed_profile(path, v, o);
  o.jerk_max_mps3 = 4.0;
  const auto jerk_limited = qpath::speed_profile(path, v, o);
  const qpath::SpeedProfile& p = jerk_limited.profile;
  REQUIRE(p.planned());
  REQUIRE(p.l_m.size() == path.samples.size());
  CHECK(p.speed_mps.front() == 0.0);
  CHECK(p.jerk_mps3.front() > 1.0);  // it starts moving: jerk first
  for (std::size_t i = 0; i < p.l_m.size(); ++i) {
    if (p.speed_mps[i] > jerk_limited.limit_speed_mps[i] + 1e-9) FAIL("over the limit at " << i);
    if (std::abs(p.accel_mps2[i]) > o.accel_max_mps2 * (1.0 + 1e-9)) FAIL("accel at " << i);
    if (std::abs(p.jerk_mps3[i]) > *o.jerk_max_mps3 * (1.0 + 1e-9)) FAIL("jerk at " << i);
  }
  // The accel-only profile's switches spike the tilt and thrust rates; the jerk limit removes
  // them, for a little more time.
  CHECK_FALSE(qpath::check_progression(path, v, qpath::progression_along(path, accel_only.profile))
                  .feasible);
  CHECK(qpath::check_progression(path, v, qpath::progression_along(path, p)).feasible);
  // Where the thrust's acceleration bound binds (the helix's climbing straight), averaging
  // would pass it by a little; the profile keeps a wider margin there until it holds.
  const qpath::Path helix = compile_file("paths/helix.yaml");
  CHECK(qpath::check_progression(
            helix, v, qpath::progression_along(helix, qpath::speed_profile(helix, v, o).profile))
            .feasible);
  CHECK(jerk_limited.lap_time_s > accel_only.lap_time_s);
  CHECK(jerk_limited.lap_time_s < 1.1 * accel_only.lap_time_s);
  CHECK(accel_only.constant_speed_time_s == Approx(path.length_m() / 9.397).epsilon(1e-3));
  // The CSV carries the plan and reads back; half a plan is an error.
  qpath::SpeedProfile back = qpath::parse_speed_profile_csv(
      fmt::format("l_m,speed_mps,accel_mps2,jerk_mps3\n0,0,0,{}\n0.01,{},{},2\n", p.jerk_mps3[0],
                  p.speed_mps[1], p.accel_mps2[1]),
      "p.csv");
  CHECK(back.planned());
  CHECK(back.jerk_at(0.0) == p.jerk_mps3[0]);
  CHECK_THAT(
      [] {
        try {
          qpath::parse_speed_profile_csv("l_m,speed_mps,accel_mps2\n0,0,0\n", "p.csv");
        } catch (const qpath::InputError& e) {
          return std::string(e.what());
        }
        return std::string("no error");
      }(),
      Catch::StartsWith("p.csv:1:1: expected a speed profile CSV"));
}

TEST_CASE("speed_profile: given end speeds are met exactly, or refused (seeded)", "[feasibility]") {
  // With a jerk limit the profile is the plan's motion averaged over a window, so an end speed
  // used to come out as a window's mean (--start-speed 5 --jerk-max 0.5 started at 6.30 m/s); a
  // speed beyond the limits at an end was lowered to them without a word.
  const qpath::Vehicle v;
  const qpath::Path path = compile_file("paths/race_track.yaml");
  std::mt19937 rng(1224);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 8; ++trial) {
    qpath::SpeedProfileOptions o;
    o.start_speed_mps = trial == 0 ? 0.0 : 9.0 * unit(rng);
    o.end_speed_mps = trial == 1 ? 0.0 : 9.0 * unit(rng);
    if (trial % 4 != 3) o.jerk_max_mps3 = 0.5 + 5.0 * unit(rng);
    const auto r = qpath::speed_profile(path, v, o);
    INFO("trial " << trial << ": " << *o.start_speed_mps << " -> " << *o.end_speed_mps
                  << " m/s, jerk " << o.jerk_max_mps3.value_or(0.0));
    CHECK(r.profile.speed_mps.front() == Approx(*o.start_speed_mps).margin(1e-9));
    CHECK(r.profile.speed_mps.back() == Approx(*o.end_speed_mps).margin(1e-9));
    if (o.jerk_max_mps3) {  // (accel-only profiles spike the rates at their switches: above)
      CHECK(qpath::check_progression(path, v, qpath::progression_along(path, r.profile)).feasible);
    }
  }
  qpath::SpeedProfileOptions too_fast;
  too_fast.start_speed_mps = 20.0;
  CHECK_THROWS_WITH(qpath::speed_profile(path, v, too_fast),
                    Catch::Contains("more than the vehicle's limits allow there"));
}

TEST_CASE("CheckAccumulator: a streamed path's check is check_constant_speed's", "[feasibility]") {
  const qpath::Script script =
      qpath::load_script(std::string(QPATH_SOURCE_DIR) + "/paths/mixed_3d.yaml");
  const qpath::Path path = qpath::generate_path(script);
  const qpath::Vehicle vehicle;
  for (const double speed : {4.0, 7.0, 11.0}) {
    const qpath::CheckOptions options{0.05, true};
    const qpath::CheckReport held = qpath::check_constant_speed(path, vehicle, speed, options);
    qpath::CheckAccumulator check(vehicle, options);
    qpath::generate_path_streamed(
        script, {},
        [&](std::span<const qpath::PathSample> samples) {
          for (const qpath::PathSample& s : samples) {
            check.add(qpath::geometry_of(s), {speed, 0.0, 0.0});
          }
        },
        1000);
    const qpath::CheckReport streamed = check.finish();
    INFO("at " << speed << " m/s");
    CHECK(streamed.feasible == held.feasible);
    CHECK(streamed.worst_margin == held.worst_margin);
    REQUIRE(streamed.violations.size() == held.violations.size());
    for (std::size_t i = 0; i < held.violations.size(); ++i) {
      CHECK(streamed.violations[i].l_m == held.violations[i].l_m);
      CHECK(streamed.violations[i].margin == held.violations[i].margin);
    }
    REQUIRE(streamed.samples.size() == held.samples.size());
    CHECK(streamed.samples.back().thrust_rate_1ps == held.samples.back().thrust_rate_1ps);
    CHECK(qpath::format_check_report(streamed, path, 5) ==
          qpath::format_check_report(held, path, 5));
  }
}

TEST_CASE("check_streamed: the held check's report and requirements, the path never held",
          "[feasibility]") {
  // Every example, seeded speeds and margins, chunks from one sample to more than the path.
  std::mt19937 rng(20261224);
  std::uniform_real_distribution<double> speed(3.0, 14.0), margin(0.0, 0.2);
  for (const char* file : {"paths/race_track.yaml", "paths/figure_eight.yaml", "paths/helix.yaml",
                           "paths/mixed_3d.yaml", "paths/vertical_loop.yaml"}) {
    const qpath::Script script = qpath::load_script(std::string(QPATH_SOURCE_DIR) + "/" + file);
    const qpath::Path path = qpath::generate_path(script);
    const qpath::Vehicle vehicle;
    for (const std::size_t chunk : {std::size_t{1}, std::size_t{977}, path.samples.size() + 1}) {
      const double v = speed(rng);
      const qpath::CheckOptions options{margin(rng), false};
      INFO(file << " at " << v << " m/s, margin " << options.margin << ", chunks of " << chunk);
      qpath::CheckOptions keep = options;
      keep.keep_samples = true;
      const qpath::CheckReport held = qpath::check_constant_speed(path, vehicle, v, keep);
      std::size_t seen = 0, differing = 0;
      const auto each = [&](const qpath::Requirement& r) {
        const qpath::Requirement& h = held.samples[std::min(seen, held.samples.size() - 1)];
        differing += r.l_m != h.l_m || r.delta_T != h.delta_T ||
                     r.tilt_rate_radps != h.tilt_rate_radps || r.command != h.command;
        ++seen;
      };
      const qpath::StreamedCheck streamed =
          qpath::check_streamed(script, {}, vehicle, v, options, each, chunk);
      CHECK(seen == path.samples.size());
      CHECK(differing == 0);
      CHECK(streamed.report.feasible == held.feasible);
      CHECK(streamed.report.worst_margin == held.worst_margin);
      CHECK(streamed.report.violations.size() == held.violations.size());
      CHECK(streamed.report.samples.empty());  // (not kept)
      REQUIRE(streamed.outline.samples.size() == 1);
      CHECK(streamed.outline.samples.back().r_N == path.samples.back().r_N);
      CHECK(streamed.outline.length_m() == path.length_m());
      CHECK(streamed.outline.commands.size() == path.commands.size());
      CHECK(streamed.outline.name == path.name);
      CHECK(streamed.outline.closed == path.closed);
    }
  }
}

TEST_CASE("progression_along: a planned profile is checked with its own acceleration and jerk",
          "[feasibility]") {
  // The check rebuilt l_ddot and l_dddot by finite differences of v(l) while the trajectory and
  // pathsim follow the plan's columns: the race track from hover at J = 100 needs 5.10 rad/s of
  // tilt rate at l = 0 (limit 3.5), where the differences saw 0.39 rad/s and said FEASIBLE.
  const qpath::Vehicle v;
  const qpath::Path path = compile_file("paths/race_track.yaml");
  std::mt19937 rng(2412);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 4; ++trial) {
    qpath::SpeedProfileOptions o;
    o.start_speed_mps = 0.0;
    o.accel_max_mps2 = 1.0 + 2.0 * unit(rng);
    o.jerk_max_mps3 = trial == 0 ? 100.0 : 2.0 + 60.0 * unit(rng);
    const qpath::SpeedProfile p = qpath::speed_profile(path, v, o).profile;
    INFO("trial " << trial << ": accel " << o.accel_max_mps2 << ", jerk " << *o.jerk_max_mps3);
    REQUIRE(p.planned());
    const std::vector<qpath::Progression> motion = qpath::progression_along(path, p);
    REQUIRE(motion.size() == path.samples.size());
    std::size_t differing = 0;
    for (std::size_t i = 0; i < motion.size(); ++i) {
      differing += motion[i].speed_mps != p.speed_mps[i] ||
                   motion[i].accel_mps2 != p.accel_mps2[i] || motion[i].jerk_mps3 != p.jerk_mps3[i];
    }
    CHECK(differing == 0);
    // A sparse planned profile: its columns interpolated at the samples.
    const qpath::SpeedProfile sparse = qpath::test::every_nth_point(p, 97);
    const std::vector<qpath::Progression> m2 = qpath::progression_along(path, sparse);
    for (std::size_t i = 0; i < m2.size(); i += 31) {
      const double l = path.samples[i].l_m;
      CHECK(m2[i].accel_mps2 == sparse.accel_at(l));
      CHECK(m2[i].jerk_mps3 == sparse.jerk_at(l));
      CHECK(m2[i].speed_mps == sparse.speed_at(l));
    }
  }
  qpath::SpeedProfileOptions o;
  o.start_speed_mps = 0.0;
  o.jerk_max_mps3 = 100.0;
  const qpath::SpeedProfileResult r = qpath::speed_profile(path, v, o);
  const qpath::CheckReport check =
      qpath::check_progression(path, v, qpath::progression_along(path, r.profile));
  // Moving off from hover (level, no speed, no acceleration) with jerk j tilts at j / g: the
  // plan's jerk, which the differences of v(l) saw as 0.39 rad/s where the plan had 50 m/s^3
  // (5.10 rad/s). The plan is now kept within the limit, and its check is this one.
  const double tilt0 = check.samples.front().tilt_rate_radps;
  CHECK(tilt0 == Approx(r.profile.jerk_mps3[0] / v.gravity_mps2).epsilon(1e-12));
  CHECK(tilt0 <= v.body_rate_max_radps);
  REQUIRE(r.check);
  CHECK(r.check->feasible);
  CHECK(r.check->feasible == check.feasible);
  CHECK(r.check->worst_margin == check.worst_margin);
  // A plan's columns are what is checked: its jerk 1.5 times over is 1.5 times the tilt rate.
  qpath::SpeedProfile harder = r.profile;
  for (double& j : harder.jerk_mps3) j *= 1.5;
  const qpath::CheckReport hard =
      qpath::check_progression(path, v, qpath::progression_along(path, harder));
  CHECK(hard.samples.front().tilt_rate_radps == Approx(1.5 * tilt0).epsilon(1e-12));
  CHECK_FALSE(hard.feasible);
}

TEST_CASE("progression_along: beyond a plan's last row its speed holds, unaccelerated",
          "[feasibility]") {
  // A plan cut short of the path's end while braking: the trajectory holds the last speed with
  // no acceleration or jerk beyond the cut (profile_over_path), the check took the last row's
  // braking there (-3 m/s^2 over the race track's last 14 m with the speed held).
  const qpath::Vehicle v;
  const qpath::Path path = compile_file("paths/race_track.yaml");
  std::mt19937 rng(2512);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 6; ++trial) {
    qpath::SpeedProfileOptions o;
    o.end_speed_mps = 0.0;
    o.accel_max_mps2 = 1.0 + 3.0 * unit(rng);
    o.jerk_max_mps3 = 5.0 + 50.0 * unit(rng);
    const qpath::SpeedProfile plan = qpath::speed_profile(path, v, o).profile;
    REQUIRE(plan.planned());
    // Cut at a row in the last tenth (braking for the stop) or anywhere after the first fifth.
    const double share = trial % 2 == 0 ? 0.9 + 0.09 * unit(rng) : 0.2 + 0.7 * unit(rng);
    const auto keep = static_cast<std::size_t>(share * static_cast<double>(plan.l_m.size()));
    qpath::SpeedProfile cut = plan;
    for (auto* column : {&cut.l_m, &cut.speed_mps, &cut.accel_mps2, &cut.jerk_mps3}) {
      column->resize(keep);
    }
    INFO("trial " << trial << ": cut at l = " << cut.l_m.back() << " m, where accel "
                  << cut.accel_mps2.back() << " m/s^2");
    const std::vector<qpath::Progression> motion = qpath::progression_along(path, cut);
    const std::vector<qpath::Progression> flown =
        qpath::progression_along(path, qpath::profile_over_path(cut, path));
    std::size_t beyond = 0, differing = 0, unlike_flown = 0;
    for (std::size_t i = 0; i < motion.size(); ++i) {
      const double l = path.samples[i].l_m;
      const qpath::Progression& m = motion[i];
      if (l > cut.l_m.back()) {
        ++beyond;
        differing +=
            m.speed_mps != cut.speed_mps.back() || m.accel_mps2 != 0.0 || m.jerk_mps3 != 0.0;
      } else {
        differing += m.speed_mps != plan.speed_mps[i] || m.accel_mps2 != plan.accel_mps2[i] ||
                     m.jerk_mps3 != plan.jerk_mps3[i];
      }
      unlike_flown += std::abs(m.speed_mps - flown[i].speed_mps) > 1e-12 ||
                      std::abs(m.accel_mps2 - flown[i].accel_mps2) > 1e-9 ||
                      std::abs(m.jerk_mps3 - flown[i].jerk_mps3) > 1e-6;
    }
    CHECK(beyond == path.samples.size() - keep);
    CHECK(differing == 0);
    CHECK(unlike_flown == 0);
  }
  // Ends within the rounding of a written plan keep their rows' motion: a plan from hover whose
  // first row sits at 1e-9 m still starts with its jerk (else the reference would never leave).
  qpath::SpeedProfileOptions o;
  o.start_speed_mps = 0.0;
  o.jerk_max_mps3 = 20.0;
  qpath::SpeedProfile from_hover = qpath::speed_profile(path, v, o).profile;
  from_hover.l_m.front() = 1e-9;
  CHECK(from_hover.jerk_at(0.0) == from_hover.jerk_mps3.front());
  CHECK(from_hover.jerk_mps3.front() > 0.0);
  CHECK(from_hover.accel_at(path.length_m() + 1e-7) == from_hover.accel_mps2.back());
  CHECK_FALSE(from_hover.beyond_ends(path.length_m() + 1e-7));
  CHECK(from_hover.beyond_ends(path.length_m() + 1e-3));
  CHECK(from_hover.accel_at(-1.0) == 0.0);
}

TEST_CASE("speed_profile: a jerk-limited plan's own check is feasible, or it says it is not",
          "[feasibility]") {
  // The widening loop only widened the thrust's acceleration margin and then returned the
  // plan anyway: the flip loop at J = 60 needed 4.016 rad/s of tilt rate (limit 3.5), the
  // vertical loop at J = 30, 1 m/s^2 from hover 5 % less than the minimum thrust, both
  // written as if feasible.
  const qpath::Vehicle v;
  std::mt19937 rng(1540);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int repaired = 0, short_of = 0;
  for (const char* name : {"paths/flip_loop.yaml", "paths/vertical_loop.yaml"}) {
    const qpath::Path path = compile_file(name);
    for (int trial = 0; trial < 4; ++trial) {
      qpath::SpeedProfileOptions o;
      o.jerk_max_mps3 = trial == 0 ? 60.0 : 10.0 + 80.0 * unit(rng);
      o.accel_max_mps2 = trial == 0 ? 2.0 : 0.5 + 2.5 * unit(rng);
      if (trial % 2 == 1) o.start_speed_mps = 0.0;
      INFO(name << " trial " << trial << ": accel " << o.accel_max_mps2 << ", jerk "
                << *o.jerk_max_mps3);
      const qpath::SpeedProfileResult r = qpath::speed_profile(path, v, o);
      REQUIRE(r.profile.planned());
      REQUIRE(r.check);
      const qpath::CheckReport own = qpath::check_progression(
          path, v, qpath::progression_along(path, r.profile), {0.0, false});
      CHECK(r.check->feasible == own.feasible);
      CHECK(r.check->worst_margin == own.worst_margin);
      CHECK(r.check->violations.size() == own.violations.size());
      repaired += r.repair_rounds > 0 && own.feasible;
      short_of += !own.feasible;
      // Whatever the rounds did, the plan keeps its acceleration and jerk limits.
      for (std::size_t i = 0; i < r.profile.l_m.size(); ++i) {
        if (std::abs(r.profile.accel_mps2[i]) > o.accel_max_mps2 * (1.0 + 1e-9)) FAIL("a " << i);
        if (std::abs(r.profile.jerk_mps3[i]) > *o.jerk_max_mps3 * (1.0 + 1e-9)) FAIL("j " << i);
      }
    }
  }
  WARN(repaired << " plans repaired, " << short_of << " short of the limits");
  CHECK(repaired > 0);
}

TEST_CASE("speed_profile: an end in hover under a jerk limit is met (seeded)", "[feasibility]") {
  // The last point's time was bisected to just before the mean reached the end, leaving
  // 1e-9 m/s there, and a speed of 0 at the end was refused ("allow 1.40699e-09 m/s there;
  // expected at most that"): 20 of 40 seeded cases.
  const qpath::Vehicle v;
  std::mt19937 rng(24122026);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const char* name :
       {"paths/gate_course.yaml", "paths/circle.yaml", "paths/race_track.yaml"}) {
    const qpath::Path path = compile_file(name);
    for (int trial = 0; trial < 8; ++trial) {
      qpath::SpeedProfileOptions o;
      o.end_speed_mps = 0.0;
      if (trial % 2 == 0) o.start_speed_mps = 0.0;
      o.accel_max_mps2 = trial == 0 ? 2.0 : 0.3 + 3.0 * unit(rng);
      o.jerk_max_mps3 = trial == 0 ? 4.0 : 0.5 + 8.0 * unit(rng);
      INFO(name << " trial " << trial << ": accel " << o.accel_max_mps2 << ", jerk "
                << *o.jerk_max_mps3);
      qpath::SpeedProfileResult r;
      REQUIRE_NOTHROW(r = qpath::speed_profile(path, v, o));
      // (At rest: the mean of a motion that waits at the end once all of its window is there.)
      CHECK(r.profile.speed_mps.back() == 0.0);
      CHECK(r.profile.accel_mps2.back() == 0.0);
      // The jerk arriving there, of the last ramp from braking (at most accel_max) up to no
      // acceleration over the window 2 accel_max / jerk_max: in (0, jerk_max / 2].
      CHECK(r.profile.jerk_mps3.back() > 0.0);
      CHECK(r.profile.jerk_mps3.back() <= 0.5 * *o.jerk_max_mps3 * (1.0 + 1e-12));
      CHECK(r.profile.speed_mps[r.profile.l_m.size() - 2] > 0.0);
    }
  }
}

TEST_CASE("flown_speed_at: an unplanned profile is checked as it is flown, v^2 linear in l",
          "[feasibility]") {
  // A sparse user profile was checked with v linear in l and flown with v^2 linear: at
  // l = 25 m of the race track, 0 -> 50 m from 3 to 8 m/s, the check saw 5.5 m/s and the
  // trajectory flew 6.04.
  const qpath::Vehicle v;
  const qpath::Path path = compile_file("paths/race_track.yaml");
  std::mt19937 rng(25);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    qpath::SpeedProfile p;
    const int points = 2 + trial;
    for (int k = 0; k < points; ++k) {
      p.l_m.push_back(path.length_m() * k / (points - 1));
      p.speed_mps.push_back(1.0 + 8.0 * unit(rng));
    }
    const std::vector<qpath::Progression> motion = qpath::progression_along(path, p);
    for (std::size_t i = 0; i < path.samples.size(); i += 7) {
      const double l = path.samples[i].l_m;
      const std::size_t k = std::min<std::size_t>(
          static_cast<std::size_t>(std::upper_bound(p.l_m.begin(), p.l_m.end(), l) -
                                   p.l_m.begin()) -
              1,
          p.l_m.size() - 2);
      const double v0 = p.speed_mps[k], v1 = p.speed_mps[k + 1];
      const double s = (l - p.l_m[k]) / (p.l_m[k + 1] - p.l_m[k]);
      const double expected = std::sqrt(v0 * v0 + s * (v1 * v1 - v0 * v0));
      if (std::abs(motion[i].speed_mps - expected) > 1e-12 * (1.0 + expected)) {
        FAIL("trial " << trial << " at l = " << l << ": " << motion[i].speed_mps << " vs "
                      << expected);
      }
      // Inside an interval (two samples from its ends) l_ddot is its constant acceleration.
      const double from_point = std::min(l - p.l_m[k], p.l_m[k + 1] - l);
      if (from_point > 3.0 * path.step_m &&
          std::abs(motion[i].accel_mps2 - p.interval_accel_mps2(k)) > 1e-6) {
        FAIL("trial " << trial << " at l = " << l << ": l_ddot " << motion[i].accel_mps2 << " vs "
                      << p.interval_accel_mps2(k));
      }
    }
    // At the points, their own speeds, exactly.
    for (std::size_t k = 0; k < p.l_m.size(); ++k)
      CHECK(p.flown_speed_at(p.l_m[k]) == p.speed_mps[k]);
  }
}

TEST_CASE("speed_profile: options out of their ranges are refused, never planned (seeded)",
          "[feasibility]") {
  // Unchecked, a jerk limit of 0 crashed (average_in_time), 1e-9 did not end, a NaN margin gave
  // 40 m/s everywhere, a start speed of -1 a profile of -1 m/s and an infinite jerk limit an
  // all-zero profile of lap time 0.
  const qpath::Vehicle v;
  const qpath::Path path = compile_file("paths/race_track.yaml");
  const double nan = std::nan(""), inf = INFINITY;
  using Options = qpath::SpeedProfileOptions;
  const std::vector<std::pair<const char*, std::function<void(Options&, double)>>> fields = {
      {"acceleration limit", [](Options& o, double x) { o.accel_max_mps2 = x; }},
      {"jerk limit", [](Options& o, double x) { o.jerk_max_mps3 = x; }},
      {"margin", [](Options& o, double x) { o.margin = x; }},
      {"speed cap", [](Options& o, double x) { o.speed_max_mps = x; }},
      {"start speed", [](Options& o, double x) { o.start_speed_mps = x; }},
      {"end speed", [](Options& o, double x) { o.end_speed_mps = x; }},
  };
  // Per field: values out of its range (beside NaN and the infinities).
  const std::vector<std::vector<double>> bad = {
      {0.0, -2.0, 0.5 * qpath::kMinProfileAccelMps2, 2.0 * qpath::kMaxProfileAccelMps2},
      {0.0, -1.0, 1e-9, 0.5 * qpath::kMinJerkMps3, 2.0 * qpath::kMaxJerkMps3},
      {-0.5, 1.0, 1.5},
      {0.0, -1.0, 2.0 * qpath::kMaxSpeedMps},
      {-1.0, -1e-12, 2.0 * qpath::kMaxSpeedMps},
      {-1.0, -1e-12, 2.0 * qpath::kMaxSpeedMps},
  };
  std::mt19937 rng(2412);
  for (int trial = 0; trial < 40; ++trial) {
    const std::size_t f = rng() % fields.size();
    std::vector<double> values = bad[f];
    values.insert(values.end(), {nan, inf, -inf});
    const double x = values[rng() % values.size()];
    Options o;
    fields[f].second(o, x);
    INFO("trial " << trial << ": " << fields[f].first << " = " << x);
    CHECK_THROWS_WITH(
        qpath::validate_speed_profile_options(o),
        Catch::Contains("speed profile: expected") && Catch::Contains(fields[f].first));
    CHECK_THROWS_AS(qpath::speed_profile(path, v, o), qpath::InputError);
  }
  // The jerk limit's window 2 a / j: at most kMaxJerkWindowS (a = 2: j >= 0.04 m/s^3).
  Options o;
  o.jerk_max_mps3 = 2.0 * o.accel_max_mps2 / qpath::kMaxJerkWindowS;
  CHECK_NOTHROW(qpath::validate_speed_profile_options(o));
  o.jerk_max_mps3 = *o.jerk_max_mps3 * 0.99;
  CHECK_THROWS_WITH(qpath::validate_speed_profile_options(o),
                    Catch::Contains("expected a window of at most 100 s"));
  o.accel_max_mps2 = 1e3;
  o.jerk_max_mps3 = qpath::kMinJerkMps3;  // (pathcheck took it: its 2e6 s window did not end)
  CHECK_THROWS_WITH(qpath::speed_profile(path, v, o), Catch::Contains("at least 20 m/s^3"));
  // In range, the edges included: no refusal.
  Options edges;
  edges.margin = 0.0;
  edges.start_speed_mps = 0.0;
  edges.end_speed_mps = qpath::kMaxSpeedMps;
  edges.speed_max_mps = qpath::kMaxSpeedMps;
  edges.accel_max_mps2 = qpath::kMaxProfileAccelMps2;
  edges.jerk_max_mps3 = qpath::kMaxJerkMps3;
  CHECK_NOTHROW(qpath::validate_speed_profile_options(edges));
}

TEST_CASE("profile_coverage_note: a profile that does not span its path says so, either way",
          "[feasibility]") {
  // A profile of another path: short of the end, starting late, or running past the end (an
  // audit: the race track's 214 m profile on the 201 m figure eight said nothing).
  const qpath::Path path = compile_file("paths/race_track.yaml");
  const double length = path.length_m();
  const auto note = [&](double first, double last) {
    qpath::SpeedProfile p;
    p.l_m = {first, 0.5 * (first + last), last};
    p.speed_mps = {5.0, 6.0, 5.0};
    return qpath::profile_coverage_note(p, path);
  };
  CHECK(note(0.0, length).empty());
  CHECK(note(0.5 * path.step_m, length - 0.5 * path.step_m).empty());  // within a step
  CHECK(note(0.0, length - 1.0).find("its speed at its end holds beyond it") != std::string::npos);
  CHECK(note(2.0, length).find("its speed at its start holds") != std::string::npos);
  CHECK(note(2.0, length - 2.0).find("its speed at either end holds") != std::string::npos);
  CHECK(note(0.0, length + 0.05).empty());  // its length rounded up
  CHECK(note(0.0, length + 3.0).find("beyond the path's end are not used") != std::string::npos);
  CHECK(note(0.0, 300.0).find("to 300 m") != std::string::npos);
  CHECK(note(2.0, length + 3.0).find("its speed at its start holds") != std::string::npos);
}
