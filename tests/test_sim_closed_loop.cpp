// pathsim closed loop: hover and level flight, the designed error dynamics, PCH on/off without
// saturation, the paper's race-track result (Fig. 3, 4), gusts, laps, stopping at the end,
// determinism. Figures are printed (WARN) so that ctest -V shows them.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "qpath/feasibility/speed_profile.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/io/yaml/vehicle_yaml.hpp"
#include "qpath/path/path_generator.hpp"
#include "qpath/sim/simulator.hpp"

namespace {

using qpath::sim::SimConfig;
using qpath::sim::SimSample;
using qpath::sim::SimSummary;

qpath::Path load(const std::string& relative) {
  return qpath::generate_path(qpath::load_script(std::string(QPATH_SOURCE_DIR) + "/" + relative));
}

struct Run {
  SimSummary summary;
  std::vector<SimSample> samples;
};

Run fly(const qpath::Path& path, const qpath::Vehicle& vehicle, const SimConfig& config) {
  Run run;
  run.summary = qpath::sim::simulate(path, vehicle, config,
                                     [&](const SimSample& s) { run.samples.push_back(s); });
  return run;
}

// The 1 - cos gusts of about 5 m/s used on the race track (lateral, head, tail and vertical).
std::vector<qpath::sim::Gust> race_track_gusts() {
  using qpath::sim::Gust;
  return {Gust{4.0, 2.0, {0.0, 5.0, 0.0}}, Gust{9.0, 2.0, {-5.0, 0.0, 0.0}},
          Gust{14.0, 3.0, {0.0, -5.0, 0.0}}, Gust{19.0, 2.0, {5.0, 0.0, 0.0}},
          Gust{24.0, 2.0, {0.0, 0.0, 3.0}}};
}

// Unit initial-condition response of (s + p)(s^2 + 2 zeta w s + w^2): h(0) = 1, h' = h'' = 0.
double pole_response(const qpath::ErrorPoles& poles, double t) {
  const double p = poles.real_radps, s = poles.zeta * poles.omega_radps;
  const double wd = poles.omega_radps * std::sqrt(1.0 - poles.zeta * poles.zeta);
  Eigen::Matrix3d m;
  m << 1.0, 1.0, 0.0, -p, -s, wd, p * p, s * s - wd * wd, -2.0 * s * wd;
  const Eigen::Vector3d c = m.colPivHouseholderQr().solve(Eigen::Vector3d(1.0, 0.0, 0.0));
  return c[0] * std::exp(-p * t) +
         std::exp(-s * t) * (c[1] * std::cos(wd * t) + c[2] * std::sin(wd * t));
}

}  // namespace

TEST_CASE("simulate: hover holds delta_T = g / |a_z| at r(0)", "[sim]") {
  const qpath::Path path = load("tests/data/sim_straight.yaml");
  const qpath::Vehicle vehicle;
  SimConfig config;
  config.speed = qpath::sim::ConstantSpeed{0.0};
  config.duration_s = 5.0;
  const Run run = fly(path, vehicle, config);
  const SimSample& last = run.samples.back();
  CHECK(last.t_s == Approx(5.0));
  CHECK(last.delta_T == Approx(vehicle.gravity_mps2 / 22.0).margin(1e-9));
  CHECK((last.r_N - path.samples.front().r_N).norm() < 1e-9);
  CHECK(run.summary.max_cross_track_m < 1e-9);
  CHECK(run.summary.saturated_share == 0.0);
}

TEST_CASE("simulate: level flight converges to delta_T = sqrt((c_d V)^2 + g^2) / |a_z|", "[sim]") {
  const qpath::Path path = load("tests/data/sim_straight.yaml");
  const qpath::Vehicle vehicle;  // c_d = 2, a_z = -22
  for (const double speed : {5.0, 9.0}) {
    SECTION("V = " + std::to_string(speed)) {
      SimConfig config;
      config.speed = qpath::sim::ConstantSpeed{speed};
      config.duration_s = 20.0;
      const Run run = fly(path, vehicle, config);
      const SimSample& last = run.samples.back();
      const double g = vehicle.gravity_mps2, c_d = vehicle.c_d_1ps;
      const double expected = std::hypot(c_d * speed, g) / 22.0;
      WARN("level flight at " << speed << " m/s: delta_T = " << last.delta_T << ", expected "
                              << expected);
      CHECK(last.v_N.norm() == Approx(speed).margin(1e-3));
      CHECK(last.delta_T == Approx(expected).margin(1e-4));
      CHECK(last.delta_T_cmd == Approx(expected).margin(1e-4));
      // Body z along -t_hat with t = a - g + c_d v (a = 0): thrust along -z_B.
      const Eigen::Vector3d t_N = Eigen::Vector3d(c_d * speed, 0.0, -g);
      const Eigen::Vector3d z_B = last.q_NB * Eigen::Vector3d::UnitZ();
      CHECK(z_B.dot(-t_N.normalized()) > std::cos(0.05 * M_PI / 180.0));
      CHECK(last.cross_track_m < 1e-4);
      CHECK(run.summary.saturated_share == 0.0);
    }
  }
}

TEST_CASE("simulate: a small position offset decays as the designed poles say", "[sim]") {
  const qpath::Path path = load("tests/data/sim_straight.yaml");
  const qpath::Vehicle vehicle;  // poles 1.7 rad/s, zeta 0.7; 1.6 rad/s
  SimConfig config;
  config.speed = qpath::sim::ConstantSpeed{0.0};
  config.duration_s = 8.0;
  config.log_rate_hz = 50.0;
  config.initial_offset_N = Eigen::Vector3d(0.5, -0.4, 0.3);
  const Run run = fly(path, vehicle, config);
  const Eigen::Vector3d e0 = -config.initial_offset_N;
  qpath::ErrorPoles wrong = vehicle.poles;
  wrong.omega_radps = 1.5;
  double max_deviation = 0.0, max_deviation_wrong = 0.0;
  for (const SimSample& s : run.samples) {
    const Eigen::Vector3d e = s.reference.r_N - s.r_N;
    const double h = pole_response(vehicle.poles, s.t_s);
    const double h_wrong = pole_response(wrong, s.t_s);
    for (int i = 0; i < 3; ++i) {
      max_deviation = std::max(max_deviation, std::abs(e[i] / e0[i] - h));
      max_deviation_wrong = std::max(max_deviation_wrong, std::abs(e[i] / e0[i] - h_wrong));
    }
  }
  WARN("offset decay: max |e/e0 - h(t)| = " << max_deviation << " (designed poles), "
                                            << max_deviation_wrong << " (w = 1.5 rad/s)");
  CHECK(max_deviation < 0.02);        // within 2 % of the offset, all three axes
  CHECK(max_deviation_wrong > 0.04);  // and the comparison can tell other poles apart
  CHECK(run.samples.back().cross_track_m < 0.02 * e0.norm());
}

TEST_CASE("simulate: without saturation PCH on and off fly the same trajectory", "[sim]") {
  const qpath::Path path = load("paths/race_track.yaml");
  const qpath::Vehicle vehicle;
  SimConfig config;
  config.speed = qpath::sim::ConstantSpeed{4.0};
  config.pch = true;
  const Run on = fly(path, vehicle, config);
  config.pch = false;
  const Run off = fly(path, vehicle, config);
  REQUIRE(on.samples.size() == off.samples.size());
  CHECK(on.summary.saturated_share == 0.0);
  CHECK(on.summary.reached_end);
  double max_difference = 0.0, max_p_h = 0.0;
  for (std::size_t i = 0; i < on.samples.size(); ++i) {
    max_difference = std::max(max_difference, (on.samples[i].r_N - off.samples[i].r_N).norm());
    max_difference = std::max(max_difference, std::abs(on.samples[i].l_m - off.samples[i].l_m));
    max_p_h = std::max(max_p_h, std::abs(on.samples[i].p_h_mps3));
  }
  CHECK(max_p_h == 0.0);
  CHECK(max_difference == 0.0);
  CHECK(on.summary.max_cross_track_m == off.summary.max_cross_track_m);
  WARN("race track at 4 m/s: max cross-track " << on.summary.max_cross_track_m << " m");
  CHECK(on.summary.max_cross_track_m < 0.05);
}

TEST_CASE("simulate: race track at 12 m/s, PCH slows the reference and keeps it on the path",
          "[sim]") {
  // The paper's simulation (sec. 4, Fig. 3, 4): c_d = 2, 0.2 <= delta_T <= 1, a_z = -22, poles
  // 1.7 rad/s / 0.7 / 1.6 rad/s, 20 ms motor lag. An independent implementation: max cross-track
  // about 0.45 m with PCH (at about 9.9 m/s) and about 11 m without.
  const qpath::Path path = load("paths/race_track.yaml");
  const qpath::Vehicle vehicle;
  REQUIRE(vehicle.c_d_1ps == 2.0);
  REQUIRE(vehicle.motor_time_constant_s == 0.02);
  SimConfig config;
  config.speed = qpath::sim::ConstantSpeed{12.0};
  config.pch = true;
  const Run on = fly(path, vehicle, config);
  config.pch = false;
  const Run off = fly(path, vehicle, config);

  // Reference speed in the middle of the second straight (l in [100, 115] m) with PCH.
  double straight_min = 1e9, straight_max = 0.0;
  for (const SimSample& s : on.samples) {
    if (s.l_m < 100.0 || s.l_m > 115.0) continue;
    straight_min = std::min(straight_min, s.l_dot_mps);
    straight_max = std::max(straight_max, s.l_dot_mps);
  }
  const double v_max = std::sqrt(22.0 * 22.0 - vehicle.gravity_mps2 * vehicle.gravity_mps2) / 2.0;
  WARN("race track 12 m/s: max cross-track "
       << on.summary.max_cross_track_m << " m with PCH, " << off.summary.max_cross_track_m
       << " m without; RMS " << on.summary.rms_cross_track_m << " / "
       << off.summary.rms_cross_track_m << " m; reference speed on the straight " << straight_min
       << ".." << straight_max << " m/s (v_max " << v_max << "); max reference speed "
       << on.summary.max_reference_speed_mps << " / " << off.summary.max_reference_speed_mps
       << " m/s; saturated " << 100 * on.summary.saturated_share << " / "
       << 100 * off.summary.saturated_share << " %");
  CHECK(on.summary.reached_end);
  // The commanded speed is not reachable: saturated about 30 % of the flight (a share that moves
  // by half a percent with the last bits of the path, the saturation switching is chaotic).
  CHECK(on.summary.saturated_share > 0.25);
  CHECK(on.summary.max_cross_track_m < 0.6);
  CHECK(on.summary.max_reference_speed_mps < 10.5);
  CHECK(straight_min > v_max - 0.3);
  CHECK(straight_max < v_max + 0.3);
  // Without PCH: a saturated trajectory tracker that falls behind and cuts across.
  CHECK(off.summary.max_reference_speed_mps == Approx(12.0).margin(1e-3));
  CHECK(off.summary.max_cross_track_m > 8.0);
  CHECK(off.summary.max_cross_track_m > 10.0 * on.summary.max_cross_track_m);
  CHECK(off.summary.max_along_track_m > 10.0);
}

TEST_CASE("simulate: 5 m/s gusts on the race track are still followed", "[sim]") {
  const qpath::Path path = load("paths/race_track.yaml");
  SimConfig config;
  config.speed = qpath::sim::ConstantSpeed{12.0};
  config.wind.gusts = race_track_gusts();
  SECTION("paper's drag, c_d = 2: a 5 m/s gust is 10 m/s^2 of drag") {
    const qpath::Vehicle vehicle;
    const Run on = fly(path, vehicle, config);
    config.pch = false;
    const Run off = fly(path, vehicle, config);
    WARN("race track 12 m/s with gusts, c_d = 2: max cross-track "
         << on.summary.max_cross_track_m << " m with PCH (RMS " << on.summary.rms_cross_track_m
         << "), " << off.summary.max_cross_track_m << " m without");
    CHECK(on.summary.reached_end);
    CHECK(on.summary.max_cross_track_m < 2.5);
    CHECK(on.summary.rms_cross_track_m < 0.8);
    CHECK(off.summary.max_cross_track_m > 2.0 * on.summary.max_cross_track_m);
  }
  SECTION("low drag, c_d = 0.4") {
    qpath::Vehicle vehicle;
    vehicle.c_d_1ps = 0.4;
    const Run on = fly(path, vehicle, config);
    WARN("race track 12 m/s with gusts, c_d = 0.4: max cross-track "
         << on.summary.max_cross_track_m << " m (RMS " << on.summary.rms_cross_track_m << ")");
    CHECK(on.summary.reached_end);
    CHECK(on.summary.max_cross_track_m < 0.4);
  }
}

TEST_CASE("simulate: closed paths fly N laps, open paths stop at the end", "[sim]") {
  const qpath::Vehicle vehicle;
  SECTION("two laps of the race track") {
    const qpath::Path path = load("paths/race_track.yaml");
    SimConfig config;
    config.speed = qpath::sim::ConstantSpeed{8.0};
    config.laps = 2;
    const Run run = fly(path, vehicle, config);
    CHECK(run.summary.reached_end);
    CHECK(run.summary.distance_m == Approx(2.0 * path.length_m()).margin(0.01));
    CHECK(run.samples.back().lap == 1);
    CHECK(run.samples.back().l_m == Approx(path.length_m()).margin(0.02));
    double max_l = 0.0;
    for (const SimSample& s : run.samples) max_l = std::max(max_l, s.l_m);
    CHECK(max_l <= path.length_m());
    CHECK(run.summary.max_cross_track_m < 0.3);
  }
  SECTION("an open straight") {
    const qpath::Path path = load("tests/data/sim_short_straight.yaml");
    SimConfig config;
    config.speed = qpath::sim::ConstantSpeed{5.0};
    const Run run = fly(path, vehicle, config);
    CHECK(run.summary.reached_end);
    const SimSample& last = run.samples.back();
    CHECK(last.l_m == Approx(path.length_m()).margin(0.01));
    CHECK(last.l_dot_mps < 0.05);
    CHECK((last.r_N - path.samples.back().r_N).norm() < 0.1);
    CHECK(run.summary.time_of_flight_s > 8.0);
    CHECK(run.summary.duration_s == Approx(run.summary.time_of_flight_s + 1.0).margin(0.01));
  }
  SECTION("laps on an open path are refused") {
    const qpath::Path path = load("tests/data/sim_short_straight.yaml");
    SimConfig config;
    config.laps = 2;
    CHECK_THROWS_AS(qpath::sim::simulate(path, vehicle, config), qpath::InputError);
  }
}

TEST_CASE("simulate: speed steps in time change the reference speed in flight", "[sim]") {
  const qpath::Path path = load("tests/data/sim_straight.yaml");
  SimConfig config;
  config.speed = qpath::sim::SpeedSteps{{{0.0, 3.0}, {15.0, 6.0}}};
  config.duration_s = 30.0;
  const Run run = fly(path, qpath::Vehicle{}, config);
  double at_14 = 0.0, at_30 = 0.0;
  for (const SimSample& s : run.samples) {
    if (std::abs(s.t_s - 14.0) < 1e-9) at_14 = s.l_dot_mps;
    if (std::abs(s.t_s - 30.0) < 1e-9) at_30 = s.l_dot_mps;
  }
  CHECK(at_14 == Approx(3.0).margin(1e-3));
  CHECK(at_30 == Approx(6.0).margin(1e-3));
}

TEST_CASE("simulate: same inputs and seed give the same flight, another seed another", "[sim]") {
  const qpath::Path path = load("paths/race_track.yaml");
  SimConfig config;
  config.speed = qpath::sim::ConstantSpeed{8.0};
  config.duration_s = 10.0;
  config.wind.turbulence = qpath::sim::Turbulence{};
  config.wind.turbulence->sigma_mps = 1.5;
  config.wind.turbulence->seed = 7;
  const Run a = fly(path, qpath::Vehicle{}, config);
  const Run b = fly(path, qpath::Vehicle{}, config);
  config.wind.turbulence->seed = 8;
  const Run c = fly(path, qpath::Vehicle{}, config);
  REQUIRE(a.samples.size() == b.samples.size());
  bool same = true, differs = false;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    same =
        same && a.samples[i].r_N == b.samples[i].r_N && a.samples[i].wind_N == b.samples[i].wind_N;
    differs = differs || a.samples[i].r_N != c.samples[i].r_N;
  }
  CHECK(same);
  CHECK(differs);
  CHECK(a.summary.max_cross_track_m == b.summary.max_cross_track_m);
}

TEST_CASE("simulate: yaw is free, aligning body x with the path leaves the path flown alone",
          "[sim]") {
  const qpath::Path path = load("paths/race_track.yaml");
  SimConfig config;
  config.speed = qpath::sim::ConstantSpeed{8.0};
  const Run zero = fly(path, qpath::Vehicle{}, config);
  config.yaw.mode = qpath::sim::YawMode::kAlignWithPath;
  const Run align = fly(path, qpath::Vehicle{}, config);
  // Heading of body x against the path direction, in the middle of the second straight (after
  // the first 180 deg turn): aligned with yaw control; with r = 0 the heading drifts with the
  // tilted body rates.
  double align_error = 0.0, zero_error = 0.0;
  for (std::size_t i = 0; i < align.samples.size(); ++i) {
    if (align.samples[i].l_m < 100.0 || align.samples[i].l_m > 110.0) continue;
    const auto heading_error = [](const SimSample& s) {
      const Eigen::Vector3d x_B = s.q_NB * Eigen::Vector3d::UnitX();
      const double body = std::atan2(x_B.y(), x_B.x());
      const double path = std::atan2(s.reference.v_N.y(), s.reference.v_N.x());
      return std::abs(std::remainder(body - path, 2.0 * M_PI));
    };
    align_error = std::max(align_error, heading_error(align.samples[i]));
    zero_error = std::max(zero_error, heading_error(zero.samples[i]));
  }
  WARN("yaw: heading error on the straight "
       << align_error * 180 / M_PI << " deg (align), " << zero_error * 180 / M_PI
       << " deg (zero rate); max cross-track " << align.summary.max_cross_track_m << " / "
       << zero.summary.max_cross_track_m << " m");
  CHECK(align_error < 2.0 * M_PI / 180.0);
  CHECK(zero_error > 30.0 * M_PI / 180.0);  // r = 0 does not hold the heading under tilt
  CHECK(align.summary.max_cross_track_m ==
        Approx(zero.summary.max_cross_track_m).epsilon(0.1).margin(0.01));
}

TEST_CASE("simulate: the controller rate is configurable, the result hardly depends on it",
          "[sim]") {
  const qpath::Path path = load("paths/race_track.yaml");
  SimConfig config;
  config.speed = qpath::sim::ConstantSpeed{12.0};
  const Run base = fly(path, qpath::Vehicle{}, config);  // 500 Hz
  config.control_rate_hz = 1000.0;
  const Run fast = fly(path, qpath::Vehicle{}, config);
  config.control_rate_hz = 100.0;
  const Run slow = fly(path, qpath::Vehicle{}, config);
  WARN("race track 12 m/s, PCH: max cross-track "
       << slow.summary.max_cross_track_m << " / " << base.summary.max_cross_track_m << " / "
       << fast.summary.max_cross_track_m << " m at 100 / 500 / 1000 Hz control");
  CHECK(fast.summary.max_cross_track_m == Approx(base.summary.max_cross_track_m).epsilon(0.05));
  CHECK(slow.summary.max_cross_track_m == Approx(base.summary.max_cross_track_m).epsilon(0.2));
  config.control_rate_hz = 300.0;  // does not divide 1 kHz
  CHECK_THROWS_AS(qpath::sim::simulate(path, qpath::Vehicle{}, config), qpath::InputError);
}

TEST_CASE("simulate: a jerk-limited profile from hover is flown to the end, on the plan", "[sim]") {
  const qpath::Path path = load("paths/race_track.yaml");
  const qpath::Vehicle vehicle;
  qpath::SpeedProfileOptions o;
  o.start_speed_mps = 0.0;
  o.jerk_max_mps3 = 4.0;
  const qpath::SpeedProfileResult plan = qpath::speed_profile(path, vehicle, o);
  SimConfig config;
  config.speed = plan.profile;
  const Run run = fly(path, vehicle, config);
  WARN("race track from hover, jerk <= 4 m/s^3: max cross-track "
       << run.summary.max_cross_track_m << " m, time of flight " << run.summary.time_of_flight_s
       << " s (plan " << plan.lap_time_s << " s)");
  CHECK(run.summary.reached_end);
  CHECK(run.summary.max_cross_track_m < 0.1);
  // The reference follows the plan (feed-forward): on it to a few cm/s until the stop rule
  // brakes for the end (the plan ends at full speed: no end speed was asked for), and never
  // ahead of it.
  double worst = 0.0, ahead = 0.0;
  for (const SimSample& s : run.samples) {
    const double off = s.l_dot_mps - plan.profile.speed_at(s.l_m);
    ahead = std::max(ahead, off);
    if (s.l_m < path.length_m() - 30.0 && s.lap == 0) worst = std::max(worst, std::abs(off));
  }
  CHECK(ahead < 0.05);
  // A plan from hover to hover is followed to the end: it arrives when the plan does.
  o.end_speed_mps = 0.0;
  const qpath::SpeedProfileResult to_rest = qpath::speed_profile(path, vehicle, o);
  config.speed = to_rest.profile;
  const Run stop = fly(path, vehicle, config);
  WARN("hover to hover: time of flight " << stop.summary.time_of_flight_s << " s (plan "
                                         << to_rest.lap_time_s << " s), max cross-track "
                                         << stop.summary.max_cross_track_m << " m");
  CHECK(stop.summary.reached_end);
  CHECK(stop.summary.time_of_flight_s == Approx(to_rest.lap_time_s).margin(0.5));
  CHECK(stop.summary.max_cross_track_m < 0.1);
  CHECK(worst < 0.05);
}

TEST_CASE("simulate: aggressive plans to rest are flown to the end, without a kick at it",
          "[sim]") {
  // An audit's plans from pathcheck --jerk-max ... --end-speed 0: on the first three the
  // reference came to rest a few cm short of the end, where the plan's braking feed-forward
  // held it (did NOT reach the end, 3600 s); the last one's reference took the final ramp's
  // jerk early (its end 0.003 -> 0.040 m cross-track).
  struct Case {
    const char* path;
    const char* vehicle;
    double accel, jerk;
    bool from_hover;
    double margin, cross_track_m;
  };
  for (const Case& c :
       {Case{"paths/race_track.yaml", "hummingbird", 1.9412, 98.0373, true, 0.0512, 0.03},
        Case{"paths/race_track.yaml", "hummingbird", 2.5879, 94.7329, true, 0.017, 0.04},
        Case{"paths/gate_course.yaml", "hummingbird", 2.8404, 67.5436, false, 0.0347, 0.04},
        Case{"paths/helix.yaml", "racer", 0.4286, 46.71, true, 0.0611, 0.01},
        Case{"paths/race_track.yaml", "racer", 5.0372, 19.0519, false, 0.0004, 0.15}}) {
    const qpath::Path path = load(c.path);
    const qpath::Vehicle vehicle = qpath::load_vehicle(std::string(QPATH_SOURCE_DIR) +
                                                       "/share/vehicles/" + c.vehicle + ".yaml");
    qpath::SpeedProfileOptions o;
    o.accel_max_mps2 = c.accel;
    o.jerk_max_mps3 = c.jerk;
    if (c.from_hover) o.start_speed_mps = 0.0;
    o.end_speed_mps = 0.0;
    o.margin = c.margin;
    SimConfig config;
    const qpath::SpeedProfileResult plan = qpath::speed_profile(path, vehicle, o);
    config.speed = plan.profile;
    INFO(c.path << " " << c.vehicle << ": accel " << c.accel << ", jerk " << c.jerk);
    const Run run = fly(path, vehicle, config);
    CHECK(run.summary.reached_end);
    CHECK(run.summary.max_cross_track_m < c.cross_track_m);
    // (Come to rest short of the end, the stop rule's glide took 7 s more: the last case's
    // 16.3 s plan was flown in 25.2 s; from rest, a free start takes some 2.5 s more.)
    CHECK(run.summary.time_of_flight_s < plan.lap_time_s + 3.5);
  }
}

TEST_CASE("simulate: a faster vehicle's plan, hedged, is flown forward to the end", "[sim]") {
  // The racer's plans flown by the hummingbird (PCH slows the reference where its thrust
  // saturates): behind a plan that brakes for the end, the reference took the plan's full
  // braking from a fraction of its speed and ran backwards (down to -5.4 m/s), and hovered to
  // the time limit: 9 of 9 plans on the race track (3600 s, did NOT reach the end).
  const qpath::Path path = load("paths/race_track.yaml");
  const qpath::Vehicle racer =
      qpath::load_vehicle(std::string(QPATH_SOURCE_DIR) + "/share/vehicles/racer.yaml");
  const qpath::Vehicle hummingbird;
  std::mt19937 rng(2512);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 6; ++trial) {
    qpath::SpeedProfileOptions o;
    o.accel_max_mps2 = 3.0 + 5.0 * unit(rng);
    o.jerk_max_mps3 = 10.0 + 90.0 * unit(rng);
    if (trial % 2 == 0) o.start_speed_mps = 0.0;
    o.end_speed_mps = 0.0;
    const qpath::SpeedProfileResult plan = qpath::speed_profile(path, racer, o);
    SimConfig config;
    config.speed = plan.profile;
    config.max_duration_s = 120.0;
    INFO("trial " << trial << ": accel " << o.accel_max_mps2 << ", jerk " << *o.jerk_max_mps3
                  << ", the racer's plan " << plan.lap_time_s << " s");
    const Run run = fly(path, hummingbird, config);
    double lowest = 0.0;
    for (const SimSample& s : run.samples) lowest = std::min(lowest, s.l_dot_mps);
    CHECK(lowest >= 0.0);
    CHECK(run.summary.reached_end);
    CHECK(run.summary.stopped.empty());
    CHECK(run.summary.time_of_flight_s < 2.0 * plan.lap_time_s);
    CHECK(run.summary.max_cross_track_m < 1.0);
  }
}

TEST_CASE("simulate: the tilt rate flown, its maximum and its time over the limit, are the log's",
          "[sim]") {
  // The commands are held to the body-rate limit; the rate loop's overshoot is not. The flip
  // loop beyond its v_max (about 2.4 m/s) passes the hummingbird's 3.5 rad/s; the race track at
  // 12 m/s stays below it. Logged at every plant step, the summary's figures are the log's.
  const qpath::Vehicle vehicle;
  const qpath::Path flip = load("paths/flip_loop.yaml");
  const qpath::Path race = load("paths/race_track.yaml");
  std::mt19937 rng(24);
  std::uniform_real_distribution<double> speed(4.0, 10.0);
  bool some_over = false;
  for (const qpath::Path* path : {&flip, &flip, &flip, &race}) {
    SimConfig config;
    config.speed = qpath::sim::ConstantSpeed{path == &race ? 12.0 : speed(rng)};
    config.log_rate_hz = config.plant_rate_hz;
    const Run run = fly(*path, vehicle, config);
    REQUIRE(run.samples.size() == run.summary.plant_steps);
    double max_rate2 = 0.0;
    std::size_t over = 0;
    const double limit2 = vehicle.body_rate_max_radps * vehicle.body_rate_max_radps;
    for (const SimSample& s : run.samples) {
      const double rate2 = s.omega_B.x() * s.omega_B.x() + s.omega_B.y() * s.omega_B.y();
      max_rate2 = std::max(max_rate2, rate2);
      if (rate2 > limit2 * (1.0 + 2e-9)) ++over;
    }
    const std::string text = qpath::sim::format_sim_summary(run.summary, "flight");
    INFO(path->name << " at " << std::get<qpath::sim::ConstantSpeed>(config.speed).speed_mps
                    << " m/s: " << text);
    CHECK(run.summary.max_tilt_rate_radps == std::sqrt(max_rate2));
    CHECK(run.summary.tilt_rate_limit_radps == vehicle.body_rate_max_radps);
    CHECK(run.summary.tilt_rate_over_limit_s ==
          Approx(static_cast<double>(over) / config.plant_rate_hz).margin(1e-12));
    CHECK((text.find("passed the vehicle's limit") != std::string::npos) == (over > 0));
    if (path == &race) CHECK(over == 0);
    some_over = some_over || over > 0;
  }
  CHECK(some_over);
}
