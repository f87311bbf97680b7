// design_velocity: closed forms, vertical loop intervals, agreement with a brute-force bisection
// over the sampled check.
#include <fmt/format.h>
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "path_test_support.hpp"
#include "qpath/feasibility/design_velocity.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/io/yaml/vehicle_yaml.hpp"
#include "qpath/path/path_generator.hpp"

namespace {

qpath::Path compile_file(const std::string& relative) {
  return qpath::generate_path(qpath::load_script(std::string(QPATH_SOURCE_DIR) + "/" + relative));
}

qpath::Vehicle hummingbird() {
  return qpath::load_vehicle(QPATH_SOURCE_DIR "/share/vehicles/hummingbird.yaml");
}

// Brute force: feasibility at V over every sample, bisected between a feasible and an infeasible
// speed.
bool feasible(const qpath::Path& path, const qpath::Vehicle& v, double V, double margin) {
  const auto g = qpath::sample_geometry(path);
  return qpath::worst_margin_at_speed(g, 0, g.size(), V, v).margin >= margin;
}

double bisect_end(const qpath::Path& path, const qpath::Vehicle& v, double ok_speed,
                  double bad_speed, double margin = 0.0) {
  REQUIRE(feasible(path, v, ok_speed, margin));
  REQUIRE_FALSE(feasible(path, v, bad_speed, margin));
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (ok_speed + bad_speed);
    (feasible(path, v, mid, margin) ? ok_speed : bad_speed) = mid;
  }
  return 0.5 * (ok_speed + bad_speed);
}

}  // namespace

TEST_CASE("design_velocity: level straight flight, v_max = sqrt((dT_max a_z)^2 - g^2) / c_d",
          "[design_velocity]") {
  const qpath::Vehicle v = hummingbird();
  const qpath::Path path = compile_file("tests/data/level_straight.yaml");
  const auto report = qpath::design_velocity(path, v);
  const double expected =
      std::sqrt(std::pow(v.delta_T_max * v.a_z_mps2, 2) - std::pow(v.gravity_mps2, 2)) / v.c_d_1ps;
  CHECK(expected == Approx(9.85).epsilon(1e-3));
  REQUIRE(report.intervals.size() == 1);
  CHECK(report.intervals[0].lo_mps == 0.0);
  CHECK(report.v_max_mps == Approx(expected).epsilon(1e-9));
  REQUIRE(report.intervals[0].hi_bound);
  CHECK(report.intervals[0].hi_bound->place.limit == qpath::Limit::kThrustMax);
  CHECK(report.solver.usable);
  CHECK(report.solver.fallbacks == 0);
  // With a 10 % margin: delta_T <= 0.9.
  qpath::DesignVelocityOptions o;
  o.margin = 0.1;
  const double with_margin =
      std::sqrt(std::pow(0.9 * v.a_z_mps2, 2) - std::pow(v.gravity_mps2, 2)) / v.c_d_1ps;
  CHECK(qpath::design_velocity(path, v, o).v_max_mps == Approx(with_margin).epsilon(1e-9));
}

TEST_CASE("design_velocity: long level turn, |t|^2 = (c_d V)^2 + (k V^2)^2 + g^2",
          "[design_velocity]") {
  const qpath::Vehicle v = hummingbird();
  const qpath::Path path = compile_file("tests/data/level_turn.yaml");
  const auto report = qpath::design_velocity(path, v);
  const double k = 0.05, c = v.c_d_1ps, g = v.gravity_mps2;
  const double A2 = std::pow(v.delta_T_max * v.a_z_mps2, 2);
  // k^2 V^4 + c^2 V^2 + g^2 - A^2 = 0
  const double V2 = (-c * c + std::sqrt(std::pow(c, 4) + 4.0 * k * k * (A2 - g * g))) / (2 * k * k);
  REQUIRE(report.commands.size() == 3);
  const auto& turn = report.commands[1];
  CHECK(turn.name == "turn");
  CHECK(turn.v_max_mps == Approx(std::sqrt(V2)).epsilon(1e-6));
  REQUIRE(turn.intervals.back().hi_bound);
  CHECK(turn.intervals.back().hi_bound->place.limit == qpath::Limit::kThrustMax);
  // The whole path is bound by the turn, below the straight's 9.85 m/s.
  CHECK(report.v_max_mps == Approx(std::sqrt(V2)).epsilon(1e-6));
  CHECK(report.commands[0].v_max_mps > report.v_max_mps);
}

TEST_CASE("design_velocity: vertical loop, with drag the descending side needs too little thrust",
          "[design_velocity]") {
  const qpath::Vehicle v = hummingbird();
  const qpath::Path path = compile_file("tests/data/vertical_loop.yaml");
  const auto report = qpath::design_velocity(path, v);
  INFO(qpath::format_design_velocity(report, path));
  // c_d = 2: on the way down drag balances gravity near V = g / c_d, and the thrust needed falls
  // below delta_T_min before anything else binds; faster, the climb needs too much thrust.
  REQUIRE(report.intervals.size() == 1);
  const auto& slow = report.intervals[0];
  CHECK(slow.lo_mps == 0.0);
  CHECK(slow.hi_mps < v.gravity_mps2 / v.c_d_1ps);
  REQUIRE(slow.hi_bound);
  CHECK(slow.hi_bound->place.limit == qpath::Limit::kThrustMin);
  CHECK(slow.hi_bound->place.command == 1);
  CHECK(path.at(slow.hi_bound->place.l_m).T().z() > 0.5);  // descending (NED: T points down)
  // The straights alone are good to 9.85 m/s.
  CHECK(report.commands[0].v_max_mps == Approx(9.8467).epsilon(1e-4));
}

TEST_CASE("design_velocity: vertical loop, feasible slowly and fast (flip) but not in between",
          "[design_velocity]") {
  const qpath::Vehicle v =
      qpath::load_vehicle(QPATH_SOURCE_DIR "/tests/data/aerobatic_vehicle.yaml");
  const qpath::Path path = compile_file("tests/data/vertical_loop.yaml");
  const auto report = qpath::design_velocity(path, v);
  INFO(qpath::format_design_velocity(report, path));
  REQUIRE(report.intervals.size() == 2);
  const auto& slow = report.intervals[0];
  const auto& fast = report.intervals[1];
  CHECK(slow.lo_mps == 0.0);
  // The gap holds V = sqrt(g r), where k V^2 = g at the top and the thrust would vanish there.
  const double flip = std::sqrt(v.gravity_mps2 * 10.0);
  CHECK(slow.hi_mps < flip);
  CHECK(fast.lo_mps > flip);
  REQUIRE(slow.hi_bound);
  REQUIRE(fast.lo_bound);
  CHECK(slow.hi_bound->place.limit == qpath::Limit::kThrustMin);
  CHECK(fast.lo_bound->place.limit == qpath::Limit::kThrustMin);
  // Over the top the specific thrust points up (ordinary attitude) slowly, down (flip) fast.
  const auto geometry = qpath::sample_geometry(path);
  std::size_t top = 0;
  for (std::size_t i = 0; i < path.samples.size(); ++i) {
    if (path.samples[i].r_N.z() < path.samples[top].r_N.z()) top = i;
  }
  const auto thrust_z = [&](double V) {
    const auto& g = geometry[top];
    return (V * V * g.kappa_N + v.c_d_1ps * V * g.T_N).z() - v.gravity_mps2;
  };
  CHECK(thrust_z(0.5 * (slow.lo_mps + slow.hi_mps)) < 0.0);
  CHECK(thrust_z(0.5 * (fast.lo_mps + fast.hi_mps)) > 0.0);
  // Maximum thrust ends the fast interval, in the lower half of the loop (centre at z = -25 m).
  REQUIRE(fast.hi_bound);
  CHECK(fast.hi_bound->place.limit == qpath::Limit::kThrustMax);
  const qpath::PathSample low = path.at(fast.hi_bound->place.l_m);
  CHECK(low.r_N.z() > -25.0);
  CHECK(std::abs(low.T().z()) < 0.5);
  // Feasible in both intervals, not in the gap.
  CHECK(qpath::check_constant_speed(path, v, 0.5 * (slow.lo_mps + slow.hi_mps)).feasible);
  CHECK(qpath::check_constant_speed(path, v, 0.5 * (fast.lo_mps + fast.hi_mps)).feasible);
  CHECK_FALSE(qpath::check_constant_speed(path, v, 0.5 * (slow.hi_mps + fast.lo_mps)).feasible);
}

TEST_CASE("design_velocity: Ceres agrees with a brute-force bisection within 0.5 %",
          "[design_velocity]") {
  const std::string aerobatic = "tests/data/aerobatic_vehicle.yaml";
  const std::string humming = "share/vehicles/hummingbird.yaml";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"tests/data/level_straight.yaml", humming},
      {"tests/data/level_turn.yaml", humming},
      {"tests/data/vertical_loop.yaml", humming},
      {"paths/race_track.yaml", humming},
      {"paths/race_track.yaml", "share/vehicles/racer.yaml"},
      {"tests/data/vertical_loop.yaml", aerobatic}};
  for (const auto& [file, vehicle_file] : cases) {
    const qpath::Vehicle v =
        qpath::load_vehicle(std::string(QPATH_SOURCE_DIR) + "/" + vehicle_file);
    for (const double margin : {0.0, 0.1}) {
      INFO(file << " with " << vehicle_file << ", margin " << margin);
      const qpath::Path path = compile_file(file);
      qpath::DesignVelocityOptions o;
      o.margin = margin;
      const auto report = qpath::design_velocity(path, v, o);
      REQUIRE_FALSE(report.intervals.empty());
      CHECK(report.solver.fallbacks == 0);
      for (const auto& s : report.intervals) {
        if (s.hi_bound) {
          const double brute = bisect_end(path, v, 0.99 * s.hi_mps, 1.01 * s.hi_mps, margin);
          CHECK(std::abs(s.hi_mps - brute) <= 0.005 * brute);
          CHECK(std::abs(s.hi_mps - brute) <= 1e-6 * brute);  // in fact far closer
        }
        if (s.lo_bound) {
          const double brute = bisect_end(path, v, 1.01 * s.lo_mps, 0.99 * s.lo_mps, margin);
          CHECK(std::abs(s.lo_mps - brute) <= 0.005 * brute);
        }
      }
      // 0.95 v_max feasible, 1.05 v_max infeasible.
      CHECK(qpath::check_constant_speed(path, v, 0.95 * report.v_max_mps, {margin}).feasible);
      CHECK_FALSE(qpath::check_constant_speed(path, v, 1.05 * report.v_max_mps, {margin}).feasible);
    }
  }
}

TEST_CASE("design_velocity: seeded random paths and vehicles agree with brute force",
          "[design_velocity]") {
  // Turns about tilted axes, with and without ramps, climbs and straights of random lengths at
  // random omega_n, each checked by vehicles with random limits: every interval end the solver
  // finds is the brute-force root, and its binding place is the first worst sample along the
  // path there, whose limit is exceeded just beyond it.
  std::mt19937 rng(20261217);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto in = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  int ends = 0;
  for (int trial = 0; trial < 10; ++trial) {
    std::string yaml = fmt::format("defaults: {{radius_m: {}, omega_n_1pm: {}, ramp_m: {}}}\n",
                                   in(8.0, 40.0), in(0.4, 4.0), trial % 2 ? in(0.0, 1.5) : 0.0);
    yaml += "commands:\n";
    for (int k = 0; k < 4; ++k) {
      yaml += fmt::format("  - straight: {{length_m: {}}}\n", in(2.0, 25.0));
      if (k % 2 == 0) {
        yaml += fmt::format("  - turn: {{angle_deg: {}, axis: [{}, {}, 1], omega_n_1pm: {}}}\n",
                            in(-300.0, 300.0), in(-0.6, 0.6), in(-0.6, 0.6), in(0.3, 5.0));
      } else {
        const double by = in(10.0, 40.0);
        yaml += fmt::format("  - climb: {{by_deg: {}, radius_m: {}}}\n", k % 4 == 1 ? by : -by,
                            in(10.0, 50.0));
      }
    }
    yaml += "  - straight: {length_m: 20}\n";
    qpath::Vehicle v = hummingbird();
    v.delta_T_max *= in(0.8, 1.5);
    v.body_rate_max_radps *= in(0.3, 1.5);
    v.thrust_rate_max_1ps *= in(0.3, 1.5);
    v.c_d_1ps *= in(0.0, 2.0);
    qpath::DesignVelocityOptions o;
    o.margin = in(0.0, 0.2);
    const qpath::Path path = qpath::test::compile(yaml);
    const auto report = qpath::design_velocity(path, v, o);
    INFO("trial " << trial << ", margin " << o.margin << "\n"
                  << yaml << qpath::format_design_velocity(report, path));
    CHECK(report.solver.fallbacks == 0);
    const auto g = qpath::sample_geometry(path);
    for (const auto& c : report.commands) {
      std::size_t begin = g.size(), end = 0;
      for (std::size_t i = 0; i < g.size(); ++i) {
        if (g[i].command == c.command) begin = std::min(begin, i), end = i + 1;
      }
      for (const auto& s : c.intervals) {
        for (const auto* bound : {&s.lo_bound, &s.hi_bound}) {
          if (!*bound) continue;
          ++ends;
          const double V = (*bound)->speed_mps;
          const bool above = bound == &s.hi_bound;  // infeasible above the end
          // The margin crosses the required one at V, on the full samples of the command.
          const auto at = [&](double speed) {
            return qpath::worst_margin_at_speed(g, begin, end, speed, v).margin;
          };
          CHECK(std::abs(at(V) - o.margin) < 1e-9);
          CHECK((at(V * (above ? 1.0 + 1e-6 : 1.0 - 1e-6)) < o.margin));
          CHECK((at(V * (above ? 1.0 - 1e-6 : 1.0 + 1e-6)) >= o.margin));
          // Binding place: the first sample along the path as bad as the worst at V; its limit
          // is exceeded just beyond V.
          const double worst = at(V);
          std::size_t first = end;
          for (std::size_t i = begin; i < end && first == end; ++i) {
            if (qpath::requirement_at(g[i], {V, 0.0, 0.0}, v).worst_margin() <= worst + 1e-12) {
              first = i;
            }
          }
          REQUIRE(first < end);
          CHECK((*bound)->place.l_m == g[first].l_m);
          const double beyond = V * (above ? 1.0 + 1e-6 : 1.0 - 1e-6);
          const auto r = qpath::requirement_at(g[first], {beyond, 0.0, 0.0}, v);
          CHECK(r.margins[static_cast<int>((*bound)->place.limit)] < o.margin);
        }
      }
    }
  }
  CHECK(ends >= 20);  // the trials exercise the solver
}
