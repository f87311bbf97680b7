// pathsim components one at a time: gains from poles, thrust model and hedging (eq 19), plant
// derivatives (eq 12, 15), rate loop, wind, speed schedules, reference model (eq 18) and path
// kinematics (eq 3, 5, 8), cross-track projection.
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "qpath/io/csv/feasibility_csv.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/path/path_generator.hpp"
#include "qpath/sim/ndi_controller.hpp"
#include "qpath/sim/path_projection.hpp"
#include "qpath/sim/plant.hpp"
#include "qpath/sim/rate_loop.hpp"
#include "qpath/sim/reference_model.hpp"
#include "qpath/sim/rk4.hpp"
#include "qpath/sim/speed_schedule.hpp"
#include "qpath/sim/wind.hpp"
#include "qpath/sim/yaw.hpp"

using namespace qpath::sim;

namespace {

qpath::Path race_track() {
  return qpath::generate_path(
      qpath::load_script(std::string(QPATH_SOURCE_DIR) + "/paths/race_track.yaml"));
}

}  // namespace

TEST_CASE("error_gains: the polynomial has the designed roots", "[sim]") {
  const qpath::ErrorPoles poles;  // 1.7, 0.7, 1.6
  const ErrorGains g = error_gains(poles);
  const auto poly = [&](std::complex<double> s) {
    return s * s * s + g.c2 * s * s + g.c1 * s + g.c0;
  };
  const double wd = 1.7 * std::sqrt(1.0 - 0.49);
  CHECK(std::abs(poly(-1.6)) < 1e-12);
  CHECK(std::abs(poly({-0.7 * 1.7, wd})) < 1e-12);
  CHECK(g.c2 == Approx(1.6 + 2 * 0.7 * 1.7));
  CHECK(g.c0 == Approx(1.6 * 1.7 * 1.7));
}

TEST_CASE("ThrustModel: the extension saturates and reports what it delivers", "[sim]") {
  const qpath::Vehicle v;  // 0.2 .. 1
  ThrustModel thrust(v, 0.99, false);
  ThrustStep s = thrust.step(0.5, 0.01);  // 0.99 + 0.005 inside
  CHECK(!s.saturated);
  CHECK(s.delta_T_dot_est_1ps == 0.5);  // exactly: no hedging without saturation
  s = thrust.step(2.0, 0.01);           // would reach 1.015
  CHECK(s.saturated);
  CHECK(s.delta_T_end == 1.0);
  CHECK(s.delta_T_dot_est_1ps == Approx(0.5));
  s = thrust.step(2.0, 0.01);  // sitting at the limit: delivers nothing
  CHECK(s.saturated);
  CHECK(s.delta_T_dot_est_1ps == 0.0);
  s = thrust.step(-1.0, 0.01);  // away from the limit again
  CHECK(!s.saturated);
  ThrustModel low(v, 0.2, false);
  CHECK(low.step(-1.0, 0.01).delta_T_dot_est_1ps == 0.0);
  ThrustModel limited(v, 0.5, true);  // thrust_rate_max 5 /s
  s = limited.step(10.0, 0.01);
  CHECK(s.saturated);
  CHECK(s.delta_T_dot_est_1ps == Approx(5.0));
}

TEST_CASE("hedging_signal: eq 19 acts along the path tangent", "[sim]") {
  const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();
  // Level body, horizontal tangent: a thrust deficit does not act along the path.
  CHECK(hedging_signal(Eigen::Vector3d::UnitX(), level, 2.0, 0.0, -22.0) == 0.0);
  // Pitched forward 30 deg (nose down): z_B has a component -sin(30) along north... thrust
  // (along -z_B) then pushes north, so a deficit slows the progression: p_h > 0.
  const Eigen::Quaterniond pitched(
      Eigen::AngleAxisd(-30.0 * std::numbers::pi / 180.0, Eigen::Vector3d::UnitY()));
  const double p_h = hedging_signal(Eigen::Vector3d::UnitX(), pitched, 2.0, 0.0, -22.0);
  CHECK(p_h == Approx(0.5 * 2.0 * 22.0));
  CHECK(hedging_signal(Eigen::Vector3d::UnitX(), pitched, 2.0, 2.0, -22.0) == 0.0);
}

TEST_CASE("Plant: eq 12 and 15 with wind-relative drag, motor lag, rpm", "[sim]") {
  qpath::Vehicle v;
  const Plant plant(v);
  PlantState x = plant.hover({0, 0, -10}, 0.0);
  CHECK(plant.acceleration(x, Eigen::Vector3d::Zero()).norm() < 1e-12);
  x.v_N = {3.0, 0.0, 0.0};
  const Eigen::Vector3d wind(1.0, 2.0, 0.0);
  const Eigen::Vector3d a = plant.acceleration(x, wind);
  CHECK(a.x() == Approx(-2.0 * 2.0));
  CHECK(a.y() == Approx(2.0 * 2.0));
  PlantInput u;
  u.delta_T_cmd = 1.5;  // beyond the limit: the lag drives towards 1
  const PlantDerivative d = plant.derivative(x, u);
  CHECK(d.delta_T_dot == Approx((1.0 - x.delta_T) / 0.02));
  CHECK(plant.rpm(0.25) == Approx(3000.0));
  x.omega_B = {0.0, 0.0, 1.0};  // yaw: q_dot = 1/2 q o (0, omega)
  const PlantDerivative dq = plant.derivative(x, u);
  CHECK(dq.q_dot[2] == Approx(0.5));  // z component of coeffs (x, y, z, w)
  // The derivative with the acceleration given (the simulator's first RK4 stage) is the same.
  const PlantDerivative given = plant.derivative(x, u, plant.acceleration(x, u.wind_N));
  CHECK(given.v_dot == dq.v_dot);
  CHECK(given.q_dot == dq.q_dot);
  CHECK(given.delta_T_dot == dq.delta_T_dot);
}

TEST_CASE("rk4_step: one step of x' = x is the series of e^h to h^4, for any state type", "[sim]") {
  const auto f = [](double, double x) { return x; };
  const auto add = [](double x, double d, double h, bool) { return x + h * d; };
  for (const double h : {0.5, 0.1, 1e-3}) {
    const double series = 1.0 + h + h * h / 2.0 + h * h * h / 6.0 + h * h * h * h / 24.0;
    CHECK(qpath::sim::rk4_step(1.0, 0.0, h, f, add) == Approx(series).epsilon(1e-15));
    // With k1 given: the same step, bit for bit.
    CHECK(qpath::sim::rk4_step(1.0, f(0.0, 1.0), 0.0, h, f, add) ==
          qpath::sim::rk4_step(1.0, 0.0, h, f, add));
  }
}

TEST_CASE("RateLoop: PI gains from 40 rad/s and the body-rate limit", "[sim]") {
  const qpath::Vehicle v;  // 40 rad/s, zeta 1, limit 3.5 rad/s
  const RateLoop loop(v, 1.5);
  CHECK(loop.kp_1ps() == Approx(80.0));
  CHECK(loop.ki_1ps2() == Approx(1600.0));
  const Eigen::Vector3d limited = loop.limit({3.0, 4.0, 2.0});
  CHECK(std::hypot(limited.x(), limited.y()) == Approx(3.5));
  CHECK(limited.x() / limited.y() == Approx(0.75));
  CHECK(limited.z() == Approx(1.5));
  CHECK(loop.limited({3.0, 4.0, 0.0}));
  CHECK(!loop.limited({1.0, 1.0, 0.0}));
  // Step response of the closed linear loop settles on the command.
  RateLoopState s;
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  const Eigen::Vector3d cmd(1.0, -0.5, 0.2);
  for (int i = 0; i < 5000; ++i) {  // 0.5 s, Euler at 0.1 ms is plenty here
    const Eigen::Vector3d u = loop.angular_acceleration(s, cmd, w);
    s = RateLoop::add(s, RateLoop::derivative(cmd, w), 1e-4);
    w += 1e-4 * u;
  }
  CHECK((w - cmd).norm() < 1e-3);
}

TEST_CASE("WindModel: constant, 1-cos gusts and seeded turbulence", "[sim]") {
  WindConfig c;
  c.constant_N_mps = {1.0, 0.0, 0.0};
  c.gusts.push_back({2.0, 4.0, {0.0, 5.0, 0.0}});
  WindModel w(c);
  CHECK(w.at(1.0) == Eigen::Vector3d(1.0, 0.0, 0.0));
  CHECK(w.at(4.0).y() == Approx(5.0));  // peak in the middle
  CHECK(w.at(3.0).y() == Approx(2.5));
  CHECK(w.at(6.5).y() == 0.0);
  c.gusts.clear();
  c.constant_N_mps.setZero();
  c.turbulence = Turbulence{};
  c.turbulence->sigma_mps = 2.0;
  WindModel a(c), b(c);
  double sum2 = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    a.advance(0.01, 10.0);
    b.advance(0.01, 10.0);
    REQUIRE(a.at(0.0) == b.at(0.0));
    sum2 += a.at(0.0).squaredNorm();
  }
  // Stationary standard deviation sigma per axis (2000 s against a 5 s correlation time).
  CHECK(std::sqrt(sum2 / (3.0 * n)) == Approx(2.0).epsilon(0.1));
  RandomGenerator r1(42), r2(42), r3(43);
  CHECK(r1.uniform() == r2.uniform());
  CHECK(r1.uniform() != r3.uniform());
}

TEST_CASE("speed schedules: constant, steps in time, profile over arclength", "[sim]") {
  CHECK(commanded_speed(ConstantSpeed{7.0}, 3.0, 10.0) == 7.0);
  const SpeedSteps steps = parse_speed_steps("2:5, 10:12,20:0");
  CHECK(commanded_speed(steps, 1.0, 0.0) == 0.0);
  CHECK(commanded_speed(steps, 2.0, 0.0) == 5.0);
  CHECK(commanded_speed(steps, 15.0, 0.0) == 12.0);
  CHECK(commanded_speed(steps, 25.0, 0.0) == 0.0);
  CHECK_THROWS_AS(parse_speed_steps("2:5,1:3"), qpath::InputError);
  CHECK_THROWS_AS(parse_speed_steps("2:-5"), qpath::InputError);
  CHECK_THROWS_AS(parse_speed_steps("abc"), qpath::InputError);
  const qpath::SpeedProfile p =
      qpath::parse_speed_profile_csv("x,l_m,speed_mps\n0,0,5\n0,10,9\n0,20,9\n", "p");
  // (v^2 linear between the points, as pathcheck checks it and the trajectory flies it: half
  // way from 5 to 9 m/s is sqrt((25 + 81) / 2), not 7.)
  CHECK(commanded_speed(p, 0.0, 5.0) == Approx(std::sqrt(53.0)).epsilon(1e-15));
  CHECK(commanded_speed(p, 0.0, 2.5) == Approx(std::sqrt(25.0 + 56.0 / 4)).epsilon(1e-15));
  CHECK(commanded_speed(p, 0.0, 10.0) == 9.0);
  // No interval holds NaN: NaN out (both interpolations read past their arrays).
  CHECK(std::isnan(commanded_speed(p, 0.0, NAN)));
  CHECK(std::isnan(p.speed_at(NAN)));
  // It ends at 9 m/s: the stop rule brakes it over about 2 v / omega_v = 18 m, unplanned.
  CHECK_THAT(qpath::sim::profile_end_note(p, 1.0),
             Catch::Contains("ends at 9.000 m/s, not at rest") && Catch::Contains("18.0 m"));
  // Unplanned, a stop at rest is the stop rule's too; planned, it is followed.
  qpath::SpeedProfile to_rest = p;
  to_rest.speed_mps.back() = 0.0;
  CHECK_THAT(qpath::sim::profile_end_note(to_rest, 1.0),
             Catch::Contains("ends at rest but is not planned"));
  to_rest.accel_mps2 = {0.0, 0.0, 0.0};
  to_rest.jerk_mps3 = {0.0, 0.0, 0.0};
  CHECK(qpath::sim::profile_end_note(to_rest, 1.0).empty());
  CHECK_THAT(qpath::sim::profile_end_note(p, 1.0), Catch::Contains("--jerk-max J --end-speed 0"));
  CHECK(commanded_speed(p, 0.0, 50.0) == 9.0);
  CHECK(commanded_speed(p, 0.0, -1.0) == 5.0);
  try {
    qpath::parse_speed_profile_csv("l_m,speed_mps\n0,5\n0,6\n", "prof.csv");
    FAIL("expected an error");
  } catch (const qpath::InputError& e) {
    CHECK(std::string(e.what()).find("prof.csv:3") != std::string::npos);
  }
  CHECK_THROWS_AS(qpath::parse_speed_profile_csv("l,v\n0,5\n", "p"), qpath::InputError);
}

TEST_CASE("PathReferenceModel: eq 18 settles on the commanded speed and stops at the end",
          "[sim]") {
  PathReferenceModel model({1.0}, 1000.0);
  CHECK(model.jerk({10.0}, 0.0) == Approx(10.0));
  CHECK(model.jerk({10.0}, 4.0) == Approx(6.0));  // p_h slows the progression
  for (int i = 0; i < 2000; ++i) model.step({10.0}, 0.0, 0.01);
  CHECK(model.state().l_dot_mps == Approx(10.0).margin(1e-4));
  PathReferenceModel stop({1.0}, 50.0);
  for (int i = 0; i < 3000; ++i) stop.step({5.0}, 0.0, 0.01);
  CHECK(stop.state().arrived);
  CHECK(stop.state().l_m <= 50.0);
  CHECK(stop.state().l_m == Approx(50.0).margin(0.05));
  CHECK(stop.state().l_dot_mps < 0.05);
}

TEST_CASE("PathReferenceModel: the stop never runs the reference backwards (seeded)", "[sim]") {
  // Braking from speed and then gliding onto the end (a third-order loop that rings) used to
  // overshoot through zero speed: the reference ran back by up to 10 cm, l_dot down to -0.13 m/s.
  // From random speeds, bandwidths, ends, steps and slowing hedges, l_dot stays >= 0, l never
  // decreases nor passes the end, and the reference arrives. (Without hedge bounds, the paper's
  // loop, hedging may reverse the reference in flight: there only the stop is checked.)
  std::mt19937 random(20261224);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const double w = 0.3 + 2.7 * unit(random), speed = 0.5 + 14.5 * unit(random);
    const double end = 1.0 + 300.0 * unit(random), dt = 0.002 + 0.018 * unit(random);
    const double hedge = trial % 5 == 0 ? 0.0 : 5.0 * unit(random);  // slowing, m/s^3
    ReferenceModelConfig config;
    config.omega_v_radps = w;
    config.hedge_bounds = trial % 3 == 0   ? HedgeBounds::none  // (the paper's loop)
                          : trial % 3 == 1 ? HedgeBounds::within_command
                                           : HedgeBounds::forward;
    PathReferenceModel model(config, end);
    const bool bounded = config.hedge_bounds != HedgeBounds::none;
    double l_before = 0.0, lowest_speed = 0.0;
    const long steps = std::lround((3.0 * end / speed + 40.0 / w) / dt);  // (hedges slow it)
    long after = std::lround(5.0 / w / dt);  // steps after the arrival (pathsim's settle time)
    for (long k = 0; k < steps && after > 0; ++k) {
      if (model.state().arrived) --after;
      model.step({speed}, k % 50 < 5 ? hedge : 0.0, dt);
      if (bounded || model.state().stopping) {
        lowest_speed = std::min(lowest_speed, model.state().l_dot_mps);
        CHECK(model.state().l_m >= l_before);
      }
      l_before = model.state().l_m;
    }
    INFO("trial " << trial << ": w " << w << ", " << speed << " m/s, end " << end << " m, dt " << dt
                  << ", hedge " << hedge);
    CHECK(lowest_speed >= 0.0);
    // (An unbounded hedge that goes on pulsing at rest can hold the glide short of the end.)
    if (bounded || hedge == 0.0) CHECK(model.state().arrived);
    CHECK(model.state().l_m <= end);
  }
}

TEST_CASE("PathReferenceModel: at the end of a plan to rest it stays at rest", "[sim]") {
  // A plan to rest ends with the jerk arriving at its last row (up to J / 2 = 25.6 m/s^3 at
  // jerk 51): taken at the end, where the command is held, it pushed the vehicle on (0.91 m
  // cross-track at the flip loop's end instead of 0.076).
  const qpath::sim::SpeedCommand last_row{0.0, 0.0, 25.567, true};
  PathReferenceModel start({1.0}, 2.0);
  CHECK(start.jerk(last_row, 0.0) == 25.567);  // (away from the end it is taken)
  PathReferenceModel model({1.0}, 2.0);
  for (int k = 0; k < 100000 && model.state().l_m < 2.0; ++k) {
    model.step({1.0, 0.0, 0.0, true}, 0.0, 0.01);
  }
  REQUIRE(model.state().l_m == 2.0);
  CHECK(model.command_taken(last_row).jerk_mps3 == 0.0);
  CHECK(model.jerk(last_row, 0.0) == 0.0);
  for (int k = 0; k < 200; ++k) {
    model.step(last_row, 0.0, 0.01);
    REQUIRE(model.state().l_m == 2.0);
    REQUIRE(model.state().l_dot_mps == 0.0);
    REQUIRE(model.state().l_ddot_mps2 == 0.0);
  }
}

TEST_CASE("PathReferenceModel: a plan to rest that it stops short of is glided onto its end",
          "[sim]") {
  // Braking harder than the plan over its last centimetres, the reference came to rest 4.5 cm
  // short of the end while the plan still said 0.33 m/s and -1.24 m/s^2: eq 18's jerk there,
  // -2.15 m/s^3, held it at rest for good (an audit: 3600 s, did NOT reach the end).
  std::mt19937 random(2612);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    ReferenceModelConfig config;
    config.omega_v_radps = 0.5 + 2.5 * unit(random);
    const double end = 5.0;
    PathReferenceModel model(config, end);
    // Brought to rest short of the end by a hard braking command.
    for (int k = 0; k < 100000 && model.state().l_m < end - 1.0; ++k) {
      model.step({2.0, 0.0, 0.0, true}, 0.0, 0.002);
    }
    for (int k = 0; k < 100000 && !model.state().gliding; ++k) {
      model.step({0.5, -20.0, -50.0, true}, 0.0, 0.002);
    }
    INFO("trial " << trial << ": w " << config.omega_v_radps);
    REQUIRE(model.state().gliding);
    REQUIRE(model.state().l_m < end);
    // The plan's braking command goes on; the glide takes the reference to the end.
    const qpath::sim::SpeedCommand braking{0.2 + unit(random), -3.0 * unit(random),
                                           -10.0 * unit(random), true};
    for (int k = 0; k < 200000 && !model.state().arrived; ++k) {
      model.step(braking, 0.0, 0.002);
      REQUIRE(model.state().l_dot_mps >= 0.0);
    }
    CHECK(model.state().arrived);
    CHECK(model.state().l_m <= end);
  }
}

TEST_CASE("PathReferenceModel: a plan is followed from rest forward, its feed-forward once on it",
          "[sim]") {
  // A jerk-limited plan with a free start (the gate course for the racer: 16.9 m/s, braking at
  // -0.8 m/s^2 and -38 m/s^3 at l = 0) flown from rest: its acceleration and jerk as
  // feed-forward drove the reference backwards (l_dot down to -7.7 m/s; the flight never reached
  // the end). Seeded planned commands at a flying start, braking or not: from rest l_dot stays
  // >= 0 and reaches the plan's speed; from hover (a plan at rest) the plan's jerk is taken at
  // once.
  std::mt19937 random(20261225);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    ReferenceModelConfig config;
    config.omega_v_radps = 0.3 + 2.7 * unit(random);
    const qpath::sim::SpeedCommand plan{0.5 + 20.0 * unit(random), -3.0 + 6.0 * unit(random),
                                        -60.0 + 120.0 * unit(random), false, true};
    INFO("trial " << trial << ": w " << config.omega_v_radps << ", plan " << plan.speed_mps
                  << " m/s, " << plan.accel_mps2 << " m/s^2, " << plan.jerk_mps3 << " m/s^3");
    PathReferenceModel model(config, 1e9);
    double lowest_speed = 0.0;
    for (int k = 0; k < 20000 && !model.state().on_plan; ++k) {
      model.step(plan, 0.0, 0.005);
      lowest_speed = std::min(lowest_speed, model.state().l_dot_mps);
    }
    CHECK(lowest_speed >= 0.0);
    REQUIRE(model.state().on_plan);
    CHECK(model.state().l_dot_mps >= qpath::sim::kOnPlanShare * plan.speed_mps);
    // On the plan, its acceleration and jerk are the feed-forward (eq 18's terms beside them);
    // braking, they are taken at the reference's own speed (r = l_dot / v_des >= 0.99 here).
    const ReferenceState& x = model.state();
    const double w = config.omega_v_radps;
    const qpath::sim::SpeedCommand own = qpath::sim::braking_at_own_speed(plan, x.l_dot_mps);
    CHECK(model.jerk(plan, 0.0) == Approx(own.jerk_mps3 + w * w * (plan.speed_mps - x.l_dot_mps) +
                                          2.0 * w * (own.accel_mps2 - x.l_ddot_mps2)));
    const double r = x.l_dot_mps / plan.speed_mps;
    CHECK(own.accel_mps2 ==
          (plan.accel_mps2 < 0.0 && r < 1.0 ? plan.accel_mps2 * r : plan.accel_mps2));
    CHECK(std::abs(own.jerk_mps3 - plan.jerk_mps3) <= 0.02 * std::abs(plan.jerk_mps3));
  }
  PathReferenceModel hover({1.0}, 1e9);
  CHECK(hover.jerk({0.0, 0.0, 3.0, false}, 0.0) == 3.0);  // (a plan from hover: its jerk at once)
  hover.step({0.0, 0.0, 3.0, false}, 0.0, 0.01);
  CHECK(hover.state().on_plan);
  PathReferenceModel flying({1.0}, 1e9);
  CHECK(flying.jerk({16.9, -0.8, -38.0, false, true}, 0.0) == Approx(16.9));  // (eq 18 alone)
  // (The preview's limit caps at once; from rest, its braking at the reference's own speed is
  // none: eq 18 alone. It took the full braking, -22.7 m/s^3, backwards.)
  CHECK(flying.jerk({16.9, -0.8, -38.0, false, false}, 0.0) == Approx(16.9));
  // Half the planned speed: half its braking, a quarter of its jerk.
  const qpath::sim::SpeedCommand taken =
      qpath::sim::braking_at_own_speed({16.9, -0.8, -38.0, false, false}, 8.45);
  CHECK(taken.accel_mps2 == Approx(-0.4));
  CHECK(taken.jerk_mps3 == Approx(-9.5));
  CHECK(qpath::sim::braking_at_own_speed({16.9, 0.8, -38.0, false, false}, 8.45).accel_mps2 == 0.8);
  CHECK(qpath::sim::braking_at_own_speed({16.9, -0.8, -38.0, false, false}, 17.0).jerk_mps3 ==
        -38.0);
  // (A planned speed of 0 has no ratio: unchanged, where 0 / 0 gave NaN.)
  const qpath::sim::SpeedCommand at_rest =
      qpath::sim::braking_at_own_speed({0.0, -0.5, 3.0, true, false}, -1e-3);
  CHECK(at_rest.accel_mps2 == -0.5);
  CHECK(at_rest.jerk_mps3 == 3.0);
}

TEST_CASE("path_reference: eq 3, 5, 8 in a steady turn", "[sim]") {
  const qpath::Path path = race_track();
  const double l = 30.0 + 47.12 / 2.0;  // middle of the first turn: k1 = 1/15 settled
  const TrajectoryPoint p = path_reference(path, l, 10.0, 0.0, 0.0);
  CHECK(p.v_N.norm() == Approx(10.0));
  CHECK(p.a_N.norm() == Approx(100.0 / 15.0).epsilon(1e-3));
  CHECK(p.a_N.dot(p.v_N) == Approx(0.0).margin(1e-9));
  // Steady circle: j = -|k|^2 l_dot^3 T.
  CHECK(p.j_N.dot(p.T_N) == Approx(-1000.0 / 225.0).epsilon(1e-3));
  CHECK(wrap_arclength(path, path.length_m() + 3.0) == Approx(3.0));
}

TEST_CASE("PathProjector: distance to the closest path point", "[sim]") {
  const qpath::Path path = race_track();
  PathProjector projector(path);
  // Start of the track: r(0) = (0, 0, -10), heading north; 1 m east of it (inside of a right
  // turn is east, so the closest point stays at l = 0).
  Projection p = projector.project({0.0, 1.0, -10.0}, 0.0);
  CHECK(p.distance_m == Approx(1.0).margin(1e-9));
  CHECK(p.l_m == Approx(0.0).margin(1e-6));
  // Following along: 10 m up the straight, 0.5 m above.
  p = projector.project({10.0, 0.0, -10.5}, 9.0);
  CHECK(p.distance_m == Approx(0.5).margin(1e-9));
  CHECK(p.l_m == Approx(10.0).margin(1e-6));
  // Across the wrap of the closed path: 1 m before the end of the lap.
  p = projector.project({-1.0, 0.3, -10.0}, path.length_m() - 1.0);
  CHECK(p.distance_m == Approx(0.3).margin(1e-6));
  CHECK(p.l_m == Approx(path.length_m() - 1.0).margin(1e-3));
  // Against brute force at points well off the path, with a hint near them (the search is local:
  // it follows the vehicle, it does not look across the whole track).
  const std::pair<Eigen::Vector3d, double> cases[] = {{{35.0, 10.0, -12.0}, 60.0},
                                                      {{-5.0, 25.0, -9.0}, 100.0}};
  for (const auto& [r, hint] : cases) {
    double best = 1e9;
    for (const auto& s : path.samples) best = std::min(best, (s.r_N - r).norm());
    PathProjector fresh(path);
    const Projection q = fresh.project(r, hint);
    CHECK(q.distance_m <= best + 1e-9);
    CHECK(q.distance_m > best - 1e-3);
  }
}

TEST_CASE("nearer_by_root: the comparison of the rounded roots, near ties included", "[sim]") {
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> exponent(-1074, 1023), ulps(0, 63);
  std::vector<double> anchors = {
      0.0, std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::min(),
      1.0, std::numeric_limits<double>::max(),        INFINITY,
      NAN};
  for (int i = 0; i < 20000; ++i) anchors.push_back(std::ldexp(unit(rng), exponent(rng)));
  for (const double best2 : anchors) {
    // Points up to 63 ulps below and above best2 (where the roots may round to the same
    // double), at and next to the threshold of the quick answer, and far below.
    double below = best2, above = best2;
    const int steps = ulps(rng);
    for (int k = 0; k < steps; ++k) {
      below = std::nextafter(below, 0.0);
      above = std::nextafter(above, INFINITY);
    }
    const double threshold = best2 * (1.0 - 0x1p-48);
    for (const double d2 : {best2, below, above, threshold, std::nextafter(threshold, 0.0),
                            std::nextafter(threshold, INFINITY), best2 * 0.5, 0.0}) {
      INFO("d2 = " << d2 << ", best2 = " << best2);
      REQUIRE(nearer_by_root(d2, best2) == (std::sqrt(d2) < std::sqrt(best2)));
    }
  }
}

TEST_CASE("yaw modes: zero rate, or align body x with the path", "[sim]") {
  CHECK(parse_yaw_mode("align") == YawMode::kAlignWithPath);
  CHECK(!parse_yaw_mode("north"));
  CHECK(yaw_mode_name(YawMode::kZeroRate) == "zero");
  YawConfig c;
  CHECK(yaw_rate_command(c, Eigen::Quaterniond::Identity(), Eigen::Vector3d::UnitY()) == 0.0);
  c.mode = YawMode::kAlignWithPath;
  const double r = yaw_rate_command(c, Eigen::Quaterniond::Identity(), {1.0, 0.1, 0.0});
  CHECK(r == Approx(2.0 * std::atan(0.1)));
  CHECK(yaw_rate_command(c, Eigen::Quaterniond::Identity(), Eigen::Vector3d::UnitY()) ==
        Approx(1.5));  // limited
  CHECK(yaw_rate_command(c, Eigen::Quaterniond::Identity(), Eigen::Vector3d::UnitZ()) == 0.0);
}
