// Path generation (eq 9-11) against what is known exactly.
#include <catch2/catch.hpp>

#include <algorithm>
#include <numbers>
#include <random>
#include <span>

#include <fmt/format.h>

#include "path_test_support.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/path/frame_integration.hpp"
#include "qpath/path/path_summary.hpp"
#include "qpath/path/turning_plane.hpp"

using namespace qpath;
using qpath::test::compile;
using std::numbers::pi;

namespace {

const char* kMixed3d = R"(
start: {position_m: [1, 2, -3], heading_deg: 20, climb_deg: 5}
defaults: {radius_m: 12, omega_n_1pm: 1.5, ramp_m: 3}
commands:
  - straight: {length_m: 10}
  - turn: {angle_deg: 70, axis: [0.3, 1, 0.2]}
  - helix: {angle_deg: -200, cylinder_radius_m: 15}
  - turn: {angle_deg: 120, axis: [1, -0.5, 1], radius_m: 9}
  - climb: {to_deg: 0, ramp_m: 0}
  - straight: {length_m: 5}
)";

}  // namespace

TEST_CASE("generate_path: unit quaternions, unit speed, T is the rotated x axis") {
  const Path path = compile(kMixed3d);
  REQUIRE(path.samples.size() > 1000);
  double worst_norm = 0.0, worst_speed = 0.0, worst_tangent = 0.0;
  for (std::size_t i = 1; i + 2 < path.samples.size(); ++i) {  // the last step may be short
    const PathSample& s = path.samples[i];
    worst_norm = std::max(worst_norm, std::abs(s.q_NF.norm() - 1.0));
    // Central difference of position over the step: |dr/dl| = 1 and dr/dl = T up to O(h^2 k^2).
    const Eigen::Vector3d dr =
        (path.samples[i + 1].r_N - path.samples[i - 1].r_N) / (2.0 * path.step_m);
    worst_speed = std::max(worst_speed, std::abs(dr.norm() - 1.0));
    worst_tangent = std::max(worst_tangent, (dr - s.T()).norm());
  }
  CHECK(worst_norm < 1e-12);
  CHECK(worst_speed < 1e-6);
  CHECK(worst_tangent <
        2e-6);  // central difference: h^2/6 |T''| = 1.2e-6 here; a wrong r gives k h = 1e-3
}

TEST_CASE("generate_path: samples every step from 0 to the exact end") {
  const Path path = compile(kMixed3d, 0.05);
  for (std::size_t i = 0; i + 1 < path.samples.size(); ++i) {
    REQUIRE(path.samples[i].l_m == Approx(i * 0.05).margin(1e-9));
  }
  CHECK(path.length_m() == Approx(path.commands.back().l_end_m).margin(1e-12));
  CHECK(path.samples.back().l_m - path.samples[path.samples.size() - 2].l_m <= 0.05 + 1e-12);
}

TEST_CASE("generate_path: a commanded 90 deg turn turns 90 deg once settled") {
  for (double angle : {90.0, -90.0}) {
    const Path path = compile(fmt::format(R"(
defaults: {{radius_m: 10, omega_n_1pm: 1.0}}
commands:
  - straight: {{length_m: 5}}
  - turn: {{angle_deg: {}}}
  - straight: {{length_m: 40}}
)",
                                          angle));
    CHECK(std::abs(test::heading_rad(path.samples.back()) - angle * pi / 180.0) < 1e-6);
    CHECK(std::abs(test::climb_rad(path.samples.back())) < 1e-12);
  }
}

TEST_CASE("generate_path: a vertical 90 deg turn and a climb reach their angles") {
  const Path up = compile(R"(
commands:
  - turn: {angle_deg: 90, axis: [0, 1, 0], radius_m: 10}
  - straight: {length_m: 40}
)");
  CHECK(up.samples.back().T().z() == Approx(-1.0).margin(1e-12));  // straight up in NED
  const Path climb = compile(R"(
start: {heading_deg: 135}
commands:
  - climb: {by_deg: 12}
  - straight: {length_m: 40}
  - climb: {to_deg: -7}
  - straight: {length_m: 40}
)");
  CHECK(test::climb_rad(climb.samples.back()) == Approx(-7.0 * pi / 180.0).margin(1e-9));
  CHECK(test::heading_rad(climb.samples.back()) == Approx(135.0 * pi / 180.0).margin(1e-9));
}

TEST_CASE("generate_path: a full circle closes and the race track closes") {
  const Path circle = compile(R"(
closed: true
start: {settled: true}
defaults: {radius_m: 20}
commands:
  - turn: {angle_deg: 360}
)");
  CHECK(circle.length_m() == Approx(40.0 * pi).epsilon(1e-12));
  for (const PathSample& s : circle.samples) {
    REQUIRE(std::abs((s.r_N - Eigen::Vector3d(0, 20, 0)).norm() - 20.0) < 1e-9);
  }
  const ClosureError c = closure_error(circle);
  CHECK(c.position_m < 1e-6 * circle.length_m() / 1000.0);
  CHECK(c.direction_rad < 1e-9);

  for (const char* name :
       {"paths/race_track.yaml", "paths/figure_eight.yaml", "paths/circle.yaml"}) {
    const Path path = generate_path(load_script(test::source_path(name)));
    INFO(name);
    CHECK(path.closed);
    CHECK(closure_error(path).position_m < 1e-6 * path.length_m() / 1000.0);
    CHECK(closure_error(path).direction_rad < 1e-9);
  }
}

TEST_CASE("generate_path: curvature and its derivative are continuous at command boundaries") {
  const Path path = compile(kMixed3d);
  double max_dk = 0.0, max_ddk = 0.0;
  for (const PathSample& s : path.samples) {
    max_dk = std::max(max_dk, std::hypot(s.dk1, s.dk2));
    max_ddk = std::max(max_ddk, std::hypot(s.ddk1, s.ddk2));
  }
  // Between neighbouring samples k changes by about max|k'| h and k' by about max|k''| h (the
  // maxima between samples can be a little higher); a jump would be of the order of k itself.
  for (std::size_t i = 0; i + 1 < path.samples.size(); ++i) {
    const PathSample& a = path.samples[i];
    const PathSample& b = path.samples[i + 1];
    const double h = b.l_m - a.l_m;
    REQUIRE(std::hypot(b.k1 - a.k1, b.k2 - a.k2) <= max_dk * h * 1.1);
    REQUIRE(std::hypot(b.dk1 - a.dk1, b.dk2 - a.dk2) <= max_ddk * h * 1.1);
  }
  CHECK(path.commands.size() == 6);
}

TEST_CASE("generate_path: a straight line is exact") {
  const Path path = compile(R"(
start: {position_m: [10, -4, -30], heading_deg: 30, climb_deg: 10}
commands:
  - straight: {length_m: 1000}
)");
  const Eigen::Vector3d d(std::cos(pi / 18) * std::cos(pi / 6),
                          std::cos(pi / 18) * std::sin(pi / 6), -std::sin(pi / 18));
  for (const PathSample& s : path.samples) {
    REQUIRE((s.r_N - (Eigen::Vector3d(10, -4, -30) + s.l_m * d)).norm() < 1e-9);  // rounding only
    REQUIRE(s.k1 == 0.0);
    REQUIRE(s.k2 == 0.0);
  }
  CHECK(path.samples.size() == 100001);
}

TEST_CASE("generate_path: a settled turn is the exact circle, sample for sample (seeded)") {
  // A settled start on a turn about a random axis: the filter holds k = kmax from the first
  // sample, so the frame turns about a fixed axis by l / R and the path is a circle of radius R
  // (the generator samples it in closed form, ConstantCurvatureArc). With clothoid ramps too: a
  // path that starts inside the turn and ends with it has neither (it began on the ramp's lagging
  // steady state, k = -2 K / (ramp w) at its first sample, and missed its angle by 3 K / (ramp
  // w^2): 0.86 deg for 360 deg on 20 m with 10 m ramps).
  std::mt19937 rng(20261223);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const double heading = 360.0 * unit(rng) - 180.0, climb = 160.0 * unit(rng) - 80.0;
    const double radius = 2.0 + 200.0 * unit(rng), angle = 30.0 + 1000.0 * unit(rng);
    const double step = 0.005 + 0.5 * unit(rng);
    const Eigen::Vector3d start(100.0 * unit(rng), -50.0 * unit(rng), -30.0 * unit(rng));
    const Eigen::Vector3d axis(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5);
    const double ramp = trial % 2 ? 0.0 : 20.0 * unit(rng);
    const std::string script = fmt::format(
        "start: {{position_m: [{}, {}, {}], heading_deg: {}, climb_deg: {}, settled: true}}\n"
        "defaults: {{radius_m: {}, step_m: {}, ramp_m: {}}}\n"
        "commands:\n  - turn: {{angle_deg: {}, axis: [{}, {}, {}]}}\n",
        start.x(), start.y(), start.z(), heading, climb, radius, step, ramp, angle, axis.x(),
        axis.y(), axis.z());
    INFO(script);
    Path path;
    try {
      path = compile(script.c_str());
    } catch (const InputError&) {
      continue;  // an axis along the direction cannot be turned about
    }
    const PathSample& first = path.samples.front();
    const Eigen::Vector3d center =
        first.r_N + radius * (first.q_NF * Eigen::Vector3d(0.0, first.k1, first.k2) * radius);
    const Eigen::Vector3d rotation_axis_F(0.0, -first.k2 * radius, first.k1 * radius);
    double worst_radius = 0.0, worst_frame = 0.0;
    for (const PathSample& s : path.samples) {
      REQUIRE(std::hypot(s.k1, s.k2) == Approx(1.0 / radius).epsilon(1e-15));
      REQUIRE(s.k1 == first.k1);
      REQUIRE(s.dk1 == 0.0);
      REQUIRE(s.ddk2 == 0.0);
      REQUIRE(std::abs(s.q_NF.norm() - 1.0) < 4e-15);
      worst_radius = std::max(worst_radius, std::abs((s.r_N - center).norm() - radius) / radius);
      const Eigen::Quaterniond exact =
          first.q_NF * Eigen::Quaterniond(Eigen::AngleAxisd(s.l_m / radius, rotation_axis_F));
      worst_frame = std::max(worst_frame, exact.angularDistance(s.q_NF));
    }
    INFO("worst radius " << worst_radius << " frame " << worst_frame);
    CHECK(worst_radius < 5e-14);
    CHECK(worst_frame < 1e-13);
    CHECK(path.length_m() == Approx(angle * pi / 180.0 * radius).epsilon(1e-13));
  }
}

TEST_CASE("PlanarFrame: the quaternion RK4 step in the plane, step for step (seeded)") {
  // Where the curvature keeps one direction d, the generator integrates in the plane
  // (PlanarFrame). Against frame_rk4_step on q and eq 9's RK4 on r with the same curvature, from
  // random frames and directions, at random steps and smoothly varying random curvature.
  std::mt19937 rng(20261224);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Quaterniond q0 =
        Eigen::Quaterniond(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5)
            .normalized();
    const Eigen::Vector3d r0(100.0 * unit(rng), 100.0 * unit(rng), -50.0 * unit(rng));
    const Complex d = std::polar(1.0, 2.0 * pi * unit(rng));
    const double ds = trial % 2 ? 0.01 : 0.001 + 0.3 * unit(rng);
    const double a = 0.3 * unit(rng), b = 0.1 * unit(rng), rate = unit(rng);
    const auto kappa = [&](double l) { return a * std::sin(rate * l) + b; };
    PlanarFrame planar(q0, r0, d);
    Eigen::Quaterniond q = q0;
    Eigen::Vector3d r = r0, rounding = Eigen::Vector3d::Zero();
    double worst_q = 0.0, worst_r = 0.0, l = 0.0;
    for (int i = 0; i < 2000; ++i, l += ds) {
      const double k0 = kappa(l), km = kappa(l + 0.5 * ds), k1 = kappa(l + ds);
      Eigen::Vector3d dr = Eigen::Vector3d::Zero();
      q = frame_rk4_step(
          q, k0 * d, km * d, k1 * d, ds, [&](const Eigen::Quaterniond& qi, double weight) {
            // q o e1 o q* (eq 9), for the stages' not quite unit q
            dr += weight * Eigen::Vector3d(qi.w() * qi.w() + qi.x() * qi.x() - qi.y() * qi.y() -
                                               qi.z() * qi.z(),
                                           2.0 * (qi.x() * qi.y() + qi.w() * qi.z()),
                                           2.0 * (qi.x() * qi.z() - qi.w() * qi.y()));
          });
      const Eigen::Vector3d increment = ds / 6.0 * dr - rounding;
      const Eigen::Vector3d sum = r + increment;
      rounding = (sum - r) - increment;
      r = sum;
      planar.step(k0, km, k1, ds);
      worst_q = std::max(worst_q, planar.frame().angularDistance(q));
      worst_r = std::max(worst_r, (planar.position() - r).norm());
      REQUIRE(std::abs(planar.frame().norm() - 1.0) < 1e-15);  // (a few last bits)
    }
    INFO("step " << ds << " m, " << l << " m: frame " << worst_q << " rad, position " << worst_r
                 << " m apart");
    CHECK(worst_q < 1e-13);
    CHECK(worst_r < 1e-12 * std::max(1.0, l));
  }
}

TEST_CASE("generate_path: where a turn settles, the closed form joins the integration") {
  // A turn from a straight: RK4 steps through the filter's transient, then the settled rest of
  // the turn is sampled in closed form. Across the switch the samples stay 1 step apart, |q| = 1
  // and the curvature continuous; the turn still ends on its angle.
  const Path path = compile(R"(
defaults: {radius_m: 10, omega_n_1pm: 2}
commands:
  - straight: {length_m: 5}
  - turn: {angle_deg: 300}
  - straight: {length_m: 40}
)");
  std::size_t settled = 0;
  for (std::size_t i = 1; i + 1 < path.samples.size(); ++i) {
    const PathSample& a = path.samples[i - 1];
    const PathSample& b = path.samples[i];
    INFO("|q| - 1 = " << b.q_NF.norm() - 1.0);
    REQUIRE(std::abs(b.q_NF.norm() - 1.0) < 4e-15);  // (a few last bits)
    // A step's chord is shorter than the step by about h^3 k^2 / 24.
    const double h = path.step_m, k = std::max(a.curvature(), b.curvature());
    const double shortfall = h - (b.r_N - a.r_N).norm();
    INFO("at l = " << b.l_m << " the chord is shorter than the step by " << shortfall);
    REQUIRE(shortfall > -1e-13);
    REQUIRE(shortfall < 1.001 * h * h * h * k * k / 24.0 + 1e-13);
    REQUIRE(std::hypot(b.k1 - a.k1, b.k2 - a.k2) < 1e-3);
    if (b.command == 1 && b.dk1 == 0.0 && b.dk2 == 0.0) ++settled;
  }
  CHECK(settled > 1000);  // most of the 52 m turn
  CHECK(test::heading_rad(path.samples.back()) == Approx(-60.0 * pi / 180.0).margin(1e-12));
}

TEST_CASE("generate_path: a settled start on a ramped turn begins on its hold (seeded)") {
  // Followed by a straight: the path starts at k = K (it started on the ramp in's lagging steady
  // state, turning the other way: k = -2 K / (ramp w)), ramps out once, and ends, once settled,
  // at the start's heading turned by the angle.
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 24; ++trial) {
    const double radius = 2.0 + 198.0 * unit(rng), omega = 0.3 + 4.7 * unit(rng);
    const double angle = (trial % 2 ? 1.0 : -1.0) * (20.0 + 340.0 * unit(rng));
    const double ramp =
        20.0 * unit(rng) * std::min(1.0, std::abs(angle) * pi / 180.0 * radius / 40.0);
    const std::string script = fmt::format(
        "start: {{heading_deg: 30, settled: true}}\n"
        "commands:\n"
        "  - turn: {{angle_deg: {}, radius_m: {}, ramp_m: {}, omega_n_1pm: {}}}\n"
        "  - straight: {{length_m: {}}}\n",
        angle, radius, ramp, omega, 40.0 / omega + 10.0);
    INFO(script);
    Path path;
    try {
      path = compile(script.c_str());
    } catch (const InputError& e) {
      // (a turn whose held start carries more than its angle past its end: refused, said why)
      CHECK_THAT(e.what(), Catch::Contains("carries"));
      continue;
    }
    const PathSample& first = path.samples.front();
    CHECK(std::hypot(first.k1, first.k2) == Approx(1.0 / radius).epsilon(1e-12));
    CHECK(first.dk1 == 0.0);
    const double turned = test::heading_rad(path.samples.back()) - 30.0 * pi / 180.0;
    CHECK(std::remainder(turned - angle * pi / 180.0, 2.0 * pi) == Approx(0.0).margin(1e-9));
  }
}

TEST_CASE("generate_path: a settled closed lap's first turn ramps out only where more follow") {
  // The resolution cache (pathc -i, the solver, the fit) told the two apart by the start alone:
  // a closed lap of one settled turn (no ramp out) and the same turn with a straight after it.
  const std::string one =
      "closed: true\nstart: {settled: true}\ncommands:\n"
      "  - turn: {angle_deg: 180, radius_m: 20, ramp_m: 8}\n";
  const std::string two = one + "  - straight: {length_m: 10}\n";
  ResolveCache cache;
  GenerateOptions cached;
  cached.cache = &cache;
  const Path first = generate_path(parse_script(one, "one.yaml"), cached);
  const Path again = generate_path(parse_script(two, "two.yaml"), cached);
  const Path cold = generate_path(parse_script(two, "two.yaml"));
  REQUIRE(again.samples.size() == cold.samples.size());
  for (std::size_t i = 0; i < cold.samples.size(); ++i) {
    REQUIRE(again.samples[i].r_N == cold.samples[i].r_N);
  }
  // The lone turn holds K to its end; the one followed by a straight ramps out to 0 before it.
  CHECK(std::hypot(first.samples.back().k1, first.samples.back().k2) == Approx(0.05));
  CHECK(cold.commands[0].l_end_m == Approx(pi * 20.0 + 4.0).epsilon(1e-9));
}

TEST_CASE("generate_path: a settled helix keeps its climb angle and cylinder") {
  const Path path = compile(R"(
start: {heading_deg: 90, climb_deg: 10, settled: true}
commands:
  - helix: {angle_deg: 720, cylinder_radius_m: 20}
)");
  const double climb = 10.0 * pi / 180.0;
  const Eigen::Vector3d axis_point(-20.0, 0.0, 0.0);  // right of east is south
  for (const PathSample& s : path.samples) {
    REQUIRE(test::climb_rad(s) == Approx(climb).margin(1e-10));
    REQUIRE(std::hypot(s.r_N.x() - axis_point.x(), s.r_N.y() - axis_point.y()) ==
            Approx(20.0).margin(1e-8));
    REQUIRE(s.curvature() == Approx(std::pow(std::cos(climb), 2) / 20.0).epsilon(1e-12));
  }
  // Two turns: back above the start, 2 * 2 pi * 20 * tan(10 deg) higher.
  const Eigen::Vector3d end = path.samples.back().r_N;
  CHECK(std::hypot(end.x(), end.y()) < 1e-8);
  CHECK(-end.z() == Approx(4.0 * pi * 20.0 * std::tan(climb)).epsilon(1e-10));
}

TEST_CASE("generate_path: the integrator converges at fourth order") {
  // End position against a fine reference; halving the step divides the error by about 16. On
  // a slow 3D path (omega_n 0.25 1/m, radii of 20 m and more), where steps up to 0.16 m are not
  // split into substeps.
  const char* slow = R"(
start: {position_m: [1, 2, -3], heading_deg: 20, climb_deg: 5}
defaults: {radius_m: 25, omega_n_1pm: 0.25, ramp_m: 3}
commands:
  - straight: {length_m: 10}
  - turn: {angle_deg: 70, axis: [0.3, 1, 0.2]}
  - turn: {angle_deg: 120, axis: [1, -0.5, 1], radius_m: 20}
  - climb: {to_deg: 0, ramp_m: 0}
  - straight: {length_m: 5}
)";
  const Eigen::Vector3d reference = compile(slow, 0.005).samples.back().r_N;
  double previous = 0.0;
  for (double step : {0.16, 0.08, 0.04}) {
    const double error = (compile(slow, step).samples.back().r_N - reference).norm();
    INFO("step " << step << " error " << error);
    if (previous > 0.0) {
      const double order = std::log2(previous / error);
      CHECK(order > 3.7);
      CHECK(order < 4.3);
    }
    previous = error;
  }
  // At the default step the error of the 3D test path is far below 1e-9 m per km.
  const Path fine = compile(kMixed3d, 0.01);
  const double error =
      (fine.samples.back().r_N - compile(kMixed3d, 0.002).samples.back().r_N).norm();
  CHECK(error < 1e-9 * fine.length_m() / 1000.0);
}

TEST_CASE("generate_path: a coarse sample grid samples the same path") {
  // Steps longer than 0.04 of the path's length scales are split (kGridStepPerScale), so the
  // samples of a coarse grid lie on the fine grid's path, and the race track still closes.
  const Script script = load_script(test::source_path("paths/race_track.yaml"));
  const Path fine = generate_path(script);
  for (const double step : {0.5, 2.0, 7.0}) {
    GenerateOptions coarse_grid;
    coarse_grid.step_m = step;
    const Path coarse = generate_path(script, coarse_grid);
    INFO("step " << step << " m");
    const auto every = static_cast<std::size_t>(std::lround(step / fine.step_m));
    double worst_r = 0.0, worst_q = 0.0;
    for (std::size_t i = 0; i + 1 < coarse.samples.size(); ++i) {
      const PathSample& a = coarse.samples[i];
      const PathSample& b = fine.samples[i * every];
      REQUIRE(a.l_m == Approx(b.l_m).margin(1e-9));
      worst_r = std::max(worst_r, (a.r_N - b.r_N).norm());
      worst_q = std::max(worst_q, a.q_NF.angularDistance(b.q_NF));
    }
    INFO("positions " << worst_r << " m, frames " << worst_q << " rad apart");
    // (RK4 at 0.04 of the length scale against 0.01 on the fine grid: 3.6e-9 m, 1.2e-10 rad;
    // without substeps the 2 m grid's race track missed its start by 2 cm.)
    CHECK(worst_r < 1e-8);
    CHECK(worst_q < 1e-9);
    CHECK(closure_error(coarse).position_m < 1e-8);
  }
}

TEST_CASE("Path::at interpolates the samples to high order") {
  const Path coarse = compile(kMixed3d, 0.05);
  const Path fine = compile(kMixed3d, 0.01);
  for (std::size_t i = 3; i < fine.samples.size(); i += 37) {
    const PathSample& truth = fine.samples[i];
    const PathSample guess = coarse.at(truth.l_m);
    REQUIRE((guess.r_N - truth.r_N).norm() < 1e-7);
    REQUIRE(guess.q_NF.angularDistance(truth.q_NF) < 1e-7);
    REQUIRE(std::hypot(guess.k1 - truth.k1, guess.k2 - truth.k2) < 1e-5);
  }
  CHECK(coarse.at(-1.0).l_m == 0.0);
  CHECK(coarse.at(1e9).l_m == coarse.length_m());
}

TEST_CASE("Path::at rotates by the curvature integral: its series against the exact rotation") {
  // Path::at turns the nearest sample's frame by the rotation vector (0, -turn2, turn1), whose
  // quaternion it takes from a series below 1e-2 rad. Against AngleAxis (sine, cosine) at seeded
  // random places, at steps from 1 mm to 2 m, where the rotations span both sides of 1e-2 rad.
  std::mt19937 rng(1223);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const double step : {0.001, 0.01, 0.1, 0.5, 2.0}) {
    const Path path = compile(kMixed3d, step);
    for (int trial = 0; trial < 4000; ++trial) {
      const double l = unit(rng) * path.length_m();
      const PathSample got = path.at(l);
      std::size_t i = static_cast<std::size_t>(std::lround(l / step));
      i = std::min(i, path.samples.size() - 1);
      if (i + 1 < path.samples.size() &&
          std::abs(path.samples[i + 1].l_m - l) < std::abs(path.samples[i].l_m - l)) {
        ++i;
      }
      const PathSample& p = path.samples[i];
      const double s = l - p.l_m;
      const double turn1 = p.k1 * s + p.dk1 * s * s / 2.0 + p.ddk1 * s * s * s / 6.0;
      const double turn2 = p.k2 * s + p.dk2 * s * s / 2.0 + p.ddk2 * s * s * s / 6.0;
      const Eigen::Vector3d rotation(0.0, -turn2, turn1);
      Eigen::Quaterniond exact = p.q_NF;
      if (rotation.norm() > 0.0) {
        exact = p.q_NF *
                Eigen::Quaterniond(Eigen::AngleAxisd(rotation.norm(), rotation / rotation.norm()));
      }
      INFO("step " << step << " l " << l << " rotation " << rotation.norm() << " rad, |q| - 1 = "
                   << got.q_NF.norm() - 1.0 << ", the sample's " << p.q_NF.norm() - 1.0);
      REQUIRE(got.q_NF.angularDistance(exact) < 2e-15);
      REQUIRE(std::abs(got.q_NF.norm() - 1.0) < 1e-15);
    }
  }
}

TEST_CASE("generate_path: every example in paths/ compiles") {
  for (const char* name :
       {"paths/race_track.yaml", "paths/figure_eight.yaml", "paths/vertical_loop.yaml",
        "paths/helix.yaml", "paths/circle.yaml", "paths/mixed_3d.yaml"}) {
    INFO(name);
    const Path path = generate_path(load_script(test::source_path(name)));
    CHECK(path.samples.size() > 100);
  }
}

TEST_CASE("generate_path: the same script gives bit-identical samples") {
  const Path a = compile(kMixed3d);
  const Path b = compile(kMixed3d);
  REQUIRE(a.samples.size() == b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    REQUIRE(a.samples[i].r_N == b.samples[i].r_N);
    REQUIRE(a.samples[i].q_NF.coeffs() == b.samples[i].q_NF.coeffs());
  }
}

TEST_CASE("generate_path: a turn with its own omega_n still turns by its angle") {
  // The straight after the turn keeps the turn's filter frequency, so the exit transient ends
  // with the area (the heading change) the turn asked for.
  const Path path = compile(R"(
defaults: {radius_m: 10, omega_n_1pm: 1.0}
commands:
  - straight: {length_m: 10}
  - turn: {angle_deg: 180, omega_n_1pm: 3.0}
  - straight: {length_m: 40}
  - turn: {angle_deg: -90, omega_n_1pm: 0.6}
  - straight: {length_m: 60}
)");
  CHECK(std::abs(test::heading_rad(path.samples.back()) - pi / 2.0) < 1e-6);
  CHECK(path.commands[2].omega_n_1pm == 3.0);
  CHECK(path.commands[4].omega_n_1pm == 0.6);
}

TEST_CASE("generate_path_streamed: the held path's samples, in chunks of any size") {
  for (const std::string& script_text :
       {std::string(kMixed3d), read_text_file(test::source_path("paths/race_track.yaml")),
        read_text_file(test::source_path("paths/flip_loop.yaml"))}) {
    const Script script = parse_script(script_text, "streamed.yaml");
    const Path held = generate_path(script);
    for (const std::size_t chunk : {std::size_t{1}, std::size_t{7}, std::size_t{16384},
                                    held.samples.size(), held.samples.size() + 5}) {
      INFO(script.name << ", chunks of " << chunk);
      PathSamples streamed;
      std::size_t largest = 0;
      PathSummarizer summarizer;
      const std::vector<CommandSpan> commands = generate_path_streamed(
          script, {},
          [&](std::span<const PathSample> samples) {
            largest = std::max(largest, samples.size());
            summarizer.add(samples);
            streamed.insert(streamed.end(), samples.begin(), samples.end());
          },
          chunk);
      CHECK(largest <= chunk);
      REQUIRE(streamed.size() == held.samples.size());
      for (std::size_t i = 0; i < streamed.size(); ++i) {
        REQUIRE(streamed[i].l_m == held.samples[i].l_m);
        REQUIRE(streamed[i].r_N == held.samples[i].r_N);
        REQUIRE(streamed[i].q_NF.coeffs() == held.samples[i].q_NF.coeffs());
        REQUIRE(streamed[i].ddk2 == held.samples[i].ddk2);
        REQUIRE(streamed[i].command == held.samples[i].command);
      }
      REQUIRE(commands.size() == held.commands.size());
      CHECK(commands.back().l_end_m == held.commands.back().l_end_m);
      // The summary of the chunks is the held path's.
      const PathSummary a = summarizer.summary(commands.size(), script.closed);
      const PathSummary b = summarize(held);
      CHECK(format_summary(a, "p") == format_summary(b, "p"));
      CHECK(a.samples == b.samples);
      CHECK(a.max_curvature_rate_1pm2 == b.max_curvature_rate_1pm2);
      CHECK(a.closure.position_m == b.closure.position_m);
    }
  }
}

namespace {

// A script's held path, its summary and where its end settles (as pathc prints it).
PathSummary settled_summary(const Script& script) {
  PathCheckpoints checkpoints;
  GenerateOptions options;
  options.checkpoints = &checkpoints;
  const Path path = generate_path(script, options);
  PathSummary summary = summarize(path);
  REQUIRE(checkpoints.at_end);
  add_settled_end(summary, *checkpoints.at_end, path.commands.back().omega_n_1pm);
  return summary;
}

// The difference of two headings, wrapped into [-180, 180) [deg].
double heading_difference_deg(double a, double b) {
  return std::remainder(a - b, 360.0);
}

}  // namespace

TEST_CASE("PathSummary: a path that ends still turning says where it settles (seeded)") {
  // Random level turns (and sometimes a climb) with their own radius, omega_n and ramp, the last
  // command still turning at the end. Oracles: the commanded turns' sum, and the same script with
  // a long straight appended, whose end points where the settled direction says (its transients
  // decay below 1e-17 rad there).
  std::mt19937 rng(20261223);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto between = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  int still_turning = 0;
  for (int trial = 0; trial < 25; ++trial) {
    const double start_deg = between(-180.0, 180.0);
    std::string text = fmt::format("start: {{heading_deg: {}}}\ncommands:\n", start_deg);
    double turned_deg = 0.0;
    const int turns = 1 + static_cast<int>(unit(rng) * 3.0);
    for (int i = 0; i < turns; ++i) {
      const double angle = (unit(rng) < 0.5 ? -1.0 : 1.0) * between(10.0, 170.0);
      turned_deg += angle;
      text +=
          fmt::format("  - turn: {{angle_deg: {}, radius_m: {}, omega_n_1pm: {}, ramp_m: {}}}\n",
                      angle, between(5.0, 50.0), between(0.5, 4.0), between(0.0, 5.0));
    }
    const bool climb = unit(rng) < 0.3;
    const double climb_deg = climb ? between(-30.0, 30.0) : 0.0;
    if (climb) {
      text += fmt::format("  - climb: {{by_deg: {}, radius_m: {}, omega_n_1pm: {}}}\n", climb_deg,
                          between(10.0, 40.0), between(0.5, 4.0));
    }
    INFO(text);
    const PathSummary summary = settled_summary(parse_script(text, "settles.yaml"));
    REQUIRE(summary.settled_heading_deg);
    REQUIRE(summary.settled_climb_deg);
    CHECK(std::abs(heading_difference_deg(*summary.settled_heading_deg, start_deg + turned_deg)) <
          1e-7);
    CHECK(std::abs(*summary.settled_climb_deg - climb_deg) < 1e-7);
    const Path extended = compile(text + "  - straight: {length_m: 150}\n");
    const Eigen::Vector3d T = extended.samples.back().T();
    CHECK(std::abs(heading_difference_deg(*summary.settled_heading_deg,
                                          std::atan2(T.y(), T.x()) * 180.0 / pi)) < 1e-8);
    CHECK(std::abs(*summary.settled_climb_deg - std::asin(-T.z()) * 180.0 / pi) < 1e-8);
    // The line appears where the direction still turns by what shows at six places of a degree:
    // the angle from the script's end (the extended path's sample there) to the extended end.
    const Eigen::Vector3d T_end = extended.at(compile(text).length_m()).T();
    const double still_deg = std::atan2(T_end.cross(T).norm(), T_end.dot(T)) * 180.0 / pi;
    const bool says = format_summary(summary, "p").find("still turning") != std::string::npos;
    if (still_deg > 1e-6) CHECK(says);
    if (still_deg < 1e-7) CHECK_FALSE(says);
    still_turning += says;
  }
  CHECK(still_turning >= 20);  // (a turn's lag is degrees: nearly every trial ends turning)
}

TEST_CASE("PathSummary: no settled line where the path has settled, or goes on into its start") {
  // Settled: a straight after the turn long enough for the lag to die out.
  const PathSummary settled = settled_summary(parse_script(R"(
commands:
  - turn: {angle_deg: 90, radius_m: 15}
  - straight: {length_m: 60}
)",
                                                           "settled.yaml"));
  CHECK(std::abs(*settled.settled_heading_deg - 90.0) < 1e-9);
  CHECK_FALSE(settled_end_text(settled, 6));
  CHECK(format_summary(settled, "p").find("still turning") == std::string::npos);
  // Closed: the race track's end runs on into its start; there is nothing to settle to.
  const PathSummary closed =
      settled_summary(load_script(test::source_path("paths/race_track.yaml")));
  CHECK_FALSE(closed.settled_heading_deg);
  CHECK(format_summary(closed, "p").find("still turning") == std::string::npos);
  // A lone turn: the end lags by degrees, and the line says where it settles.
  const PathSummary lone = settled_summary(parse_script(R"(
commands:
  - turn: {angle_deg: 90, radius_m: 15}
)",
                                                        "lone.yaml"));
  CHECK(lone.end_heading_deg < 85.0);
  CHECK(format_summary(lone, "p").find(
            "still turning at the end (the curvature filter's lag): settles at heading "
            "90.000000 deg, climb 0.000000 deg") != std::string::npos);
  // Settled pointing straight up: the heading there is rounding noise, and no line follows.
  const PathSummary up = settled_summary(parse_script(R"(
start: {heading_deg: 37}
commands:
  - turn: {angle_deg: 90, axis: [-0.6018150231520483, 0.7986355100472928, 0], radius_m: 10}
  - straight: {length_m: 30}
)",
                                                      "up.yaml"));
  CHECK(std::abs(up.end_climb_deg - 90.0) < 1e-6);
  CHECK(up.turn_to_settle_deg < 1e-9);
  CHECK(format_summary(up, "p").find("still turning") == std::string::npos);
}

namespace {

// The script of yaml is built at a sample limit of its own samples, and refused at one less.
void check_limit_is_exact(const std::string& yaml) {
  const Script script = parse_script(yaml, "limit.yaml");
  const std::size_t samples = generate_path(script).samples.size();
  GenerateOptions options;
  options.max_samples = samples;
  INFO(yaml << samples << " samples");
  CHECK(generate_path(script, options).samples.size() == samples);
  options.max_samples = samples - 1;
  CHECK_THROWS_AS(generate_path(script, options), InputError);
}

}  // namespace

TEST_CASE("generate_path: max_samples refuses more samples than the limit, not as many", "[path]") {
  // The count is exact: the grid points before the end and the end itself (a 1 m straight at
  // 1 cm has 101 samples, and a limit of 101 used to refuse it as "at least 102").
  std::mt19937 rng(1224);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double step = trial % 4 == 0 ? 0.01 : 0.001 + 0.2 * unit(rng);
    const std::string yaml = fmt::format(
        "defaults: {{step_m: {}}}\ncommands:\n  - straight: {{length_m: {}}}\n"
        "  - turn: {{angle_deg: {}, radius_m: {}}}\n  - straight: {{length_m: {}}}\n",
        step, trial % 5 == 0 ? 1.0 : 0.5 + 20.0 * unit(rng), 10.0 + 170.0 * unit(rng),
        5.0 + 30.0 * unit(rng), trial % 7 == 0 ? 2.0 : 1.0 + 10.0 * unit(rng));
    check_limit_is_exact(yaml);
  }
}

TEST_CASE("generate_path: a helix far beyond the sample limit is refused before it is built",
          "[path]") {
  // A helix's length is its angle times its cylinder's radius over the sine of its direction's
  // angle to the axis, known only where it starts: a climb of 89.9999 deg into a helix of 720
  // deg on 5 m is 3.6e7 m (3.6e9 samples), which was integrated for minutes before the limit
  // refused it. Seeded helices at the exact limit are still built, one sample less refused.
  std::mt19937 rng(2512);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const std::string yaml = fmt::format(
        "commands:\n  - straight: {{length_m: 2}}\n  - climb: {{by_deg: {}}}\n"
        "  - helix: {{angle_deg: {}, cylinder_radius_m: {}}}\n",
        -60.0 + 120.0 * unit(rng), 90.0 + 630.0 * unit(rng), 3.0 + 20.0 * unit(rng));
    check_limit_is_exact(yaml);
  }
  const Script steep = parse_script(
      "commands:\n  - climb: {by_deg: 89.9999}\n  - helix: {angle_deg: 720, cylinder_radius_m: "
      "5}\n",
      "steep.yaml");
  CHECK_THROWS_WITH(generate_path(steep),
                    Catch::StartsWith("steep.yaml:3:5: the helix of 720 deg on its cylinder of 5 "
                                      "m would be 3.6e+07 m long") &&
                        Catch::Contains("more than the 5e+05 m the sample limit leaves"));
}
