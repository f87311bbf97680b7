// fit_curvature: fitted limits agree with a brute-force bisection over the sampled check, and the
// fitted path flown at the target speed keeps the margin.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>

#include <fmt/format.h>

#include "qpath/feasibility/curvature_fit.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/io/yaml/vehicle_yaml.hpp"
#include "qpath/path/path_generator.hpp"

namespace {

qpath::Script script_file(const std::string& relative) {
  return qpath::load_script(std::string(QPATH_SOURCE_DIR) + "/" + relative);
}

qpath::Vehicle vehicle_file(const std::string& relative) {
  return qpath::load_vehicle(std::string(QPATH_SOURCE_DIR) + "/" + relative);
}

// The fit of a script file for a vehicle file at a speed, with no margin.
qpath::FitReport fit_file(const std::string& script, const std::string& vehicle, double speed) {
  qpath::FitOptions o;
  o.speed_mps = speed;
  return qpath::fit_curvature(script_file(script), vehicle_file(vehicle), o);
}

// Smallest margin of the whole path with command i's kmax (and omega_n) set.
double path_margin(qpath::Script s, std::size_t i, double kmax, double omega,
                   const qpath::Vehicle& v, double speed) {
  s.commands[i].overrides.kmax_1pm = kmax;
  s.commands[i].overrides.omega_n_1pm = omega;
  const qpath::Path path = qpath::generate_path(s);
  return qpath::check_constant_speed(path, v, speed, {0.0, false}).worst_margin;
}

// Largest x in [lo, hi] with f(x) >= margin, by bisection.
template <class F>
double bisect_largest(F f, double lo, double hi, double margin) {
  REQUIRE(f(lo) >= margin);
  REQUIRE(f(hi) < margin);
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) >= margin ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

TEST_CASE("fit_curvature: race track, hummingbird at 8 m/s, omega_n given", "[fit]") {
  qpath::Script script = script_file("paths/race_track.yaml");
  for (auto& c : script.commands) {  // fixed on the turns (straights keep it): only kmax is fitted
    if (std::holds_alternative<qpath::Turn>(c.kind)) c.overrides.omega_n_1pm = 1.0;
  }
  const qpath::Vehicle v = vehicle_file("share/vehicles/hummingbird.yaml");
  qpath::FitOptions o;
  o.speed_mps = 8.0;
  o.margin = 0.1;
  const qpath::FitReport r = qpath::fit_curvature(script, v, o);
  INFO(qpath::format_fit_report(r));
  CHECK(r.feasible);
  CHECK(r.worst_margin >= 0.1);
  CHECK(r.worst_margin < 0.1 + 1e-3);  // as large as the margin allows
  CHECK(r.solver.usable);
  REQUIRE(r.commands.size() == 5);
  for (const std::size_t i : {1, 3}) {
    const auto& f = r.commands[i];
    CHECK(f.kmax_fitted);
    CHECK_FALSE(f.omega_fitted);
    CHECK(f.omega_n_1pm == 1.0);
    // Brute force: bisect kmax of this turn over the sampled check of the whole path.
    const double brute =
        bisect_largest([&](double k) { return path_margin(r.script, i, k, 1.0, v, 8.0); },
                       0.5 * f.kmax_1pm, 2.0 * f.kmax_1pm, 0.1);
    CHECK(std::abs(f.kmax_1pm - brute) <= 0.005 * brute);
  }
  // Settled level turn, closed form: (c_d V)^2 + (k V^2)^2 + g^2 = (0.9 a_z)^2.
  const double V = 8.0;
  const double k_closed =
      std::sqrt(std::pow(0.9 * 22.0, 2) - std::pow(2.0 * V, 2) - std::pow(v.gravity_mps2, 2)) /
      (V * V);
  CHECK(r.commands[1].kmax_1pm == Approx(k_closed).epsilon(2e-3));
  // The straights are not fitted (keeping the path closed may move their lengths by rounding
  // errors of the turns' fitted values: the closure tolerance is 1e-10 m).
  CHECK_FALSE(r.commands[0].kmax_fitted);
  CHECK(std::get<qpath::Straight>(r.script.commands[0].kind).length_m == Approx(30.0).margin(1e-8));
}

TEST_CASE("fit_curvature: fitted path at the target speed keeps the margin, omega_n fitted",
          "[fit]") {
  const qpath::Script script = script_file("paths/race_track.yaml");
  const qpath::Vehicle v = vehicle_file("share/vehicles/racer.yaml");
  for (const double margin : {0.1, 0.2}) {
    qpath::FitOptions o;
    o.speed_mps = 12.0;
    o.margin = margin;
    const qpath::FitReport r = qpath::fit_curvature(script, v, o);
    INFO(qpath::format_fit_report(r) << r.solver.brief_report);
    CHECK(r.feasible);
    // Ceres finds every root (it starts at the bracket's infeasible end; from the feasible end,
    // on the settled thrust's plateau, it had found no slope and bisection did the work).
    CHECK(r.solver.fallbacks == 0);
    // Independent check of the fitted script, through YAML.
    const qpath::Script back = qpath::parse_script(qpath::format_script(r.script), "fitted.yaml");
    const qpath::Path path = qpath::generate_path(back);
    const auto check = qpath::check_constant_speed(path, v, 12.0, {margin, false});
    CHECK(check.feasible);
    CHECK(check.worst_margin >= margin);
    CHECK(check.worst_margin < margin + 1e-3);
    // omega_n was free (the script sets it in defaults only) and is fitted: it is the largest
    // the kmax allows, so 1 % more breaks the margin.
    const auto& turn = r.commands[1];
    CHECK(turn.omega_fitted);
    REQUIRE(back.commands[1].overrides.omega_n_1pm);
    if (turn.omega_n_1pm < o.omega_n_max_1pm) {
      CHECK(path_margin(back, 1, turn.kmax_1pm, 1.01 * turn.omega_n_1pm, v, 12.0) < margin);
    }
    CHECK(path_margin(back, 1, 1.01 * turn.kmax_1pm, turn.omega_n_1pm, v, 12.0) < margin);
  }
}

TEST_CASE("fit_curvature: Ceres finds omega_n past the settled thrust's plateau", "[fit]") {
  // The race track at 8 m/s for the hummingbird: at the fitted kmax the settled turn's thrust
  // sits just inside its limit for every omega_n up to where the tilt rate takes over, so the
  // margin is flat on the feasible side of omega_n's bracket. Started there, Ceres found no slope
  // and every solve fell back to bisection (36 paths each); from the infeasible end it converges.
  const qpath::FitReport r =
      fit_file("paths/race_track.yaml", "share/vehicles/hummingbird.yaml", 8.0);
  INFO(qpath::format_fit_report(r) << r.solver.brief_report);
  CHECK(r.feasible);
  CHECK(r.commands[1].omega_fitted);
  CHECK(r.solver.fallbacks == 0);
  CHECK(r.worst_margin >= 0.0);
  CHECK(r.worst_margin < 1e-4);
}

TEST_CASE("fit_curvature: a Newton step onto the plateau beyond the root needs no bisection",
          "[fit]") {
  // The figure eight at 8 m/s for the racer, no margin: omega_n's first Newton step from the
  // bracket's infeasible end lands on the settled thrust's plateau, 8e-5 above the required
  // margin. A secant from there, through the infeasible start, promises a root just beside it
  // that is not there; Ceres shrank its steps towards it and the fallback did the work. Across
  // the root the derivative is a forward difference.
  const qpath::FitReport r = fit_file("paths/figure_eight.yaml", "share/vehicles/racer.yaml", 8.0);
  INFO(qpath::format_fit_report(r) << r.solver.brief_report);
  CHECK(r.solver.fallbacks == 0);
  CHECK(r.solver.usable);
}

TEST_CASE("fit_curvature: a solve that stops on a plateau is finished at the largest root",
          "[fit]") {
  // Race track, hummingbird, 8 m/s, 10 % margin: the settled thrust's plateau sits 9e-6 above
  // the fit's target (the margin plus 1e-5), and Ceres' first step for omega_n lands on it. The
  // fallback (the Illinois method on the bracket) must still give the largest omega_n that keeps
  // the target, as brute-force bisection over the turn's and the next straight's samples does.
  qpath::Script script = script_file("paths/race_track.yaml");
  script.closed = false;  // not closed again after the fit: the script keeps the fitted values
  const qpath::Vehicle v = vehicle_file("share/vehicles/hummingbird.yaml");
  qpath::FitOptions o;
  o.speed_mps = 8.0;
  o.margin = 0.1;
  const qpath::FitReport r = qpath::fit_curvature(script, v, o);
  INFO(qpath::format_fit_report(r) << r.solver.brief_report);
  CHECK(r.feasible);
  REQUIRE(r.solver.fallbacks >= 1);  // the case is here for its fallback
  const qpath::CommandFit& turn = r.commands[1];
  const auto margin_near_turn = [&](double omega) {
    qpath::Script s = r.script;
    s.commands[1].overrides.omega_n_1pm = omega;
    const qpath::Path path = qpath::generate_path(s);
    double worst = INFINITY;
    for (const qpath::Requirement& q : qpath::check_constant_speed(path, v, 8.0, {}).samples) {
      if (q.command == 1 || q.command == 2) worst = std::min(worst, q.worst_margin());
    }
    return worst;
  };
  const double brute = bisect_largest(margin_near_turn, 0.99 * turn.omega_n_1pm,
                                      1.01 * turn.omega_n_1pm, o.margin + 1e-5);
  CHECK(std::abs(turn.omega_n_1pm - brute) <= 1e-9 * brute);
}

TEST_CASE("fit_curvature: a command binds where its smallest margin is first reached", "[fit]") {
  // Where the margin is flat to rounding (a settled straight or turn), the report names the
  // plateau's start: the first sample within 1e-12 of the command's smallest margin, not a
  // rounding error's pick (the circle's used to be l = 14 m of a plateau from 0).
  const qpath::Vehicle v = vehicle_file("share/vehicles/hummingbird.yaml");
  // The race track's first straight and the circle's turn start settled: plateaus from l = 0.
  for (const std::string file : {"paths/race_track.yaml", "paths/circle.yaml"}) {
    const qpath::FitReport r = fit_file(file, "share/vehicles/hummingbird.yaml", 8.0);
    INFO(qpath::format_fit_report(r));
    const qpath::Path path = qpath::generate_path(r.script);
    const qpath::CheckReport check = qpath::check_constant_speed(path, v, 8.0, {0.0, true});
    for (const qpath::CommandFit& f : r.commands) {
      double smallest = INFINITY, first_l = NAN, last_l = NAN;
      for (const qpath::Requirement& q : check.samples) {
        if (q.command == f.command) smallest = std::min(smallest, q.worst_margin());
      }
      for (const qpath::Requirement& q : check.samples) {
        if (q.command != f.command || q.worst_margin() > smallest + 1e-12) continue;
        if (std::isnan(first_l)) first_l = q.l_m;
        last_l = q.l_m;
      }
      INFO(file << " command " << f.command << ": within 1e-12 from " << first_l << " to " << last_l
                << " m");
      CHECK(f.worst_margin == Approx(smallest).margin(1e-9));
      CHECK(f.binding_l_m == Approx(first_l).margin(1e-9));
      if (f.command == 0) {
        CHECK(first_l == 0.0);
        CHECK(last_l - first_l > 10.0);
      }
    }
  }
}

TEST_CASE("fit_curvature: commands that start between samples keep the margin (seeded)", "[fit]") {
  // A fitted climb or turn is solved on a window of the path; the window must be sampled where
  // the path is, or the sampled largest tilt rate (at a kink of the desired curvature) moves by
  // tenths of a percent. Straights of random lengths put every command at a random grid phase.
  std::mt19937 random(1215);
  std::uniform_real_distribution<double> length(5.0, 30.0), climb(5.0, 20.0), turn(30.0, 150.0),
      speed(5.0, 10.0);
  const qpath::Vehicle v = vehicle_file("share/vehicles/hummingbird.yaml");
  for (int trial = 0; trial < 6; ++trial) {
    const double up = climb(random);
    const std::string yaml = fmt::format(
        "commands:\n"
        "  - straight: {{length_m: {}}}\n"
        "  - climb: {{by_deg: {}}}\n"
        "  - straight: {{length_m: {}}}\n"
        "  - climb: {{to_deg: 0}}\n"
        "  - straight: {{length_m: {}}}\n"
        "  - turn: {{angle_deg: {}}}\n"
        "  - straight: {{length_m: {}}}\n"
        "  - climb: {{by_deg: {}}}\n"
        "  - straight: {{length_m: 20}}\n",
        length(random), up, length(random), length(random), turn(random), length(random),
        -climb(random));
    qpath::FitOptions o;
    o.speed_mps = speed(random);
    const qpath::FitReport r = qpath::fit_curvature(qpath::parse_script(yaml, "random.yaml"), v, o);
    INFO("trial " << trial << "\n" << yaml << qpath::format_fit_report(r));
    CHECK(r.feasible);
    CHECK(r.solver.fallbacks == 0);
    const auto check =
        qpath::check_constant_speed(qpath::generate_path(r.script), v, o.speed_mps, {0.0, false});
    CHECK(check.worst_margin >= 0.0);
    CHECK(check.worst_margin < 1e-3);  // and the limits are used: it binds somewhere
  }
}

TEST_CASE("fit_curvature: a transient through several commands is in the window (seeded)",
          "[fit]") {
  // Each command is fitted on a window of the path from its checkpoint. A tilted turn's
  // transient still runs through the short straight and the turns after it; a window started
  // from rest two commands back (as it once was) started climbing where the path no longer
  // climbs, and the fit took a kmax 0.2 % beyond the thrust limit (or left tenths of a percent
  // unused). Fitted limits against the whole path: the margin holds, and 1 % more kmax on a
  // command not at a bound breaks it.
  std::mt19937 random(20261224);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const qpath::Vehicle v = vehicle_file("share/vehicles/racer.yaml");
  for (int trial = 0; trial < 6; ++trial) {
    const std::string yaml = fmt::format(
        "defaults: {{step_m: 0.01}}\n"
        "commands:\n"
        "  - straight: {{length_m: 8}}\n"
        "  - turn: {{angle_deg: -180, axis: [{:.3f}, {:.3f}, 1], radius_m: 38}}\n"
        "  - straight: {{length_m: {:.3f}}}\n"
        "  - turn: {{angle_deg: {:.3f}, radius_m: 13, omega_n_1pm: {:.3f}, ramp_m: 1.4}}\n"
        "  - turn: {{angle_deg: {:.3f}, radius_m: 15, omega_n_1pm: {:.3f}}}\n"
        "  - straight: {{length_m: 20}}\n",
        0.4 * unit(random) - 0.2, 0.4 * unit(random) + 0.1, 2.0 + 10.0 * unit(random),
        20.0 + 20.0 * unit(random), 0.6 + 0.4 * unit(random), 90.0 + 150.0 * unit(random),
        1.2 + unit(random));
    qpath::FitOptions o;
    o.speed_mps = 4.0 + 2.0 * unit(random);
    const qpath::FitReport r = qpath::fit_curvature(qpath::parse_script(yaml, "random.yaml"), v, o);
    INFO("trial " << trial << " at " << o.speed_mps << " m/s\n"
                  << yaml << qpath::format_fit_report(r));
    CHECK(r.feasible);
    const auto check =
        qpath::check_constant_speed(qpath::generate_path(r.script), v, o.speed_mps, {0.0, false});
    CHECK(check.worst_margin >= 0.0);
    for (const qpath::CommandFit& f : r.commands) {
      if (!f.kmax_fitted || f.note.find("ceiling") != std::string::npos ||
          f.note.find("floor") != std::string::npos) {
        continue;
      }
      INFO("command " << f.command);
      CHECK(path_margin(r.script, static_cast<std::size_t>(f.command), 1.01 * f.kmax_1pm,
                        f.omega_n_1pm, v, o.speed_mps) < 0.0);
    }
  }
}

TEST_CASE("fit_curvature: a turn leaves room for the fitted command it runs into", "[fit]") {
  // Two fitted commands with no straight to settle the filter between them: the first one's
  // exit transient (here its roll-out's tilt rate) runs into the second. Fitted one after the
  // other, the first took all the thrust and tilt rate its own window allowed and left the
  // second no kmax down to 0.001 (found by a seeded audit: INFEASIBLE, the climb 24.8 % over its
  // tilt rate, the script's values kept). The first now leaves the second room.
  const qpath::Vehicle v = vehicle_file("share/vehicles/racer.yaml");
  const auto [yaml, speed] = GENERATE(table<std::string, double>({
      {"start: {heading_deg: 31.27}\n"
       "commands:\n"
       "  - straight: {length_m: 9.303}\n"
       "  - turn: {angle_deg: 10.61, radius_m: 38.84, ramp_m: 0.499}\n"
       "  - straight: {length_m: 1.042}\n"
       "  - turn: {angle_deg: -18.18, axis: [-0.0311, -0.0281, 1], radius_m: 24.78, "
       "omega_n_1pm: 0.5892}\n"
       "  - straight: {length_m: 3.208}\n"
       "  - turn: {angle_deg: -180, radius_m: 40.24, omega_n_1pm: 2.675}\n"
       "  - climb: {by_deg: 10.73, radius_m: 6.497}\n"
       "  - straight: {length_m: 4.644}\n"
       "  - climb: {to_deg: 0, radius_m: 30}\n"
       "  - straight: {length_m: 20}\n",
       9.4619},
      // A turn whose fitted omega_n ran into a climb (no kmax of the climb could follow it).
      {"start: {heading_deg: -119.5}\n"
       "defaults: {step_m: 0.02}\n"
       "commands:\n"
       "  - straight: {length_m: 2.606}\n"
       "  - climb: {by_deg: 8.902, radius_m: 55.64, omega_n_1pm: 1.458}\n"
       "  - straight: {length_m: 8.856}\n"
       "  - climb: {by_deg: 11.35, radius_m: 26.59, omega_n_1pm: 0.8288}\n"
       "  - turn: {angle_deg: -145.9, radius_m: 11.33, ramp_m: 1.693}\n"
       "  - climb: {by_deg: -13.63, radius_m: 59.12, omega_n_1pm: 1.224}\n"
       "  - straight: {length_m: 15.11}\n"
       "  - climb: {to_deg: 0, radius_m: 30}\n"
       "  - straight: {length_m: 20}\n",
       4.127},
      // The room runs on through what follows the command it is for: a level-off climb with
      // nothing to do (no samples), then a straight that carries the turn's transient.
      {"start: {heading_deg: -53.75}\n"
       "defaults: {step_m: 0.05}\n"
       "commands:\n"
       "  - turn: {angle_deg: -24.32, radius_m: 24.25, ramp_m: 0.8389}\n"
       "  - turn: {angle_deg: -180, radius_m: 19.71, omega_n_1pm: 1.662}\n"
       "  - straight: {length_m: 0.4866}\n"
       "  - turn: {angle_deg: -2.274, radius_m: 7.065}\n"
       "  - straight: {length_m: 0.5018}\n"
       "  - turn: {angle_deg: -129.3, radius_m: 44.53}\n"
       "  - climb: {to_deg: 0, radius_m: 30}\n"
       "  - straight: {length_m: 20}\n",
       9.3364},
  }));
  qpath::FitOptions o;
  o.speed_mps = speed;
  o.margin = speed == 9.3364 ? 0.1 : 0.0;
  const qpath::FitReport r = qpath::fit_curvature(qpath::parse_script(yaml, "room.yaml"), v, o);
  INFO(yaml << qpath::format_fit_report(r));
  CHECK(r.feasible);
  const auto check =
      qpath::check_constant_speed(qpath::generate_path(r.script), v, speed, {o.margin, false});
  CHECK(check.worst_margin >= o.margin);
  for (const qpath::CommandFit& f : r.commands) {
    if (!f.kmax_fitted) continue;
    INFO("command " << f.command);
    CHECK(f.note.find("no kmax") == std::string::npos);
    CHECK(f.kmax_1pm > 10.0 * o.kmax_min_1pm);  // room, not the floor
  }
}

TEST_CASE("fit_curvature: a room that cannot help is given up, and nothing changes", "[fit]") {
  // The climb falls short because of the helix after it, not of the turn before: the turn
  // leaves it room at a share and then at the floor, neither helps, and both get back their
  // values (the climb its script's radius 30 m, not the floor's 1 km).
  const std::string yaml =
      "commands:\n"
      "  - straight: {length_m: 10}\n"
      "  - turn: {angle_deg: 90, radius_m: 20}\n"
      "  - climb: {by_deg: -5, radius_m: 30}\n"
      "  - helix: {angle_deg: 90, cylinder_radius_m: 4}\n"
      "  - straight: {length_m: 20}\n";
  qpath::FitOptions o;
  o.speed_mps = 8.0;
  const qpath::FitReport r =
      qpath::fit_curvature(qpath::parse_script(yaml, "helix.yaml"), qpath::Vehicle{}, o);
  INFO(qpath::format_fit_report(r));
  CHECK_FALSE(r.feasible);
  const qpath::CommandFit& climb = r.commands[2];
  CHECK(climb.kmax_1pm == climb.kmax_before_1pm);
  CHECK(climb.note.find("kept the script's values") != std::string::npos);
  CHECK(r.commands[1].room_for == -1);
  CHECK(r.commands[1].note.find("room") == std::string::npos);
}

TEST_CASE("fit_curvature: a speed no straight can fly is reported infeasible", "[fit]") {
  const qpath::Script script = script_file("paths/race_track.yaml");
  const qpath::Vehicle v = vehicle_file("share/vehicles/hummingbird.yaml");
  qpath::FitOptions o;
  o.speed_mps = 11.0;  // above the level straight's 9.85 m/s
  const qpath::FitReport r = qpath::fit_curvature(script, v, o);
  CHECK_FALSE(r.feasible);
  CHECK(r.worst_margin < 0.0);
  CHECK_THAT(qpath::format_fit_report(r), Catch::Contains("INFEASIBLE"));
  o.speed_mps = -1.0;
  CHECK_THROWS_AS(qpath::fit_curvature(script, v, o), qpath::InputError);
}

namespace {

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// The fit changes radii and omega_n, never what a command turns: the fitted path, once settled,
// points where the script's does (issue: "the fit only changes what it says it changes").
void check_fit_keeps_geometry(const qpath::Script& script, double speed_mps) {
  const qpath::Vehicle v = vehicle_file("share/vehicles/hummingbird.yaml");
  qpath::FitOptions o;
  o.speed_mps = speed_mps;
  const qpath::FitReport r = qpath::fit_curvature(script, v, o);
  INFO(qpath::format_fit_report(r));
  const qpath::Path after = qpath::generate_path(r.script);
  // Compared once settled: both continued by a straight long enough for any omega_n in the fit.
  const auto settled_end = [](qpath::Script s) {
    s.commands.push_back({qpath::Straight{200.0}, {}, {}, {}});
    return qpath::generate_path(s).samples.back().T();
  };
  for (std::size_t i = 0; i < script.commands.size(); ++i) {
    const auto* a = std::get_if<qpath::Turn>(&script.commands[i].kind);
    const auto* b = std::get_if<qpath::Turn>(&r.script.commands[i].kind);
    if (a) CHECK((b && a->angle_deg == b->angle_deg && a->axis_N == b->axis_N));
  }
  // (A settled start begins inside its first command, with its transient already under way.)
  if (script.start.settled) {
    CHECK(angle_between(qpath::generate_path(script).samples.back().T(), after.samples.back().T()) <
          1e-9);
  } else {
    CHECK(angle_between(settled_end(script), settled_end(r.script)) < 1e-8);
  }
  CHECK((r.end_m - after.samples.back().r_N).norm() == 0.0);
  if (script.closed) {
    CHECK(r.closure_kept);
    const double gap = (after.samples.back().r_N - after.samples.front().r_N).norm();
    CHECK(gap <= qpath::closure_tolerance_m(after.length_m()));
    CHECK(r.closure.error_after_m == Approx(gap).margin(1e-15));
  }
}

}  // namespace

TEST_CASE("fit_curvature: an S-curve keeps its angles and ends heading where it started", "[fit]") {
  check_fit_keeps_geometry(qpath::parse_script(R"(
commands:
  - straight: {length_m: 30}
  - turn: {angle_deg: 90, radius_m: 12}
  - turn: {angle_deg: -90, radius_m: 12}
  - straight: {length_m: 40}
)",
                                               "s.yaml"),
                           8.0);
}

TEST_CASE("fit_curvature: a turn then a climb keep their angles", "[fit]") {
  check_fit_keeps_geometry(qpath::parse_script(R"(
commands:
  - straight: {length_m: 20}
  - turn: {angle_deg: 90, radius_m: 12}
  - climb: {by_deg: 15, radius_m: 20}
  - straight: {length_m: 50}
)",
                                               "tc.yaml"),
                           7.0);
}

TEST_CASE("fit_curvature: a 3D path with ramps and a helix keeps its geometry", "[fit]") {
  check_fit_keeps_geometry(qpath::parse_script(R"(
defaults: {radius_m: 15, ramp_m: 2}
commands:
  - straight: {length_m: 20}
  - turn: {angle_deg: 60, axis: [0.2, 0.3, 1]}
  - climb: {by_deg: 10}
  - helix: {angle_deg: 270, cylinder_radius_m: 20}
  - climb: {to_deg: 0}
  - turn: {angle_deg: -45}
  - straight: {length_m: 50}
)",
                                               "3d.yaml"),
                           6.0);
}

TEST_CASE("fit_curvature: every example keeps its geometry, closed ones stay closed", "[fit]") {
  for (const char* file : {"paths/race_track.yaml", "paths/figure_eight.yaml", "paths/circle.yaml",
                           "paths/helix.yaml", "paths/mixed_3d.yaml", "paths/vertical_loop.yaml"}) {
    INFO(file);
    check_fit_keeps_geometry(script_file(file), 5.0);
  }
}

TEST_CASE("fit_curvature: near the level-flight limit the turns open up to a radius of 1 km",
          "[fit]") {
  // Level flight holds up to 9.847 m/s on the hummingbird; the radius a turn needs grows as
  // 1/sqrt(9.847 - v). At 9.84 m/s it is about 135 m: past the old floor of 100 m.
  const qpath::FitReport near =
      fit_file("paths/race_track.yaml", "share/vehicles/hummingbird.yaml", 9.84);
  CHECK(near.feasible);
  CHECK(near.worst_margin >= -1e-9);
  for (const qpath::CommandFit& c : near.commands) {
    if (!c.kmax_fitted) continue;
    CHECK(1.0 / c.kmax_1pm > 120.0);
    CHECK(1.0 / c.kmax_1pm < 150.0);
  }
  // At 9.8465 m/s even 1 km is too tight: the script's values stay, and the report names the floor.
  const qpath::FitReport beyond =
      fit_file("paths/race_track.yaml", "share/vehicles/hummingbird.yaml", 9.8465);
  CHECK_FALSE(beyond.feasible);
  CHECK(qpath::format_fit_report(beyond).find("no kmax down to 0.001 keeps the margin") !=
        std::string::npos);
}

TEST_CASE("fit_curvature: a closed path stays feasible after it is closed again", "[fit]") {
  // Closing the figure eight again shrinks its straights from 15 m to 3.7 m, which moves the
  // turns on the sample grid; on the race track it evens out the two turns' kmax. Both used to
  // leave the closed path a hair (0.005 % and 0.0005 %) over a limit: the fit now aims the
  // commands that fell short higher and fits again, and the closure never raises a fitted value.
  struct Case {
    const char* script;
    const char* vehicle;
    double speed_mps, margin;
  };
  for (const Case& c :
       {Case{"paths/figure_eight.yaml", "share/vehicles/hummingbird.yaml", 7.0, 0.0},
        Case{"paths/figure_eight.yaml", "share/vehicles/racer.yaml", 9.0, 0.1},
        Case{"paths/race_track.yaml", "share/vehicles/racer.yaml", 6.0, 0.0},
        Case{"paths/race_track.yaml", "share/vehicles/racer.yaml", 5.0, 0.1}}) {
    INFO(c.script << " " << c.vehicle << " at " << c.speed_mps << " m/s, margin " << c.margin);
    qpath::FitOptions o;
    o.speed_mps = c.speed_mps;
    o.margin = c.margin;
    const qpath::FitReport r =
        qpath::fit_curvature(script_file(c.script), vehicle_file(c.vehicle), o);
    CHECK(r.closure_kept);
    CHECK(r.feasible);
    CHECK(r.worst_margin >= c.margin);
    // The fitted path as checked on its own (not the fit's bookkeeping).
    const qpath::Path path = qpath::generate_path(r.script);
    CHECK(qpath::check_constant_speed(path, vehicle_file(c.vehicle), c.speed_mps, {c.margin, false})
              .feasible);
    for (const qpath::ClosureChange& change : r.closure.changes) {
      if (change.what.find("length_m") != std::string::npos) continue;
      INFO(qpath::format_closure_change(change));
      CHECK(change.after <= change.before);
    }
  }
}

TEST_CASE("fit_curvature: the closure after the fit keeps an omega_n the script gives", "[fit]") {
  // The race track with omega_n written on its first turn: the fit holds it, and so must the
  // closure (it changed it to 0.999836848 and wrote that into the fitted script).
  qpath::Script script = script_file("paths/race_track.yaml");
  auto& first = script.commands.at(1);
  REQUIRE(std::holds_alternative<qpath::Turn>(first.kind));
  first.overrides.omega_n_1pm = 1.0;
  qpath::FitOptions o;
  o.speed_mps = 8.0;
  const qpath::FitReport r = qpath::fit_curvature(script, qpath::Vehicle{}, o);
  CHECK(r.closure_kept);
  CHECK(r.feasible);
  CHECK(r.script.commands.at(1).overrides.omega_n_1pm == 1.0);
  CHECK(r.script.commands.at(3).overrides.omega_n_1pm != 1.0);  // (left free: fitted)
  for (const qpath::ClosureChange& change : r.closure.changes) {
    CHECK_FALSE((change.command == 1 && change.what.find("omega_n") != std::string::npos));
  }
}

TEST_CASE("fit_curvature: a climb whose settled limit does not bind is fitted tight (seeded)",
          "[fit]") {
  // The settled limit holds K over the climb's whole sweep; a climb from level with ramps binds
  // at its start, on the ramp, below K. With omega_n at its ceiling the fit had stopped there:
  // an audit's climb kept 13.2 % of margin for 10 % asked, and its kmax could rise by 44 %.
  // Now 1 % more kmax on any fitted command below its ceilings breaks the margin.
  const qpath::Vehicle v;
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 4; ++trial) {
    const double by = 15.0 + 25.0 * unit(rng), ramp = 1.0 + 2.5 * unit(rng);
    const qpath::Script script = qpath::parse_script(
        fmt::format(R"(
defaults: {{omega_n_1pm: 0.522, ramp_m: {}}}
commands:
  - straight: {{length_m: 8}}
  - turn: {{angle_deg: {}, radius_m: 35}}
  - climb: {{by_deg: {}}}
  - turn: {{angle_deg: {}}}
  - straight: {{length_m: 20}}
)",
                    ramp, 90.0 + 120.0 * unit(rng), by, 120.0 + 120.0 * unit(rng)),
        "climb.yaml");
    qpath::FitOptions o;
    o.speed_mps = 4.5 + 1.5 * unit(rng);
    o.margin = 0.1;
    const qpath::FitReport r = qpath::fit_curvature(script, v, o);
    INFO("trial " << trial << ":\n" << qpath::format_fit_report(r));
    REQUIRE(r.feasible);
    for (const qpath::CommandFit& f : r.commands) {
      if (!f.kmax_fitted || f.note.find("kmax at its ceiling") != std::string::npos) continue;
      INFO("command " << f.command);
      qpath::Script raised = r.script;
      raised.commands[static_cast<std::size_t>(f.command)].overrides.kmax_1pm = 1.01 * f.kmax_1pm;
      const qpath::Path path = qpath::generate_path(raised);  // (below its ramps' ceiling)
      CHECK(qpath::check_constant_speed(path, v, o.speed_mps, {o.margin, false}).worst_margin <
            o.margin);
    }
  }
}
