// Every command reaches what it asks for, whatever omega_n, ramps, kmax and neighbours
// (share/doc/path-generation.md, "Exact geometry"): property tests over seeded random scripts and
// the cases that used to miss.
#include <catch2/catch.hpp>

#include <numbers>
#include <random>

#include <fmt/format.h>
#include <Eigen/Geometry>

#include "path_test_support.hpp"
#include "qpath/io/yaml/script_yaml.hpp"

using namespace qpath;
using Eigen::Vector3d;
using qpath::test::compile;
using std::numbers::pi;

namespace {

constexpr double kDeg = pi / 180.0;

// A length after which a transient at omega_n has died out below 1e-15 (e^-40 * 41).
double settling_m(double omega_n_1pm) {
  return 40.0 / omega_n_1pm;
}

double angle_between(const Vector3d& a, const Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

Command make(CommandKind kind, CommandOverrides overrides = {}) {
  return {std::move(kind), overrides, {"random.yaml", 1, 1}, {}};
}

// What the script asks for, without any filter: the direction after each command.
struct IdealDirection {
  Vector3d T;
  void apply(const Turn& t) {
    const Vector3d u = (t.axis_N - t.axis_N.dot(T) * T).normalized();
    T = Eigen::AngleAxisd(t.angle_deg * kDeg, u) * T;
  }
  double climb() const { return std::asin(-T.z()); }
  void apply_climb_to(double climb_rad) {
    const Vector3d horizontal = Vector3d(T.x(), T.y(), 0.0).normalized();
    T = std::cos(climb_rad) * horizontal - std::sin(climb_rad) * Vector3d::UnitZ();
  }
};

struct RandomScript {
  Script script;
  Vector3d expected_T;  // the direction the path must settle to at its end
};

// Back-to-back turns about random axes and climbs, each with its own kmax, omega_n and ramp,
// sometimes separated by short straights, ending in a straight long enough to settle.
RandomScript random_turns_and_climbs(std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto in = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  RandomScript out;
  Script& s = out.script;
  s.where = {"random.yaml", 0, 0};
  s.start.heading_deg = in(-180, 180);
  s.start.climb_deg = in(-30, 30);
  s.defaults.omega_n_1pm = in(0.5, 4.0);
  IdealDirection ideal{Eigen::AngleAxisd(s.start.heading_deg * kDeg, Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(s.start.climb_deg * kDeg, Vector3d::UnitY()) *
                       Vector3d::UnitX()};
  s.commands.push_back(make(Straight{in(1.0, 10.0)}));
  const int count = 2 + static_cast<int>(unit(rng) * 5);
  double omega_slowest = s.defaults.omega_n_1pm;  // every transient has settled after 40 / it
  for (int i = 0; i < count; ++i) {
    CommandOverrides o;
    o.kmax_1pm = in(0.03, 0.3);
    o.omega_n_1pm = in(0.5, 4.0);
    omega_slowest = std::min(omega_slowest, *o.omega_n_1pm);
    const bool climb = unit(rng) < 0.4 && std::abs(ideal.T.z()) < 0.9;
    if (climb) {
      Climb c;
      double target = 0.0;
      if (unit(rng) < 0.5) {
        c.by_deg = (unit(rng) < 0.5 ? -1.0 : 1.0) * in(5.0, 30.0);
        target = ideal.climb() + *c.by_deg * kDeg;
      } else {
        c.to_deg = in(-40.0, 40.0);
        target = *c.to_deg * kDeg;
      }
      if (std::abs(target) > 80.0 * kDeg || std::abs(target - ideal.climb()) < 1.0 * kDeg) {
        continue;
      }
      o.ramp_m =
          unit(rng) < 0.5 ? 0.0 : in(0.0, 0.3) * std::abs(target - ideal.climb()) / *o.kmax_1pm;
      ideal.apply_climb_to(target);
      s.commands.push_back(make(c, o));
    } else {
      Turn t;
      t.angle_deg = (unit(rng) < 0.5 ? -1.0 : 1.0) * in(10.0, 200.0);
      t.axis_N = Vector3d(in(-1, 1), in(-1, 1), in(-1, 1));
      const double perpendicular = (t.axis_N - t.axis_N.dot(ideal.T) * ideal.T).norm();
      if (perpendicular < 0.2 * t.axis_N.norm()) continue;
      o.ramp_m = unit(rng) < 0.5 ? 0.0 : in(0.0, 0.3) * std::abs(t.angle_deg) * kDeg / *o.kmax_1pm;
      ideal.apply(t);
      s.commands.push_back(make(t, o));
    }
    if (unit(rng) < 0.3) s.commands.push_back(make(Straight{in(0.5, 5.0)}));
  }
  s.commands.push_back(make(Straight{settling_m(omega_slowest)}));
  out.expected_T = ideal.T;
  return out;
}

}  // namespace

TEST_CASE("exact geometry: random back-to-back turns and climbs end where the script points") {
  std::mt19937 rng(20261215);
  double worst = 0.0;
  int compiled = 0, refused = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const RandomScript r = random_turns_and_climbs(rng);
    Path path;
    try {
      path = generate_path(r.script, {0.02});
    } catch (const InputError& e) {
      // The only refusal allowed: the turn left too little angle for its ramps.
      INFO(e.what());
      INFO(format_script(r.script));
      CHECK(std::string(e.what()).find("too short for clothoid ramps") != std::string::npos);
      ++refused;
      continue;
    }
    ++compiled;
    const double error = angle_between(path.samples.back().T(), r.expected_T);
    INFO(fmt::format("trial {}: {} commands, error {:.3g} rad", trial, r.script.commands.size(),
                     error));
    CHECK(error < 1e-8);
    worst = std::max(worst, error);
  }
  WARN(fmt::format("{} compiled, {} refused, worst direction error {:.3g} rad", compiled, refused,
                   worst));
  CHECK(compiled >= 140);
}

TEST_CASE("exact geometry: random paths keep |q| = 1, |dr/dl| = 1 and C3 continuity") {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    RandomScript r = random_turns_and_climbs(rng);
    // A helix in the middle, entered straight from the command before it.
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Helix h;
    h.angle_deg = (unit(rng) < 0.5 ? -1 : 1) * (200.0 + 400.0 * unit(rng));
    h.cylinder_radius_m = 5.0 + 30.0 * unit(rng);
    h.axis_N = Vector3d(0.3 * unit(rng), 0.3 * unit(rng), 1.0);
    CommandOverrides o;
    o.omega_n_1pm = 0.5 + 3.0 * unit(rng);
    r.script.commands.insert(r.script.commands.begin() + 1, make(h, o));
    Path path;
    try {
      path = generate_path(r.script, {0.01});
    } catch (const InputError& e) {
      // The helix changes the directions the random script was made for, so a ramp may no
      // longer fit or a climb may go past vertical: refused, with the reason.
      INFO(e.what());
      const std::string what = e.what();
      CHECK((what.find("too short") != std::string::npos ||
             what.find("climb would reach") != std::string::npos));
      continue;
    }
    const double h_m = path.step_m;
    // k' is continuous with |k''| bounded, so over a step it changes by at most h sup|k''| (a
    // step in the desired curvature makes k'' jump, never k'); k changes by about h |k'|.
    double ddk_sup = 0.0;
    for (const PathSample& s : path.samples)
      ddk_sup = std::max(ddk_sup, std::hypot(s.ddk1, s.ddk2));
    double worst_q = 0.0, worst_speed = 0.0, worst_k = 0.0, worst_dk = 0.0;
    for (std::size_t i = 1; i + 2 < path.samples.size(); ++i) {
      const PathSample& a = path.samples[i];
      const PathSample& b = path.samples[i + 1];
      worst_q = std::max(worst_q, std::abs(a.q_NF.norm() - 1.0));
      const double speed = (b.r_N - path.samples[i - 1].r_N).norm() / (2.0 * h_m);
      worst_speed = std::max(worst_speed, std::abs(speed - 1.0));
      const double dk_max = std::max(std::hypot(a.dk1, a.dk2), std::hypot(b.dk1, b.dk2));
      const double dk_jump = std::hypot(b.dk1 - a.dk1, b.dk2 - a.dk2);
      const double k_jump = std::hypot(b.k1 - a.k1, b.k2 - a.k2);
      worst_dk = std::max(worst_dk, dk_jump / (h_m * ddk_sup + 1e-12));
      worst_k = std::max(worst_k, k_jump / (h_m * dk_max + 0.5 * h_m * h_m * ddk_sup + 1e-12));
      REQUIRE(std::isfinite(a.ddk1 + a.ddk2));
    }
    INFO("trial " << trial);
    CHECK(worst_q < 1e-12);
    CHECK(worst_speed < 1e-5);
    CHECK(worst_k < 1.2);
    CHECK(worst_dk < 1.2);
  }
}

namespace {

// The angle to the axis and the distance from it on the helix command's body: from where its
// entry has settled to where its exit correction begins.
struct HelixShape {
  double angle_min = 1e9, angle_max = -1e9;
  double radius_min = 1e9, radius_max = -1e9;
};

// omega_slowest: of the helix and the commands before it whose transients run into it.
HelixShape helix_shape(const Path& path, int command, const Vector3d& axis, double omega,
                       double omega_slowest) {
  const CommandSpan& span = path.commands[static_cast<std::size_t>(command)];
  const double from = span.l_start_m + settling_m(omega_slowest) * 0.5;
  const double to = span.l_end_m - 2.5 / omega;
  REQUIRE(to > from + 10.0);
  // The axis line: through the centre of curvature of the first settled sample.
  const PathSample first = path.at(from);
  const Vector3d kappa = first.k1 * first.N1() + first.k2 * first.N2();
  const Vector3d n = axis.normalized();
  const double sin2 = 1.0 - std::pow(first.T().dot(n), 2);
  // For a helix, the axis passes at cylinder radius from r along the principal normal.
  const Vector3d centre = first.r_N + kappa.normalized() * (sin2 / kappa.norm());
  HelixShape shape;
  for (double l = from; l <= to; l += 0.5) {
    const PathSample s = path.at(l);
    const double angle = angle_between(s.T(), n);
    const Vector3d d = s.r_N - centre;
    const double radius = (d - d.dot(n) * n).norm();
    shape.angle_min = std::min(shape.angle_min, angle);
    shape.angle_max = std::max(shape.angle_max, angle);
    shape.radius_min = std::min(shape.radius_min, radius);
    shape.radius_max = std::max(shape.radius_max, radius);
  }
  return shape;
}

}  // namespace

TEST_CASE(
    "exact geometry: random helices settle on their axis, cone and cylinder and turn by their "
    "angle") {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto in = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  for (int trial = 0; trial < 30; ++trial) {
    Script s;
    s.where = {"random.yaml", 0, 0};
    s.start.heading_deg = in(-180, 180);
    s.defaults.omega_n_1pm = in(0.5, 3.0);
    s.commands.push_back(make(Straight{in(1, 10)}));
    // Entered straight after a climb (its transient still running) or after a settled straight.
    Climb climb;
    climb.by_deg = in(-25, 25);
    CommandOverrides co;
    co.kmax_1pm = in(0.05, 0.2);
    s.commands.push_back(make(climb, co));
    const bool settled_before = unit(rng) < 0.5;
    if (settled_before) s.commands.push_back(make(Straight{settling_m(s.defaults.omega_n_1pm)}));
    Helix h;
    h.cylinder_radius_m = in(5.0, 40.0);
    h.axis_N = unit(rng) < 0.5 ? Vector3d(0, 0, 1) : Vector3d(in(-0.4, 0.4), in(-0.4, 0.4), 1.0);
    CommandOverrides ho;
    ho.omega_n_1pm = in(0.5, 3.0);
    // Long enough to settle and then be measured: at least 60 / omega + 30 m of helix.
    const double slowest = std::min(*ho.omega_n_1pm, s.defaults.omega_n_1pm);
    const double shortest_deg = (60.0 / slowest + 30.0) / h.cylinder_radius_m / kDeg;
    h.angle_deg = (unit(rng) < 0.5 ? -1 : 1) * std::max(in(360.0, 720.0), shortest_deg);
    s.commands.push_back(make(h, ho));
    s.commands.push_back(
        make(Straight{settling_m(std::min(*ho.omega_n_1pm, s.defaults.omega_n_1pm))}));
    const Path path = generate_path(s, {0.01});
    const int helix = static_cast<int>(s.commands.size()) - 2;

    // What the script asks for: the angle to the axis of the direction before the helix.
    IdealDirection ideal{Eigen::AngleAxisd(s.start.heading_deg * kDeg, Vector3d::UnitZ()) *
                         Vector3d::UnitX()};
    ideal.apply_climb_to(*climb.by_deg * kDeg);
    const Vector3d n = h.axis_N.normalized();
    const double beta = angle_between(ideal.T, n);

    const HelixShape shape = helix_shape(path, helix, n, *ho.omega_n_1pm,
                                         std::min(*ho.omega_n_1pm, s.defaults.omega_n_1pm));
    INFO(
        fmt::format("trial {}: beta {:.4f} deg, angle [{:.6f}, {:.6f}], radius [{:.6f}, {:.6f}] "
                    "for {}",
                    trial, beta / kDeg, shape.angle_min / kDeg, shape.angle_max / kDeg,
                    shape.radius_min, shape.radius_max, h.cylinder_radius_m));
    CHECK(std::abs(shape.angle_min - beta) < 0.01 * kDeg);
    CHECK(std::abs(shape.angle_max - beta) < 0.01 * kDeg);
    CHECK(shape.radius_min > h.cylinder_radius_m * (1.0 - 1e-3));
    CHECK(shape.radius_max < h.cylinder_radius_m * (1.0 + 1e-3));

    // Once settled after the helix: the same angle to the axis, turned by the angle about it.
    const Vector3d end = path.samples.back().T();
    CHECK(std::abs(angle_between(end, n) - beta) < 1e-7);
    const Vector3d u1 = (ideal.T - ideal.T.dot(n) * n).normalized(), u2 = n.cross(u1);
    const double turned = std::atan2(end.dot(u2), end.dot(u1));
    CHECK(std::abs(std::remainder(turned - h.angle_deg * kDeg, 2 * pi)) < 1e-7);
  }
}

TEST_CASE("exact geometry: turns with their own omega_n back to back turn by the sum") {
  const Path path = compile(R"(
commands:
  - straight: {length_m: 20}
  - turn: {angle_deg: 120, omega_n_1pm: 2.5, radius_m: 15}
  - turn: {angle_deg: -135, omega_n_1pm: 0.7, radius_m: 15}
  - turn: {angle_deg: 75, omega_n_1pm: 4, radius_m: 15}
  - straight: {length_m: 60}
)");
  const Vector3d T = path.samples.back().T();
  CHECK(std::abs(std::atan2(T.y(), T.x()) - 60.0 * kDeg) < 1e-9);
}

TEST_CASE("exact geometry: a climb right after a turn reaches its angle, and the heading stays") {
  const Path path = compile(R"(
commands:
  - straight: {length_m: 20}
  - turn: {angle_deg: 90, radius_m: 12, omega_n_1pm: 3}
  - climb: {by_deg: 20, radius_m: 20, omega_n_1pm: 1.2}
  - straight: {length_m: 50}
)");
  const PathSample& end = path.samples.back();
  CHECK(std::abs(qpath::test::heading_rad(end) - 90.0 * kDeg) < 1e-9);
  CHECK(std::abs(qpath::test::climb_rad(end) - 20.0 * kDeg) < 1e-9);
}

TEST_CASE("exact geometry: the example helices keep their climb angle and cylinder") {
  struct Case {
    const char* file;
    int helix;
    double climb_deg, radius_m, omega;
  };
  for (const Case& c : {Case{"paths/helix.yaml", 2, 10.0, 20.0, 1.0},
                        Case{"paths/mixed_3d.yaml", 4, 15.0, 18.0, 1.0}}) {
    const Path path = generate_path(load_script(qpath::test::source_path(c.file)));
    const HelixShape shape = helix_shape(path, c.helix, Vector3d::UnitZ(), c.omega, c.omega);
    INFO(c.file);
    // The angle to the down axis is 90 deg + the climb angle.
    CHECK(std::abs(shape.angle_min / kDeg - 90.0 - c.climb_deg) < 0.01);
    CHECK(std::abs(shape.angle_max / kDeg - 90.0 - c.climb_deg) < 0.01);
    CHECK(shape.radius_min > c.radius_m * (1 - 1e-3));
    CHECK(shape.radius_max < c.radius_m * (1 + 1e-3));
  }
}

TEST_CASE("exact geometry: a settled start on a helix is a helix from the first sample") {
  const Path path = compile(R"(
start: {heading_deg: 30, climb_deg: 12, settled: true}
commands:
  - helix: {angle_deg: 360, cylinder_radius_m: 15}
)");
  double lo = 1e9, hi = -1e9;
  for (const PathSample& s : path.samples) {
    lo = std::min(lo, qpath::test::climb_rad(s));
    hi = std::max(hi, qpath::test::climb_rad(s));
  }
  CHECK(std::abs(lo - 12.0 * kDeg) < 1e-9);
  CHECK(std::abs(hi - 12.0 * kDeg) < 1e-9);
  CHECK((path.samples.back().r_N - path.samples.front().r_N).head<2>().norm() < 1e-7);
}

TEST_CASE("exact geometry: a settled first command followed by others ends at its angle (seeded)") {
  // A settled start's steady turn carries 2 K / omega_n (a ramp's: -3 K / (ramp omega_n^2)) past
  // the command's end; on an open path that is taken off the command, so it ends, once settled,
  // at the start direction turned by its angle, whatever K, omega_n and ramp (it overturned by
  // exactly that before: 45.8 deg for a 90 deg turn at K = 0.2, omega_n = 0.5).
  std::mt19937 rng(20261224);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto in = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  double worst = 0.0;
  int compiled = 0;
  for (int trial = 0; trial < 60; ++trial) {
    Script s;
    s.where = {"random.yaml", 0, 0};
    s.start.settled = true;
    s.start.heading_deg = in(-180, 180);
    s.start.climb_deg = in(-30, 30);
    const Vector3d start_T = Eigen::AngleAxisd(s.start.heading_deg * kDeg, Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(s.start.climb_deg * kDeg, Vector3d::UnitY()) *
                             Vector3d::UnitX();
    IdealDirection ideal{start_T};
    CommandOverrides o;
    o.kmax_1pm = in(0.02, 0.3);
    o.omega_n_1pm = in(0.5, 4.0);
    const int kind = trial % 3;
    if (kind == 0) {
      Turn t;
      t.angle_deg = (unit(rng) < 0.5 ? -1.0 : 1.0) * in(60.0, 300.0);
      t.axis_N = Vector3d(in(-0.3, 0.3), in(-0.3, 0.3), 1.0);
      o.ramp_m = unit(rng) < 0.5 ? 0.0 : in(0.0, 0.2) * std::abs(t.angle_deg) * kDeg / *o.kmax_1pm;
      ideal.apply(t);
      s.commands.push_back(make(t, o));
    } else if (kind == 1) {
      Climb c;
      c.by_deg = (unit(rng) < 0.5 ? -1.0 : 1.0) * in(30.0, 50.0);
      ideal.apply_climb_to(ideal.climb() + *c.by_deg * kDeg);
      if (std::abs(ideal.climb()) > 80.0 * kDeg) continue;
      s.commands.push_back(make(c, o));
    } else {
      Helix h;
      h.angle_deg = (unit(rng) < 0.5 ? -1.0 : 1.0) * in(200.0, 700.0);
      h.cylinder_radius_m = in(5.0, 30.0);
      o.kmax_1pm.reset();
      const double azimuth = h.angle_deg * kDeg;
      ideal.T = Eigen::AngleAxisd(azimuth, Vector3d::UnitZ()) * start_T;  // the cone's
      s.commands.push_back(make(h, o));
    }
    s.commands.push_back(make(Straight{settling_m(*o.omega_n_1pm)}));
    INFO(format_script(s));
    Path path;
    try {
      path = generate_path(s, {0.02});
    } catch (const InputError& e) {
      INFO(e.what());  // a settled ramp or turn shorter than what its steady state carries
      CHECK(std::string(e.what()).find("carries") != std::string::npos);
      continue;
    }
    ++compiled;
    const double error = angle_between(path.samples.back().T(), ideal.T);
    CHECK(error < 1e-8);
    worst = std::max(worst, error);
  }
  WARN(fmt::format("{} of 60 compiled, worst direction error {:.3g} rad", compiled, worst));
  CHECK(compiled >= 50);
  // Where the path ends on the settled command, it is that steady turn from its first sample to
  // its last (a quarter circle, not shortened), and a closed lap of it closes.
  const Path quarter = compile(R"(
start: {settled: true}
commands:
  - turn: {angle_deg: 90, radius_m: 5, omega_n_1pm: 0.5}
)");
  CHECK(std::abs(qpath::test::heading_rad(quarter.samples.back()) - 90.0 * kDeg) < 1e-9);
  CHECK((quarter.samples.back().r_N - Vector3d(5.0, 5.0, 0.0)).norm() < 1e-9);
}

TEST_CASE("exact geometry: requests that cannot be met are errors at the command") {
  // omega_n on a straight would do nothing.
  CHECK_THROWS_WITH(
      compile(R"(
commands:
  - turn: {angle_deg: 90}
  - straight: {length_m: 10, omega_n_1pm: 3}
)"),
      Catch::Contains("test.yaml:4:5") && Catch::Contains("a straight has no curvature to filter"));
  // Settings beyond anything flown would overflow or make the command vanish.
  CHECK_THROWS_WITH(compile("commands:\n  - turn: {angle_deg: 90, radius_m: 1e-20}\n"),
                    Catch::Contains("test.yaml:2:5: turn: expected kmax_1pm in [1e-6, 1000]"));
  CHECK_THROWS_WITH(compile("commands:\n  - turn: {angle_deg: 90, omega_n_1pm: 1e155}\n"),
                    Catch::Contains("expected omega_n_1pm in [1e-4, 1000] 1/m, got 1e+155"));
  CHECK_THROWS_WITH(compile("commands:\n  - helix: {angle_deg: 90, cylinder_radius_m: 1e-300}\n"),
                    Catch::Contains("expected cylinder_radius_m in [1e-3, 1e6] m"));
  // A second YAML document would be ignored silently.
  CHECK_THROWS_WITH(compile("commands:\n  - straight: {length_m: 5}\n---\ncommands: []\n"),
                    Catch::Contains("test.yaml:4:1: a second YAML document"));
  // Ramps longer than the turn: the message says how much ramp would fit.
  CHECK_THROWS_WITH(compile(R"(
commands:
  - turn: {angle_deg: 90, radius_m: 5, omega_n_1pm: 4}
  - turn: {angle_deg: 20, radius_m: 5, omega_n_1pm: 0.5, ramp_m: 2}
)"),
                    Catch::Contains("test.yaml:4:5") && Catch::Contains("expected ramp_m <= 1.74"));
  // A climb 2e-8 below its ramps' ceiling after a helix: Newton's near-singular Jacobian asked
  // for a trial climb of 48,000 rad (925 km of path) and pathc hung (a fit's trial found it).
  // Now its steps are bounded and the request is refused at once.
  CHECK_THROWS_WITH(compile(R"(
start: {position_m: [0, 0, -10]}
defaults: {omega_n_1pm: 1, ramp_m: 5}
commands:
  - straight: {length_m: 30}
  - turn: {angle_deg: 90, kmax_1pm: 0.3035855166517495, omega_n_1pm: 5}
  - straight: {length_m: 20}
  - climb: {by_deg: 15, kmax_1pm: 0.05235458921743233, omega_n_1pm: 5}
  - helix: {angle_deg: -360, cylinder_radius_m: 18}
  - climb: {to_deg: 0, kmax_1pm: 0.052359876082337768, omega_n_1pm: 5}
  - straight: {length_m: 25}
)"),
                    Catch::Contains("test.yaml:10:5: cannot make the climb"));
  // The same bound let a turn after a slow helix be made that had been refused ("off by 14.1
  // deg"): its Newton steps of 50 to 180 areas had led it astray (an audit's random script).
  CHECK_NOTHROW(compile(R"(
start: {position_m: [18.2, -40.84, -11.466], heading_deg: 120.44}
defaults: {omega_n_1pm: 1.9187830368361043, kmax_1pm: 0.18278692065398863}
commands:
  - helix: {cylinder_radius_m: 1.882790312542291, angle_deg: -558.9950184878531,
            omega_n_1pm: 0.15351901756868755}
  - turn: {angle_deg: 30.22256324858842, kmax_1pm: 0.053457639152815234,
           axis: [-0.9112197717378312, -0.3782739274936465, -0.16305631963400355],
           omega_n_1pm: 4.637825738635573}
  - straight: {length_m: 39.5}
)"));
}

TEST_CASE("generate_path: a neighbouring path's Newton hints give the same path and geometry",
          "[path][exact]") {
  // A climb straight into a level turn: the climb's transient is out of the turn's plane, so
  // the turn needs its Newton. The solver's probes start it where the base path's ended.
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int warm_differs = 0;  // trials whose hinted path is not bit for bit the cold one
  for (int trial = 0; trial < 6; ++trial) {
    const double omega = 0.3 + 1.2 * u(rng), climb = 5.0 + 20.0 * u(rng);
    const double turn = 40.0 + 140.0 * u(rng), radius = 10.0 + 20.0 * u(rng);
    const auto script_of = [&](double climb_deg) {
      return parse_script(fmt::format("defaults: {{omega_n_1pm: {:.4f}}}\n"
                                      "commands:\n"
                                      "  - straight: {{length_m: 10}}\n"
                                      "  - climb: {{by_deg: {:.12g}, radius_m: 20}}\n"
                                      "  - turn: {{angle_deg: {:.4f}, radius_m: {:.4f}}}\n"
                                      "  - straight: {{length_m: {:.1f}}}\n",
                                      omega, climb_deg, turn, radius, settling_m(omega)),
                          "hint.yaml");
    };
    PathCheckpoints base_checkpoints;
    GenerateOptions recording;
    recording.checkpoints = &base_checkpoints;
    const Path base = generate_path(script_of(climb), recording);
    INFO("omega " << omega << ", climb " << climb << ", turn " << turn << ", radius " << radius);
    REQUIRE(base_checkpoints.at_command.size() == 4);
    REQUIRE(base_checkpoints.at_command[2].hint.has_value());  // the turn had a Newton
    // A probe of the climb angle, as the solver's: cold and started from the base's Newton.
    const Script probe = script_of(climb * (1.0 + 1e-5));
    const Path cold = generate_path(probe);
    GenerateOptions hinted_options;
    hinted_options.hints = &base_checkpoints;
    const Path hinted = generate_path(probe, hinted_options);
    REQUIRE(hinted.samples.size() == cold.samples.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < cold.samples.size(); ++i) {
      worst = std::max(worst, (hinted.samples[i].r_N - cold.samples[i].r_N).norm());
    }
    CHECK(worst < 1e-9);
    // The turn still turns exactly (the cold path's exactness is tested above): the same
    // direction at the end, to the Newton's tolerance.
    CHECK(angle_between(hinted.samples.back().T(), cold.samples.back().T()) < 1e-10);
    warm_differs += worst > 0.0 ? 1 : 0;
    // A hint that is far off (a wrong kick, no Jacobian) costs iterations, not exactness.
    PathCheckpoints wrong = base_checkpoints;
    wrong.at_command[2].hint->solution += Eigen::Vector2d(0.01, 0.05);
    wrong.at_command[2].hint->jacobian.setZero();
    GenerateOptions wrong_options;
    wrong_options.hints = &wrong;
    const Path misled = generate_path(probe, wrong_options);
    REQUIRE(misled.samples.size() == cold.samples.size());
    CHECK((misled.samples.back().r_N - cold.samples.back().r_N).norm() < 1e-9);
    CHECK(angle_between(misled.samples.back().T(), cold.samples.back().T()) < 1e-10);
  }
  CHECK(warm_differs > 0);  // the hints were used
}
