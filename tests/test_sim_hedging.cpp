// Beyond the paper's loop: hedging every limit (sim/hedging.hpp), the reference that hedging
// never carries past the commanded speed (PathReferenceModel::applied_hedge), the controller's
// motor model and wind estimator (sim/wind_estimator.hpp); then the closed-loop figures they are
// for. Figures are printed (WARN) so that ctest -V shows them.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/path/path_generator.hpp"
#include "qpath/sim/hedging.hpp"
#include "qpath/sim/ndi_controller.hpp"
#include "qpath/sim/plant.hpp"
#include "qpath/sim/reference_model.hpp"
#include "qpath/sim/simulator.hpp"
#include "qpath/sim/wind_estimator.hpp"
#include "qpath/source_location.hpp"

namespace {

using namespace qpath::sim;

qpath::Path load(const std::string& relative) {
  return qpath::generate_path(qpath::load_script(std::string(QPATH_SOURCE_DIR) + "/" + relative));
}

Eigen::Quaterniond random_attitude(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
}

SimSummary fly(const std::string& path, double speed, const SimConfig& base) {
  SimConfig config = base;
  config.speed = ConstantSpeed{speed};
  return simulate(load(path), qpath::Vehicle{}, config);
}

}  // namespace

TEST_CASE("pseudo_control_hedge: eq 14 backwards, along the tangent, for each limit", "[sim]") {
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Quaterniond q = random_attitude(rng);
    const Eigen::Vector3d T = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    HedgeInputs in;
    in.p_cmd_radps = u(rng), in.q_cmd_radps = u(rng);
    in.p_radps = u(rng), in.q_radps = u(rng);
    in.delta_T = 0.2 + 0.8 * std::abs(u(rng)) / 3.0;
    in.delta_T_dot_cmd_1ps = u(rng), in.delta_T_dot_extension_1ps = u(rng);
    in.delta_T_dot_motor_1ps = u(rng);
    const double a_z = -22.0;
    // Thrust alone is eq 19, bit for bit.
    CHECK(pseudo_control_hedge({true, false, false, 1.0}, in, T, q, a_z) ==
          hedging_signal(T, q, in.delta_T_dot_cmd_1ps, in.delta_T_dot_extension_1ps, a_z));
    // The rates' deficit: nu_B = a_z delta_T (q, -p, 0) of what the limit took, rotated into N.
    const Eigen::Matrix3d R = q.toRotationMatrix();
    const Eigen::Vector3d nu_B(a_z * in.delta_T * (in.q_cmd_radps - in.q_radps),
                               -a_z * in.delta_T * (in.p_cmd_radps - in.p_radps), 0.0);
    CHECK(pseudo_control_hedge({false, true, false, 1.0}, in, T, q, a_z) ==
          Approx(T.dot(R * nu_B)).margin(1e-12));
    // The motor's: what the extension delivers minus what the motors do, along z_B.
    CHECK(pseudo_control_hedge({false, false, true, 1.0}, in, T, q, a_z) ==
          Approx(T.dot(R.col(2)) * a_z * (in.delta_T_dot_extension_1ps - in.delta_T_dot_motor_1ps))
              .margin(1e-12));
    // All together: the sum; nothing selected: nothing.
    CHECK(pseudo_control_hedge({true, true, true, 1.0}, in, T, q, a_z) ==
          Approx(pseudo_control_hedge({true, false, false, 1.0}, in, T, q, a_z) +
                 pseudo_control_hedge({false, true, false, 1.0}, in, T, q, a_z) +
                 pseudo_control_hedge({false, false, true, 1.0}, in, T, q, a_z))
              .margin(1e-9));
    CHECK(pseudo_control_hedge({false, false, false, 1.0}, in, T, q, a_z) == 0.0);
    // The gain K: the limits' slowing hedge K times, their speed-up and the motor's once.
    const double K = 1.0 + 9.0 * std::abs(u(rng)) / 3.0;
    const double limits = pseudo_control_hedge({true, true, false, 1.0}, in, T, q, a_z);
    const double motor = pseudo_control_hedge({false, false, true, 1.0}, in, T, q, a_z);
    CHECK(pseudo_control_hedge({true, true, true, K}, in, T, q, a_z) ==
          Approx((limits > 0.0 ? K * limits : limits) + motor).margin(1e-9));
  }
  // A level body flying north that cannot pitch up as fast as asked: the missing jerk is
  // a_z delta_T dq x_B = -11 x_B, backwards along the path: a speed-up (p_h < 0).
  HedgeInputs in;
  in.q_cmd_radps = 1.0;
  in.delta_T = 0.5;
  CHECK(pseudo_control_hedge({false, true, false, 1.0}, in, Eigen::Vector3d::UnitX(),
                             Eigen::Quaterniond::Identity(), -22.0) == Approx(-11.0));
  // A speed-up is not multiplied by the gain; the default gain is 4, the paper's loop's 1.
  CHECK(pseudo_control_hedge({false, true, false, 4.0}, in, Eigen::Vector3d::UnitX(),
                             Eigen::Quaterniond::Identity(), -22.0) == Approx(-11.0));
  in.q_cmd_radps = -1.0;
  CHECK(pseudo_control_hedge({false, true, false, 4.0}, in, Eigen::Vector3d::UnitX(),
                             Eigen::Quaterniond::Identity(), -22.0) == Approx(44.0));
  CHECK(HedgingConfig{}.gain == 4.0);
  CHECK(paper_loop_config().hedging.gain == 1.0);
}

TEST_CASE("parse_hedging: thrust, rates, motor or none", "[sim]") {
  const HedgingConfig all = parse_hedging("motor,thrust,rates");
  CHECK((all.thrust && all.body_rates && all.motor_lag));
  const HedgingConfig thrust = parse_hedging("thrust");
  CHECK((thrust.thrust && !thrust.body_rates && !thrust.motor_lag));
  const HedgingConfig none = parse_hedging("none");
  CHECK((!none.thrust && !none.body_rates && !none.motor_lag));
  for (const char* bad : {"", "thrust,thrust", "wings", "thrust,", ",rates", "none,thrust"}) {
    INFO(bad);
    CHECK_THROWS_AS(parse_hedging(bad), qpath::InputError);
  }
}

TEST_CASE("applied_hedge: hedging never carries the reference past the command, nor backwards",
          "[sim]") {
  std::mt19937_64 rng(1616);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double closest = 1e9, slowest = 1e9;
  for (int trial = 0; trial < 100; ++trial) {
    ReferenceModelConfig config;
    config.omega_v_radps = 0.3 + 3.0 * u(rng);
    const double v = 1.0 + 15.0 * u(rng);
    PathReferenceModel one_sided(config, 1e9);
    config.hedge_bounds = HedgeBounds::forward;
    PathReferenceModel two_sided(config, 1e9);
    // Adversarial hedging: strongly negative (speed up) or strongly positive (slow down), in runs.
    const double slow_share = trial % 2 ? 0.1 : 0.9;
    double max_one = 0.0, max_two = 0.0, min_one = 1e9, min_two = 1e9;
    for (int k = 0; k < 20000; ++k) {
      // (The slowing runs start once the reference is at speed, after 20 s.)
      const bool hedging = slow_share < 0.5 || k >= 10000;
      const double p_h = !hedging ? 0.0 : u(rng) < slow_share ? 300.0 * u(rng) : -40.0 * u(rng);
      const SpeedCommand command{v};
      // The hedge taken has the sign of the one given and is never larger.
      const double taken = one_sided.applied_hedge(command, p_h);
      REQUIRE(taken >= std::min(p_h, 0.0));
      REQUIRE(taken <= std::max(p_h, 0.0));
      one_sided.step(command, p_h, 0.002);
      two_sided.step(command, p_h, 0.002);
      max_one = std::max(max_one, one_sided.state().l_dot_mps);
      max_two = std::max(max_two, two_sided.state().l_dot_mps);
      min_one = std::min(min_one, one_sided.state().l_dot_mps);
      min_two = std::min(min_two, two_sided.state().l_dot_mps);
    }
    REQUIRE(max_one <= v * (1.0 + 1e-9));
    REQUIRE(min_one >= -1e-9 * v);
    REQUIRE(min_two >= -1e-9 * v);  // two-sided too: never backwards
    if (slow_share < 0.5) {
      CHECK(max_two > v);  // two-sided: the same signals speed it up past the command
      closest = std::min(closest, (v - max_one) / v);
    } else {
      slowest = std::min(slowest, one_sided.state().l_dot_mps / v);
    }
  }
  WARN("one-sided reference: the closest approach to the commanded speed (relative) "
       << closest << "; under slowing hedges the lowest speed " << slowest << " of the command");
  CHECK(closest < 0.05);  // the command is still reached
  CHECK(slowest < 0.1);   // and hedging still brings it nearly to a stop
}

TEST_CASE("ThrustModel: the motor model is the exact first-order lag of the commanded ramp",
          "[sim]") {
  qpath::Vehicle v;  // tau 0.02 s
  ThrustModel thrust(v, 0.45, true);
  double motor = 0.45;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> rate(-6.0, 6.0);
  for (int k = 0; k < 200; ++k) {
    const double dt = 0.002;
    const ThrustStep s = thrust.step(rate(rng), dt);
    // Reference: 2000 RK4 substeps of x' = (u(t) - x) / tau with u the step's ramp.
    const int n = 2000;
    const double h = dt / n;
    const auto f = [&](double tau, double x) {
      return (s.delta_T_start + s.delta_T_dot_est_1ps * tau - x) / v.motor_time_constant_s;
    };
    const double start = motor;
    for (int i = 0; i < n; ++i) {
      const double a = i * h;
      const double k1 = f(a, motor), k2 = f(a + h / 2, motor + h / 2 * k1);
      const double k3 = f(a + h / 2, motor + h / 2 * k2), k4 = f(a + h, motor + h * k3);
      motor += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    REQUIRE(thrust.motor_delta_T() == Approx(motor).margin(1e-12));
    REQUIRE(s.delta_T_dot_motor_1ps == Approx((motor - start) / dt).margin(1e-8));
  }
  // A long steady ramp: the motors follow at the ramp's rate, tau behind.
  ThrustModel ramp(v, 0.3, false);
  ThrustStep s;
  for (int k = 0; k < 300; ++k) s = ramp.step(1.0, 0.002);  // 30 tau, to 0.9
  CHECK(s.delta_T_dot_motor_1ps == Approx(1.0).margin(1e-6));
  CHECK(ramp.delta_T() - ramp.motor_delta_T() == Approx(v.motor_time_constant_s).margin(1e-6));
}

TEST_CASE("WindEstimator: the drag model solved for the wind, filtered at its bandwidth", "[sim]") {
  qpath::Vehicle v;
  const Plant plant(v);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int trial = 0; trial < 50; ++trial) {
    PlantState x;
    x.q_NB = random_attitude(rng);
    x.v_N = {u(rng), u(rng), u(rng)};
    x.delta_T = 0.2 + 0.8 * (u(rng) + 5.0) / 10.0;
    const Eigen::Vector3d wind(u(rng), u(rng), u(rng));
    const Eigen::Vector3d a = plant.acceleration(x, wind);
    WindEstimator estimator(v);
    const double dt = 0.002;
    const WindEstimate& first = estimator.step(x.v_N, a, x.q_NB, x.delta_T, dt);
    const double gain = 1.0 - std::exp(-v.wind_estimator_radps * dt);
    REQUIRE((first.wind_N - gain * wind).norm() < 1e-9);
    REQUIRE((first.wind_dot_N - gain * wind / dt).norm() < 1e-6);
    for (int k = 0; k < 1000; ++k) estimator.step(x.v_N, a, x.q_NB, x.delta_T, dt);  // 2 s
    REQUIRE((estimator.estimate().wind_N - wind).norm() < 1e-7 * (1.0 + wind.norm()));
  }
  // A vehicle without drag feels no wind; a bandwidth of 0 is no estimator.
  qpath::Vehicle no_drag = v;
  no_drag.c_d_1ps = 0.0;
  WindEstimator none(no_drag);
  CHECK(none.step({1, 2, 3}, {4, 5, 6}, Eigen::Quaterniond::Identity(), 0.5, 0.002).wind_N ==
        Eigen::Vector3d::Zero());
  qpath::Vehicle off = v;
  off.wind_estimator_radps = 0.0;
  WindEstimator zero(off);
  CHECK(zero.step({1, 2, 3}, {4, 5, 6}, Eigen::Quaterniond::Identity(), 0.5, 0.002).wind_N ==
        Eigen::Vector3d::Zero());
}

TEST_CASE("simulate: the wind estimator keeps the race track at 12 m/s in gusts and wind",
          "[sim]") {
  SimConfig with, without;
  without.wind_estimator = false;
  // The east gust that costs the paper's loop 2.7 m.
  with.wind.gusts = without.wind.gusts = {Gust{10.0, 3.0, {0.0, 5.0, 0.0}}};
  const SimSummary gust_on = fly("paths/race_track.yaml", 12.0, with);
  const SimSummary gust_off = fly("paths/race_track.yaml", 12.0, without);
  WARN("race track 12 m/s, 5 m/s east 1-cos gust at 10 s over 3 s: max cross-track "
       << gust_on.max_cross_track_m << " m with the estimator, " << gust_off.max_cross_track_m
       << " m without");
  CHECK(gust_on.max_cross_track_m <= 1.5);
  CHECK(gust_off.max_cross_track_m > 2.0);
  CHECK(gust_on.reached_end);
  // A constant 3 m/s wind, north and east.
  for (const Eigen::Vector3d& w : {Eigen::Vector3d(3, 0, 0), Eigen::Vector3d(0, 3, 0)}) {
    with.wind.gusts.clear();
    without.wind.gusts.clear();
    with.wind.constant_N_mps = without.wind.constant_N_mps = w;
    const SimSummary on = fly("paths/race_track.yaml", 12.0, with);
    const SimSummary off = fly("paths/race_track.yaml", 12.0, without);
    WARN("race track 12 m/s, constant wind " << w.transpose() << " m/s: max cross-track "
                                             << on.max_cross_track_m << " m with the estimator, "
                                             << off.max_cross_track_m << " m without");
    CHECK(on.max_cross_track_m < 0.9);
    CHECK(on.max_cross_track_m < 0.35 * off.max_cross_track_m);
  }
  // Turbulence (1 m/s Gauss-Markov) at 6 m/s.
  Turbulence turbulence;
  turbulence.seed = 5;
  with.wind.constant_N_mps = without.wind.constant_N_mps = Eigen::Vector3d::Zero();
  with.wind.turbulence = without.wind.turbulence = turbulence;
  const SimSummary turb_on = fly("paths/race_track.yaml", 6.0, with);
  const SimSummary turb_off = fly("paths/race_track.yaml", 6.0, without);
  WARN("race track 6 m/s, 1 m/s turbulence: max cross-track "
       << turb_on.max_cross_track_m << " m with the estimator, " << turb_off.max_cross_track_m
       << " m without");
  CHECK(turb_on.max_cross_track_m < 0.25 * turb_off.max_cross_track_m);
}

TEST_CASE("simulate: today's loop keeps the paper's race-track figures in still air", "[sim]") {
  const SimSummary today = fly("paths/race_track.yaml", 12.0, SimConfig{});
  const SimSummary paper = fly("paths/race_track.yaml", 12.0, paper_loop_config());
  WARN("race track 12 m/s, PCH: max cross-track " << today.max_cross_track_m << " m today, "
                                                  << paper.max_cross_track_m
                                                  << " m in the paper's loop");
  CHECK(today.max_cross_track_m <= paper.max_cross_track_m + 1e-3);
  CHECK(today.max_cross_track_m < 0.5);
}

TEST_CASE("simulate: the reference never exceeds the commanded speed unless two-sided", "[sim]") {
  std::mt19937_64 rng(1717);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::vector<std::string> paths = {"paths/vertical_loop.yaml", "paths/mixed_3d.yaml",
                                          "paths/flip_loop.yaml", "paths/race_track.yaml"};
  for (int trial = 0; trial < 8; ++trial) {
    const std::string& path = paths[trial % paths.size()];
    const double speed = 4.0 + 8.0 * u(rng);
    SimConfig config;
    config.wind.constant_N_mps = Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, 0.0) * 4.0;
    config.hedging = HedgingConfig{true, u(rng) < 0.5, u(rng) < 0.5};
    const SimSummary s = fly(path, speed, config);
    INFO(path << " at " << speed << " m/s");
    CHECK(s.max_reference_speed_mps <= speed * (1.0 + 1e-9));
  }
  // Over the top of a loop the thrust is at its minimum: two-sided hedging speeds up past it.
  SimConfig two_sided;
  two_sided.reference.hedge_bounds = HedgeBounds::forward;
  CHECK(fly("paths/vertical_loop.yaml", 6.0, two_sided).max_reference_speed_mps > 6.2);
  CHECK(fly("paths/vertical_loop.yaml", 6.0, SimConfig{}).max_reference_speed_mps <= 6.0);
}

TEST_CASE("simulate: the tight flip loop with every limit hedged", "[sim]") {
  // R 2.5 m, c_d 2, 6 m/s commanded, the hummingbird: the body-rate limit binds over the top.
  for (const char* hedge : {"thrust", "thrust,rates", "thrust,motor", "thrust,rates,motor"}) {
    SimConfig config;
    config.hedging = parse_hedging(hedge);
    const SimSummary s = fly("paths/flip_loop.yaml", 6.0, config);
    WARN("tight flip loop at 6 m/s, hedging " << hedge << ": max cross-track "
                                              << s.max_cross_track_m << " m, rates limited "
                                              << 100 * s.rate_limited_share << " %");
    CHECK(s.reached_end);
    CHECK(s.rate_limited_share > 0.01);
    CHECK(s.max_cross_track_m < 1.2);
  }
}
