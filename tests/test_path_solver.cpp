// Solving a path (issue: free values, closure, gates, end poses): residuals below tolerance on
// the examples and on seeded random gate sets known to be reachable, exit 1 for gates out of
// reach, exit 2 for ill-posed constraints, and --solved scripts that compile to the same path.
#include <catch2/catch.hpp>

#include <random>
#include <span>

#include <fmt/format.h>

#include "path_test_support.hpp"
#include "qpath/feasibility/curvature_fit.hpp"
#include "qpath/feasibility/path_design.hpp"
#include "qpath/io/csv/path_csv.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/io/yaml/vehicle_yaml.hpp"
#include "qpath/path/path_closure.hpp"
#include "qpath/path/path_solver.hpp"
#include "tool_runner.hpp"

using namespace qpath::test;

namespace {

qpath::Script script_file(const std::string& relative) {
  return qpath::load_script(source_path(relative));
}

void require_all_met(const qpath::SolveReport& r) {
  INFO(qpath::format_solve_report(r));
  REQUIRE(r.solved);
  for (const qpath::ConstraintResidual& c : r.residuals) CHECK(c.error() <= c.tolerance);
}

// The gate course solved and fitted for the built-in vehicle (the hummingbird) at speed_mps.
qpath::DesignResult gate_course_fitted_for(double speed_mps) {
  qpath::FitTarget fit;
  fit.options.speed_mps = speed_mps;
  return qpath::design_path(script_file("paths/gate_course.yaml"), qpath::SolveOptions{}, fit);
}

}  // namespace

TEST_CASE("solve_path: the free figure eight closes, and its solved script is the same path") {
  const qpath::SolveReport r = solve_path(script_file("paths/figure_eight_free.yaml"));
  require_all_met(r);
  CHECK(r.values.size() == 4);
  CHECK(r.equations == 2);  // x and y: height and direction close whatever the straights are
  const qpath::Path solved = qpath::generate_path(r.script);
  const qpath::Path again =
      qpath::generate_path(qpath::parse_script(qpath::format_script(r.script), "solved.yaml"));
  REQUIRE(again.samples.size() == solved.samples.size());
  for (std::size_t i = 0; i < solved.samples.size(); ++i) {
    REQUIRE(again.samples[i].r_N == solved.samples[i].r_N);
  }
  CHECK(qpath::closure_error(solved).position_m < 1e-9);
}

TEST_CASE("solve_path: the gate course passes its five gates at different heights, closed") {
  const qpath::SolveReport r = solve_path(script_file("paths/gate_course.yaml"));
  require_all_met(r);
  int gates = 0;
  double previous_l = -1.0;
  for (const qpath::ConstraintResidual& c : r.residuals) {
    if (c.name.rfind("gate", 0) != 0) continue;
    ++gates;
    CHECK(c.l_m > previous_l);  // in order
    previous_l = c.l_m;
  }
  CHECK(gates == 5);
  // The Jacobian's probes in parallel: the same solution, bit for bit, on 1, 2 or 3 threads.
  for (const unsigned threads : {1u, 2u, 3u}) {
    qpath::SolveOptions options;
    options.threads = threads;
    const qpath::SolveReport again = solve_path(script_file("paths/gate_course.yaml"), options);
    REQUIRE(again.values.size() == r.values.size());
    for (std::size_t j = 0; j < r.values.size(); ++j)
      CHECK(again.values[j].value == r.values[j].value);
    CHECK(again.path_evaluations == r.path_evaluations);
  }
}

TEST_CASE(
    "design_path: the gate course fitted for the hummingbird at 7 m/s is solved and flyable") {
  const qpath::DesignResult r = gate_course_fitted_for(7.0);
  INFO(qpath::format_design_report(r));
  REQUIRE(r.solve);
  require_all_met(*r.solve);
  REQUIRE(r.fit);
  CHECK(r.fit->feasible);
  REQUIRE(r.check);
  CHECK(r.ok());
  // The compiled script itself: every gate and the closure met, every limit kept at 7 m/s.
  const qpath::Path path = qpath::generate_path(r.script);
  for (const qpath::ConstraintResidual& c : qpath::constraint_residuals(r.script, path)) {
    CHECK(c.met());
  }
  const auto check = qpath::check_constant_speed(path, qpath::Vehicle{}, 7.0, {0.0, false});
  CHECK(check.feasible);
  CHECK(check.worst_margin == r.check->worst_margin);
  // The fit made the turns tighter than the script's 15 m (that is what it is for).
  double tightest_m = INFINITY;
  for (const qpath::CommandFit& f : r.fit->commands) {
    if (f.kmax_fitted) tightest_m = std::min(tightest_m, 1.0 / f.kmax_1pm);
  }
  CHECK(tightest_m < 5.0);
}

TEST_CASE("design_path: continuation solves the gate course where the fitted radii are far") {
  // At 6.42 m/s the fitted radii (about 3 m for 15 m) left the solve from the free values'
  // starts 15.8 m from closing ("12 independent directions for 13 equations"); from the 7 m/s
  // solution it was solved. By continuation from the script's radii it was solved itself. Since
  // the fit's climbs are tighter (2026-12-24), 6.42 m/s is solved directly in a second round,
  // and 7 m/s needs the continuation (two solves).
  const qpath::DesignResult r = gate_course_fitted_for(7.0);
  INFO(qpath::format_design_report(r));
  REQUIRE(r.solve);
  require_all_met(*r.solve);
  CHECK(r.continuation_steps >= 2);
  CHECK(r.ok());
  const std::string report = qpath::format_design_report(r);
  CHECK_THAT(report, Catch::Contains("solved by continuation"));
}

TEST_CASE("solve_path: without finish_unmet, a search far off ends as it is, a near one polished") {
  // The design's first solve of a fitted script goes without the polish where its search ends
  // far from a solution (continuation follows): the gate course fitted for the hummingbird at
  // 7 m/s ends its search 5.6e7 tolerances off, and the polish and the rank at 1 cm cost 40 % of
  // the design. Fitted for the racer, the search ends within 8-33 tolerances of the closure and
  // the polish meets it: that one is polished either way.
  const qpath::Script gates = script_file("paths/gate_course.yaml");
  for (const char* vehicle : {"hummingbird", "racer"}) {
    INFO(vehicle);
    qpath::FitOptions fit;
    fit.speed_mps = 7.0;
    fit.margin = 0.005;
    const qpath::Script fitted =
        qpath::fit_curvature(
            gates, qpath::load_vehicle(source_path(fmt::format("share/vehicles/{}.yaml", vehicle))),
            fit)
            .script;
    qpath::SolveOptions finished;
    finished.rescue_iterations = 0;
    qpath::SolveOptions as_it_ends = finished;
    as_it_ends.finish_unmet = false;
    const qpath::SolveReport a = qpath::solve_path(fitted, finished);
    const qpath::SolveReport b = qpath::solve_path(fitted, as_it_ends);
    INFO(qpath::format_solve_report(a) << qpath::format_solve_report(b));
    if (std::string(vehicle) == "hummingbird") {
      CHECK_FALSE(a.solved);
      CHECK_FALSE(b.solved);
      CHECK(a.directions > 0);
      CHECK(b.directions == -1);  // (not computed)
      CHECK(b.path_evaluations < a.path_evaluations);
      // (A rank not computed is no diagnosis: "the free values do not move the residuals".)
      CHECK_THAT(qpath::format_solve_report(b), !Catch::Contains("independent direction") &&
                                                    !Catch::Contains("do not move the residuals"));
    } else {
      CHECK(a.solved);
      CHECK(b.solved);
      CHECK(b.path_evaluations == a.path_evaluations);
      for (std::size_t j = 0; j < a.values.size(); ++j)
        CHECK(b.values[j].value == a.values[j].value);
    }
  }
}

TEST_CASE("design_path: a fit that makes the solve ill-posed fails the design, not the input") {
  // Fitted at 8 m/s for the racer, the level-off climbs get a slow filter, the lap's end is no
  // longer level, and its climb becomes a fifth equation for four free values. The script itself
  // is well posed (its own solve runs), so this is a design that failed (pathc exit 1), not an
  // input error (it was exit 2).
  const qpath::Script script = qpath::parse_script(
      "closed: true\n"
      "defaults: {radius_m: 15, omega_n_1pm: 2.0}\n"
      "commands:\n"
      "  - straight: {length_m: {free: [1, 40], start: 10}}\n"
      "  - turn: {angle_deg: -180, radius_m: 30, omega_n_1pm: 2.675}\n"
      "  - climb: {by_deg: 10, radius_m: 6.5}\n"
      "  - climb: {to_deg: 0, radius_m: 20}\n"
      "  - straight: {length_m: {free: [1, 40], start: 20}}\n"
      "  - turn: {angle_deg: {free: [150, 210], start: 180}, radius_m: 30}\n"
      "  - climb: {by_deg: -10, radius_m: 6.5}\n"
      "  - climb: {to_deg: 0, radius_m: 20}\n"
      "  - straight: {length_m: {free: [1, 40], start: 20}}\n",
      "lap.yaml");
  CHECK_NOTHROW(qpath::solve_path(script));
  qpath::FitTarget fit;
  fit.vehicle = qpath::load_vehicle(std::string(QPATH_SOURCE_DIR) + "/share/vehicles/racer.yaml");
  fit.options.speed_mps = 8.0;
  const qpath::DesignResult r = qpath::design_path(script, qpath::SolveOptions{}, fit);
  const std::string report = qpath::format_design_report(r);
  INFO(report);
  CHECK_FALSE(r.ok());
  CHECK_THAT(report, Catch::Contains("NOT DESIGNED: the fitted script cannot be solved"));
  CHECK_THAT(report, Catch::Contains("5 equations"));
}

TEST_CASE("solve_path: seeded random gate sets taken from a path are found again") {
  std::mt19937 random(2026);
  std::uniform_real_distribution<double> length(10.0, 40.0), angle(40.0, 140.0), unit(0.0, 1.0);
  for (int trial = 0; trial < 8; ++trial) {
    INFO("trial " << trial);
    // A level path of straights and turns with known values...
    qpath::Script truth;
    truth.where = {"random.yaml", 1, 1};
    truth.defaults.kmax_1pm = 1.0 / 15.0;
    const auto add = [&truth](qpath::CommandKind kind, int line) {
      qpath::Command c;
      c.kind = std::move(kind);
      c.where = {"random.yaml", line, 1};
      truth.commands.push_back(std::move(c));
    };
    for (int i = 0; i < 4; ++i) {
      add(qpath::Straight{length(random)}, 2 * i + 1);
      const double a = (unit(random) < 0.5 ? -1.0 : 1.0) * angle(random);
      add(qpath::Turn{a, Eigen::Vector3d::UnitZ()}, 2 * i + 2);
    }
    add(qpath::Straight{20.0}, 9);
    const qpath::Path path = qpath::generate_path(truth);
    // ...gates at two random places on it, and its values perturbed by up to 5 % as the start.
    qpath::Script puzzle = truth;
    for (const double f : {0.25 + 0.2 * unit(random), 0.7 + 0.2 * unit(random)}) {
      qpath::Gate gate;
      gate.position_m = path.at(f * path.length_m()).r_N;
      gate.where = {"random.yaml", 20, 1};
      puzzle.gates.push_back(gate);
    }
    for (std::size_t i = 0; i + 1 < puzzle.commands.size(); ++i) {
      qpath::Command& c = puzzle.commands[i];
      const std::string key =
          std::holds_alternative<qpath::Straight>(c.kind) ? "length_m" : "angle_deg";
      const double v = qpath::free_value(c, key);
      c.free.push_back({key, std::min(0.5 * v, 2.0 * v), std::max(0.5 * v, 2.0 * v), c.where});
      qpath::set_free_value(c, key, v * (1.0 + 0.1 * (unit(random) - 0.5)));
    }
    require_all_met(solve_path(puzzle));
  }
}

TEST_CASE("solve_path: seeded random 3D gate sets (climbs and turns) are found again") {
  std::mt19937 random(1512);
  std::uniform_real_distribution<double> length(10.0, 30.0), angle(40.0, 120.0), climb(5.0, 15.0),
      unit(0.0, 1.0);
  for (int trial = 0; trial < 6; ++trial) {
    INFO("trial " << trial);
    // Legs of a turn, a climb or descent on a straight, level off, a level straight: the
    // lengths and turn angles are free, the climb angles not (only the height gained counts).
    qpath::Script truth;
    truth.where = {"random3d.yaml", 1, 1};
    truth.defaults.kmax_1pm = 1.0 / 15.0;
    const auto add = [&truth](qpath::CommandKind kind) {
      qpath::Command c;
      c.kind = std::move(kind);
      c.where = {"random3d.yaml", static_cast<int>(truth.commands.size()) + 2, 1};
      truth.commands.push_back(std::move(c));
    };
    for (int leg = 0; leg < 3; ++leg) {
      const double a = (unit(random) < 0.5 ? -1.0 : 1.0) * angle(random);
      add(qpath::Turn{a, Eigen::Vector3d::UnitZ()});
      add(qpath::Straight{10.0});
      qpath::Climb up;
      up.by_deg = (unit(random) < 0.5 ? -1.0 : 1.0) * climb(random);
      add(up);
      add(qpath::Straight{length(random)});
      qpath::Climb level;
      level.to_deg = 0.0;
      add(level);
      add(qpath::Straight{length(random)});
    }
    const qpath::Path path = qpath::generate_path(truth);
    // A gate in the middle of each leg's level straight (its height set by the climb before).
    qpath::Script puzzle = truth;
    for (std::size_t leg = 0; leg < 3; ++leg) {
      const qpath::CommandSpan& level = path.commands[6 * leg + 5];
      qpath::Gate gate;
      gate.position_m = path.at(0.5 * (level.l_start_m + level.l_end_m)).r_N;
      gate.where = {"random3d.yaml", 40, 1};
      puzzle.gates.push_back(gate);
    }
    int free_values = 0;
    for (qpath::Command& c : puzzle.commands) {
      const bool turn = std::holds_alternative<qpath::Turn>(c.kind);
      const auto* straight = std::get_if<qpath::Straight>(&c.kind);
      if (!turn && !(straight && straight->length_m != 10.0)) continue;
      const std::string key = turn ? "angle_deg" : "length_m";
      const double v = qpath::free_value(c, key);
      c.free.push_back({key, std::min(0.5 * v, 2.0 * v), std::max(0.5 * v, 2.0 * v), c.where});
      qpath::set_free_value(c, key, v * (1.0 + 0.1 * (unit(random) - 0.5)));
      ++free_values;
    }
    CHECK(free_values == 9);
    const qpath::SolveReport r = solve_path(puzzle);
    require_all_met(r);
    CHECK(r.equations == 6);  // two across each gate
  }
}

TEST_CASE("solve_path: a gate out of reach is reported, with the constraint furthest off") {
  qpath::Script s = script_file("paths/figure_eight_free.yaml");
  qpath::Gate far;
  far.position_m = {1000.0, 0.0, -20.0};  // straights of at most 40 m cannot get there
  far.where = {"far.yaml", 3, 5};
  s.gates.push_back(far);
  const qpath::SolveReport r = solve_path(s);
  CHECK_FALSE(r.solved);
  CHECK_FALSE(r.worst.empty());           // relative to the tolerances: here the closure (1e-7 m)
  CHECK_FALSE(r.residuals.back().met());  // the gate
  CHECK_THAT(qpath::format_solve_report(r), Catch::Contains("NOT MET"));
}

TEST_CASE("solve_path: constraints no free value can move are reported as such") {
  // Both gates lie beside the first straight, before any turn: no length or angle moves the
  // path sideways there (and the level path's height is held), so the 2 equations left do not
  // move at all.
  const std::string yaml =
      "commands:\n"
      "  - straight: {length_m: {free: [20, 60], start: 40}}\n"
      "  - turn: {angle_deg: {free: [30, 150], start: 90}}\n"
      "  - straight: {length_m: {free: [5, 40], start: 20}}\n"
      "  - turn: {angle_deg: {free: [30, 150], start: 90}}\n"
      "  - straight: {length_m: 10}\n"
      "gates:\n"
      "  - {position_m: [5, 2, 0]}\n"
      "  - {position_m: [15, -1, 0]}\n";
  const qpath::SolveReport r = solve_path(qpath::parse_script(yaml, "beside.yaml"));
  INFO(qpath::format_solve_report(r));
  CHECK_FALSE(r.solved);
  CHECK(r.equations == 2);
  CHECK(r.directions == 0);
  CHECK_THAT(qpath::format_solve_report(r), Catch::Contains("do not move the residuals"));
}

TEST_CASE("constraint_residuals: a gate's direction residual is the angle, backwards never met") {
  // A straight along a seeded random direction, a gate on it with another seeded random
  // direction (exactly backwards and exactly along it too): the residual is the angle between
  // them. It was sin(angle) ahead and 2 - sin(angle) [rad] behind, which gave 0 (met) exactly
  // backwards and "115 deg" 0.06 deg short of it.
  std::mt19937_64 rng(20261224);
  std::normal_distribution<double> gauss;
  const auto random_unit = [&] {
    const Eigen::Vector3d v(gauss(rng), gauss(rng), gauss(rng));
    return Eigen::Vector3d(v.normalized());
  };
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d t = random_unit();
    const double heading = std::atan2(t.y(), t.x()) * 180.0 / M_PI;
    const double climb = std::asin(-t.z()) * 180.0 / M_PI;
    const qpath::Script straight =
        qpath::parse_script(fmt::format("start: {{heading_deg: {:.17g}, climb_deg: {:.17g}}}\n"
                                        "commands:\n  - straight: {{length_m: 10}}\n",
                                        heading, climb),
                            "straight.yaml");
    const qpath::Path path = qpath::generate_path(straight);
    const Eigen::Vector3d along = path.samples.back().T();
    const Eigen::Vector3d d = trial == 0   ? Eigen::Vector3d(-along)
                              : trial == 1 ? along
                              : trial < 20
                                  ? Eigen::Vector3d((-along + 1e-7 * random_unit()).normalized())
                                  : random_unit();
    qpath::Script script = straight;
    script.gates.push_back({path.samples[500].r_N, d, 0.01, {}});
    const std::vector<qpath::ConstraintResidual> r = qpath::constraint_residuals(script, path);
    REQUIRE(r.size() == 2);
    const double angle = std::atan2(along.cross(d).norm(), along.dot(d));
    INFO("trial " << trial << ", angle " << angle);
    CHECK(r[1].error() == Approx(angle).margin(1e-12));
    CHECK(r[1].met() == (angle <= 1e-6));
    if (along.dot(d) < 0.0) CHECK_FALSE(r[1].met());
  }
}

TEST_CASE("constraint_residuals: gates are passed in order, the first pass within tolerance") {
  // A lap that passes gate 1 (6 mm off), then gate 2, then near gate 1 again (2 mm off): gate 1
  // was taken at its nearer, later pass, and gate 2, searched after it, missed by 31.8 m.
  const qpath::Script script = qpath::parse_script(
      "start: {position_m: [0, 0, -10]}\n"
      "commands:\n"
      "  - straight: {length_m: 30}\n"
      "  - turn: {angle_deg: 180, radius_m: 15}\n"
      "  - straight: {length_m: 60}\n"
      "  - turn: {angle_deg: 180, radius_m: 15.004}\n"
      "  - straight: {length_m: 60}\n"
      "gates:\n"
      "  - {position_m: [10, -0.006, -10]}\n"
      "  - {position_m: [0.0009484794829438536, 30.13300597781601, -10]}\n",
      "order.yaml");
  const qpath::Path path = qpath::generate_path(script);
  const std::vector<qpath::ConstraintResidual> r = qpath::constraint_residuals(script, path);
  REQUIRE(r.size() == 2);
  CHECK(r[0].l_m == Approx(10.0).margin(1e-6));
  CHECK(r[0].error() == Approx(0.006).margin(1e-9));
  CHECK(r[1].met());
  CHECK(r[1].l_m > 100.0);
  // Without the second gate, the first is still its first pass within tolerance.
  qpath::Script one = script;
  one.gates.pop_back();
  CHECK(qpath::constraint_residuals(one, path)[0].l_m == Approx(10.0).margin(1e-6));
  // A gate with a direction where the path crosses itself: the first pass grazes it 5 mm off
  // heading north, the second goes through it heading east, its way. The graze is not taken.
  const qpath::Script crossing = qpath::parse_script(
      "start: {position_m: [0, 0, -10]}\n"
      "commands:\n"
      "  - straight: {length_m: 30}\n"
      "  - turn: {angle_deg: -270, radius_m: 10}\n"
      "  - straight: {length_m: 30}\n"
      "gates:\n"
      "  - {position_m: [21.89062251246365, 0.005, -10], direction: [-7.794538693817188e-06, "
      "0.9999999999696229, 0]}\n",
      "crossing.yaml");
  const std::vector<qpath::ConstraintResidual> c =
      qpath::constraint_residuals(crossing, qpath::generate_path(crossing));
  REQUIRE(c.size() == 2);
  CHECK(c[0].l_m > 80.0);
  CHECK(c[0].met());
  CHECK(c[1].met());
}

TEST_CASE(
    "solve_path: where Gauss-Newton stalls far from a solution, Levenberg-Marquardt goes on") {
  // An audit's seeded random script (gates taken from a known path, the starts moved by up to
  // 15 %): Gauss-Newton stopped after 7 iterations with the end 1.62 m off, NOT SOLVED, though
  // the known values lie inside the ranges. The rescue (SolveOptions::rescue_iterations) solves
  // it; without it, it still stops short.
  const qpath::Script script = qpath::parse_script(
      "name: r\n"
      "closed: false\n"
      "start:\n"
      "  position_m: [0, 0, -10]\n"
      "  heading_deg: 0\n"
      "defaults:\n"
      "  omega_n_1pm: 1.1460338099396845\n"
      "commands:\n"
      "  - turn: {angle_deg: {free: [11.221892433127948, 91.22189243312795], start: "
      "50.86738227999026}, axis: [-0.06360133480880313, -0.08601897570036378, 1.0], radius_m: "
      "27.08671593578491}\n"
      "  - straight: {length_m: {free: [3.9484114215193804, 26.322742810129203], start: "
      "12.349829646738982}}\n"
      "  - climb: {by_deg: -11.712588848711292, radius_m: 24.97023705367424}\n"
      "  - straight: {length_m: {free: [5.937020204574773, 39.58013469716515], start: "
      "18.76471513099678}}\n"
      "  - climb: {to_deg: 0, radius_m: 21.25432515619037}\n"
      "  - straight: {length_m: {free: [9.864664660692734, 65.76443107128489], start: "
      "30.538851674908226}}\n"
      "  - turn: {angle_deg: {free: [-151.2086487110575, -71.20864871105749], start: "
      "-98.30094471407851}, axis: [0.0, 0.0, 1.0], radius_m: 18.538434309899582}\n"
      "  - straight: {length_m: {free: [7.254552852757943, 48.36368568505296], start: "
      "21.65306172658184}}\n"
      "  - climb: {by_deg: 3.3314059236559146, radius_m: 33.59334245235685}\n"
      "  - straight: {length_m: {free: [5.301633648507335, 35.344224323382235], start: "
      "20.234696521045265}}\n"
      "  - climb: {to_deg: 0, radius_m: 37.074393169895515}\n"
      "  - straight: {length_m: {free: [6.934007792659438, 46.22671861772959], start: "
      "20.86149140011658}}\n"
      "  - turn: {angle_deg: {free: [43.77902922679044, 123.77902922679044], start: "
      "91.9958786737}, axis: [0.0, 0.0, 1.0], radius_m: 17.556780995103257}\n"
      "  - straight: {length_m: {free: [2.411030103607473, 16.07353402404982], start: "
      "9.009219767493278}}\n"
      "  - climb: {by_deg: 12.069989476205148, radius_m: 38.22182927396757}\n"
      "  - straight: {length_m: {free: [3.261457947955017, 21.74305298636678], start: "
      "11.303992299427332}}\n"
      "  - climb: {to_deg: 0, radius_m: 22.99257698489441}\n"
      "  - straight: {length_m: {free: [7.098352861463499, 47.32235240975666], start: "
      "24.909725372075506}}\n"
      "gates:\n"
      "  - {position_m: [59.05519223614076, 54.954801062761675, -1.3125511135374153]}\n"
      "  - {position_m: [128.83171120131902, 18.393662010527837, -2.458959140036524]}\n"
      "  - {position_m: [195.8566276622777, 16.224080206866635, -6.086464709019525]}\n"
      "end:\n"
      "  position_m: [206.6850183696737, 20.974958357363317, -6.086465410106603]\n"
      "  heading_deg: 23.689116429190474\n",
      "s30_end.yaml");
  const qpath::SolveReport r = qpath::solve_path(script);
  require_all_met(r);
  qpath::SolveOptions no_rescue;
  no_rescue.rescue_iterations = 0;
  CHECK_FALSE(qpath::solve_path(script, no_rescue).solved);
}

TEST_CASE("solved_script: the values pathc's design solves, at any step the path is sampled at") {
  // pathcheck, pathsim and Python's compile_script solved at the path's own step, pathc at 1 cm:
  // at --step 1 the lengths differed (380.13 against 379.96 m on an audit's script).
  const qpath::Script script = script_file("paths/gate_course.yaml");
  for (const double step : {0.3, 1.0}) {
    qpath::SolveOptions solve;
    solve.generate.step_m = step;
    const qpath::DesignResult designed = qpath::design_path(script, solve);
    const qpath::Script solved = qpath::solved_script(script, solve.generate);
    INFO("step " << step);
    for (std::size_t i = 0; i < script.commands.size(); ++i) {
      for (const qpath::FreeRange& f : script.commands[i].free) {
        CHECK(qpath::free_value(solved.commands[i], f.key) ==
              qpath::free_value(designed.script.commands[i], f.key));
      }
    }
  }
}

TEST_CASE("residual_component_count: the size of constraint_residuals, known without a path") {
  const std::string yaml =
      "closed: true\n"
      "commands:\n"
      "  - straight: {length_m: {free: [5, 50], start: 20}}\n"
      "  - turn: {angle_deg: 90}\n"
      "  - straight: {length_m: 10}\n"
      "gates:\n"
      "  - {position_m: [10, 0, 0]}\n"
      "  - {position_m: [30, 10, 0], heading_deg: 90}\n"
      "end: {position_m: [30, 20, 0], heading_deg: 90, climb_deg: 0}\n";
  std::vector<qpath::Script> scripts = {
      qpath::parse_script(yaml, "all.yaml"), script_file("paths/gate_course.yaml"),
      script_file("paths/figure_eight_free.yaml"), script_file("paths/race_track.yaml")};
  for (const qpath::Script& script : scripts) {
    std::size_t components = 0;
    for (const qpath::ConstraintResidual& c :
         qpath::constraint_residuals(script, qpath::generate_path(script))) {
      components += c.values.size();
    }
    CHECK(qpath::residual_component_count(script) == components);
  }
  CHECK(qpath::residual_component_count(scripts[0]) == 5 + 3 + 5 + 5);
}

TEST_CASE("solve_path: a lap's held heading is not counted, on seeded random laps") {
  // Level laps whose fixed turn angles sum to 360 deg, with random radii and omega_n and free
  // straights, ending on a straight long enough for the last turn's transient to settle: the
  // closing heading and climb and the height hold whatever the lengths are, so closure is 2
  // equations (north, east). Freeing one turn's angle makes the heading move: 3.
  std::mt19937 random(1717);
  std::uniform_real_distribution<double> angle(60.0, 110.0), radius(8.0, 40.0), omega(0.8, 4.0),
      length(5.0, 30.0);
  for (int trial = 0; trial < 6; ++trial) {
    std::string yaml = "closed: true\ncommands:\n";
    double turned = 0.0, second = 0.0;
    for (int i = 0; i < 4; ++i) {
      // Angles to 1e-3 deg, the last one closing the lap: their sum is 360 in decimal.
      const double a = i < 3 ? std::round(1e3 * angle(random)) / 1e3 : 360.0 - turned;
      turned += a;
      if (i == 1) second = a;
      yaml += fmt::format("  - straight: {{length_m: {{free: [1, 80], start: {:.3f}}}}}\n",
                          length(random));
      yaml +=
          fmt::format("  - turn: {{angle_deg: {}, radius_m: {:.3f}, omega_n_1pm: {:.3f}}}\n",
                      i == 1 ? "ANGLE" : fmt::format("{:.3f}", a), radius(random), omega(random));
    }
    yaml += "  - straight: {length_m: 40}\n";
    INFO(yaml);
    std::string held = yaml;
    held.replace(held.find("ANGLE"), 5, fmt::format("{:.3f}", second));
    const qpath::SolveReport fixed = solve_path(qpath::parse_script(held, "lap.yaml"));
    CHECK(fixed.equations == 2);
    std::string moving = yaml;
    moving.replace(moving.find("ANGLE"), 5, "{free: [30, 150], start: 90}");
    const qpath::SolveReport freed = solve_path(qpath::parse_script(moving, "lap.yaml"));
    CHECK(freed.equations == 3);
  }
}

TEST_CASE("solve_path: more equations than free values is an error at the constraint") {
  const std::string yaml =
      "closed: true\n"
      "commands:\n"
      "  - straight: {length_m: {free: [1, 50]}}\n"
      "  - turn: {angle_deg: 270}\n"
      "  - straight: {length_m: 20}\n";
  try {
    solve_path(qpath::parse_script(yaml, "ill.yaml"));
    FAIL("expected an error");
  } catch (const qpath::InputError& e) {
    CHECK_THAT(std::string(e.what()), Catch::StartsWith("ill.yaml:1:9:"));
    CHECK_THAT(std::string(e.what()), Catch::Contains("only 1 free value"));
  }
  CHECK_THROWS_WITH(
      qpath::parse_script("commands:\n  - straight: {length_m: {free: [5, 1]}}\n", "bad.yaml"),
      Catch::StartsWith("bad.yaml:2:33: expected MIN <= MAX"));
  CHECK_THROWS_WITH(
      qpath::parse_script("commands:\n  - turn: {angle_deg: {free: [-10, 10]}}\n", "bad.yaml"),
      Catch::Contains("on one side of 0"));
}

TEST_CASE("pathc: solves free values, writes --solved, exit 1 out of reach and 2 ill-posed") {
  const std::string dir = std::string(QPATH_BINARY_DIR) + "/solver_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const ToolResult ok = run_tool(tool("pathc") + " " + source_path("paths/figure_eight_free.yaml") +
                                 " -o " + dir + "/f8.csv --solved " + dir + "/f8.yaml");
  CHECK(ok.exit_code == 0);
  CHECK_THAT(ok.err, Catch::Contains("SOLVED"));
  CHECK(run_tool(tool("pathc") + " -q " + dir + "/f8.yaml").out ==
        qpath::read_text_file(dir + "/f8.csv"));
  // With --speed the fit and the solve alternate until both hold: tighter turns, the straights
  // solved again, still closed.
  const ToolResult fitted =
      run_tool(tool("pathc") + " " + source_path("paths/figure_eight_free.yaml") +
               " --speed 8 --solved " + dir + "/f8_8mps.yaml -o " + dir + "/f8_8mps.csv");
  CHECK(fitted.exit_code == 0);
  CHECK_THAT(fitted.err, Catch::Contains("FEASIBLE"));
  CHECK_THAT(fitted.err, Catch::Contains(": SOLVED"));
  CHECK(run_tool(tool("pathc") + " -q " + dir + "/f8_8mps.yaml").out ==
        qpath::read_text_file(dir + "/f8_8mps.csv"));
  const std::string far = qpath::read_text_file(source_path("paths/figure_eight_free.yaml")) +
                          "gates:\n  - {position_m: [1000, 0, -20]}\n";
  const ToolResult out_of_reach = run_tool(tool("pathc") + " - --no-output", far);
  CHECK(out_of_reach.exit_code == 1);
  CHECK_THAT(out_of_reach.err, Catch::Contains("NOT SOLVED"));
  CHECK_THAT(out_of_reach.err, Catch::Contains("furthest off: "));
  CHECK_THAT(out_of_reach.err, Catch::Contains("AT BOUND"));
  const ToolResult ill =
      run_tool(tool("pathc") + " - --no-output",
               "closed: true\ncommands:\n  - straight: {length_m: {free: [1, 50]}}\n"
               "  - turn: {angle_deg: 270}\n");
  CHECK(ill.exit_code == 2);
  CHECK_THAT(ill.err, Catch::Contains("<stdin>:1:9:"));
  std::filesystem::remove_all(dir);
}

TEST_CASE(
    "generate_path_from: the path from a command on equals the whole path, byte for byte, also "
    "in place (regenerate_path_from, regenerate_path); its end alone too") {
  // The solver's probes change one free value and generate from its command on; seeded random
  // values across the gate course's ranges, each command in turn, two steps (the search's and
  // the exact one), with and without inherited filter transients (omega_n differs by command).
  const qpath::Script base_script = script_file("paths/gate_course.yaml");
  std::mt19937 rng(20261217);
  for (const double step : {0.01, 0.05}) {
    qpath::GenerateOptions options;
    options.step_m = step;
    qpath::PathCheckpoints checkpoints;
    options.checkpoints = &checkpoints;
    qpath::Script script = base_script;
    for (std::size_t c = 1; c < script.commands.size(); ++c) {
      if (c % 4 == 0)
        script.commands[c].overrides.omega_n_1pm = 0.6 + 0.1 * static_cast<double>(c % 7);
    }
    const qpath::Path base = qpath::generate_path(script, options);
    REQUIRE(checkpoints.at_command.size() == script.commands.size());
    const qpath::PathCheckpoints base_checkpoints = checkpoints;
    int compared = 0;
    for (std::size_t c = 1; c < script.commands.size(); ++c) {
      for (const qpath::FreeRange& range : script.commands[c].free) {
        qpath::Script changed = script;
        std::uniform_real_distribution<double> value(range.min, range.max);
        qpath::set_free_value(changed.commands[c], range.key, value(rng));
        INFO("step " << step << ", command " << c << " " << range.key);
        qpath::PathCheckpoints whole_checkpoints, from_checkpoints;
        qpath::GenerateOptions whole_options = options, from_options = options;
        whole_options.checkpoints = &whole_checkpoints;
        from_options.checkpoints = &from_checkpoints;
        const qpath::Path whole = qpath::generate_path(changed, whole_options);
        const qpath::Path from =
            qpath::generate_path_from(changed, from_options, base, base_checkpoints, c);
        const auto check_same = [&](const qpath::Path& path,
                                    const qpath::PathCheckpoints& recorded) {
          REQUIRE(path.samples.size() == whole.samples.size());
          REQUIRE(path.commands.size() == whole.commands.size());
          std::size_t differing = 0;
          for (std::size_t i = 0; i < whole.samples.size(); ++i) {
            differing += qpath::path_row(path.samples[i]) != qpath::path_row(whole.samples[i]);
          }
          CHECK(differing == 0);
          for (std::size_t i = 0; i < whole.commands.size(); ++i) {
            CHECK(path.commands[i].l_start_m == whole.commands[i].l_start_m);
            CHECK(path.commands[i].l_end_m == whole.commands[i].l_end_m);
          }
          REQUIRE(recorded.at_command.size() == whole_checkpoints.at_command.size());
          for (std::size_t i = 0; i < recorded.at_command.size(); ++i) {
            CHECK(recorded.at_command[i].grid_index == whole_checkpoints.at_command[i].grid_index);
            CHECK(recorded.at_command[i].state.r_N == whole_checkpoints.at_command[i].state.r_N);
          }
        };
        check_same(from, from_checkpoints);
        // In place (the fit's passes): in the base's own memory, recording over its checkpoints.
        qpath::Path in_place = base;
        qpath::PathCheckpoints in_place_checkpoints = base_checkpoints;
        qpath::GenerateOptions in_place_options = options;
        in_place_options.checkpoints = &in_place_checkpoints;
        qpath::regenerate_path_from(changed, in_place_options, in_place, in_place_checkpoints, c);
        check_same(in_place, in_place_checkpoints);
        // Whole, in the memory of a path that held another script's (the closure's candidates).
        qpath::Path reused = base;
        qpath::PathCheckpoints reused_checkpoints = base_checkpoints;
        qpath::GenerateOptions reused_options = options;
        reused_options.checkpoints = &reused_checkpoints;
        qpath::regenerate_path(changed, reused_options, reused);
        check_same(reused, reused_checkpoints);
        // Checkpoints that are not the path's (its samples end before them): generated whole.
        qpath::Path stranger;
        stranger.commands = base.commands;
        qpath::PathCheckpoints stranger_checkpoints;
        qpath::GenerateOptions stranger_options = options;
        stranger_options.checkpoints = &stranger_checkpoints;
        qpath::regenerate_path_from(changed, stranger_options, stranger, base_checkpoints, c);
        check_same(stranger, stranger_checkpoints);
        // The change shows: the path differs from the base after the command's start.
        CHECK(whole.samples.back().r_N != base.samples.back().r_N);
        // The end alone, streamed from the checkpoint, is the whole path's last sample.
        const qpath::PathSample end =
            qpath::generate_path_end_from(changed, options, base, base_checkpoints, c);
        CHECK(qpath::path_row(end) == qpath::path_row(whole.samples.back()));
        // Every sample from the command on, streamed from the checkpoint (a fit's trial window),
        // is the whole path's, bit for bit.
        std::size_t at = static_cast<std::size_t>(base_checkpoints.at_command[c].grid_index);
        bool same = true;
        qpath::generate_path_streamed_from(
            changed, options, base, base_checkpoints, c,
            [&](std::span<const qpath::PathSample> chunk) {
              for (const qpath::PathSample& s : chunk) {
                same = same && at < whole.samples.size() &&
                       qpath::path_row(s) == qpath::path_row(whole.samples[at]);
                ++at;
              }
            },
            100);
        CHECK(same);
        CHECK(at == whole.samples.size());
        ++compared;
      }
    }
    CHECK(compared == 17);
  }
}

TEST_CASE(
    "close_path: closes a script opened by seeded changes, in place; the path and checkpoints it "
    "leaves are the closed script's, byte for byte") {
  std::mt19937 rng(20261224);
  std::uniform_real_distribution<double> longer(0.1, 2.0);
  int closed = 0;
  for (const char* file : {"paths/race_track.yaml", "paths/figure_eight.yaml"}) {
    const qpath::Script original = script_file(file);
    std::vector<int> turns;
    for (std::size_t i = 0; i < original.commands.size(); ++i) {
      if (std::holds_alternative<qpath::Turn>(original.commands[i].kind)) {
        turns.push_back(static_cast<int>(i));
      }
    }
    for (int trial = 0; trial < 4; ++trial) {
      qpath::Script script = original;
      // A straight longer (a different one each trial): the path no longer ends where it starts.
      std::size_t changed = 0;
      for (std::size_t i = 0, seen = 0; i < script.commands.size(); ++i) {
        if (auto* s = std::get_if<qpath::Straight>(&script.commands[i].kind)) {
          if (seen++ == static_cast<std::size_t>(trial) % 3) {
            s->length_m += longer(rng);
            changed = i;
            break;
          }
        }
      }
      INFO(file << ", trial " << trial << ", straight " << changed);
      const qpath::GenerateOptions options;
      qpath::PathCheckpoints checkpoints;
      qpath::GenerateOptions recorded = options;
      recorded.checkpoints = &checkpoints;
      qpath::Path path = qpath::generate_path(script, recorded);
      REQUIRE(qpath::closure_error(path).position_m > 0.05);
      const qpath::ClosureAdjustment result =
          qpath::close_path(script, turns, turns, options, path, checkpoints);
      CHECK(result.closed);
      closed += result.closed;
      CHECK(qpath::closure_error(path).position_m <= qpath::closure_tolerance_m(path.length_m()));
      // What it left is the closed script's own path and checkpoints.
      qpath::PathCheckpoints fresh;
      qpath::GenerateOptions fresh_options = options;
      fresh_options.checkpoints = &fresh;
      const qpath::Path whole = qpath::generate_path(script, fresh_options);
      REQUIRE(path.samples.size() == whole.samples.size());
      std::size_t differing = 0;
      for (std::size_t i = 0; i < whole.samples.size(); ++i) {
        differing += qpath::path_row(path.samples[i]) != qpath::path_row(whole.samples[i]);
      }
      CHECK(differing == 0);
      REQUIRE(checkpoints.at_command.size() == fresh.at_command.size());
      for (std::size_t i = 0; i < fresh.at_command.size(); ++i) {
        CHECK(checkpoints.at_command[i].grid_index == fresh.at_command[i].grid_index);
        CHECK(checkpoints.at_command[i].state.r_N == fresh.at_command[i].state.r_N);
      }
    }
  }
  CHECK(closed == 8);
}
