// The trajectory in time (pathcheck --trajectory): its derivatives agree with finite differences
// of what it samples, the attitude and thrust are the flatness feed-forward of eq 12-14, and
// its times are the profile's.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include "path_test_support.hpp"
#include "qpath/flight/heading_bridge.hpp"
#include "qpath/flight/mission.hpp"
#include "qpath/flight/trajectory.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/path/path_generator.hpp"

namespace {

qpath::Path compile_file(const std::string& relative) {
  return qpath::generate_path(qpath::load_script(std::string(QPATH_SOURCE_DIR) + "/" + relative));
}

// Worst |central difference of f - derivative g| over the interior samples, relative to the
// largest |g| (plus 1).
template <class F, class G>
double worst_difference(const std::vector<qpath::TrajectorySample>& s, F f, G g) {
  double worst = 0.0, scale = 1.0;
  for (std::size_t k = 1; k + 2 < s.size(); ++k) {
    const Eigen::Vector3d d = (f(s[k + 1]) - f(s[k - 1])) / (s[k + 1].t_s - s[k - 1].t_s);
    worst = std::max(worst, (d - g(s[k])).norm());
    scale = std::max(scale, g(s[k]).norm());
  }
  return worst / scale;
}

// Checks every invariant of a trajectory, and its body rates and thrust rate against the
// finite differences of its attitude and thrust.
void check_trajectory(const std::vector<qpath::TrajectorySample>& s, const qpath::Vehicle& v,
                      double rate_hz) {
  REQUIRE(s.size() > 10);
  const double dt = 1.0 / rate_hz;
  for (std::size_t k = 0; k + 1 < s.size(); ++k) {
    if (std::abs(s[k + 1].t_s - s[k].t_s - dt) > 1e-9 && k + 2 < s.size()) FAIL("time step " << k);
  }
  using S = qpath::TrajectorySample;
  // Velocity, acceleration, jerk: the time derivatives of what comes before (O(dt^2)).
  CHECK(worst_difference(
            s, [](const S& x) { return x.r_N; }, [](const S& x) { return x.v_N; }) < 2e-3);
  CHECK(worst_difference(
            s, [](const S& x) { return x.v_N; }, [](const S& x) { return x.a_N; }) < 2e-2);
  const Eigen::Vector3d gravity(0.0, 0.0, v.gravity_mps2);
  double worst_rate = 0.0, worst_thrust_rate = 0.0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const S& x = s[k];
    INFO("sample " << k << " at t = " << x.t_s);
    REQUIRE(std::abs(x.q_NB.norm() - 1.0) < 1e-12);
    // eq 12: the thrust along -z_B with delta_T = |a - g + c_d v| / |a_z|.
    const Eigen::Vector3d t = x.a_N - gravity + v.c_d_1ps * x.v_N;
    CHECK(x.delta_T == Approx(t.norm() / std::abs(v.a_z_mps2)).epsilon(1e-12));
    CHECK((x.q_NB * Eigen::Vector3d::UnitZ() + t.normalized()).norm() < 1e-9);
    // (A jerk-limited plan's jerk steps, and the body rates with it: not across a step.)
    const bool smooth =
        k > 0 && k + 1 < s.size() && std::abs(s[k + 1].l_dddot_mps3 - s[k - 1].l_dddot_mps3) < 1e-9;
    if (smooth) {
      // Body rates from the attitude: q_k^-1 q_k+1 = (1, omega dt / 2) at the midpoint.
      const Eigen::Quaterniond dq = x.q_NB.conjugate() * s[k + 1].q_NB;
      const Eigen::Vector3d omega = 2.0 * dq.vec() * (dq.w() < 0 ? -1.0 : 1.0) / dt;
      worst_rate =
          std::max(worst_rate, (omega - 0.5 * (x.omega_B_radps + s[k + 1].omega_B_radps)).norm());
      const double thrust_rate = (s[k + 1].delta_T - s[k - 1].delta_T) / (2.0 * dt);
      worst_thrust_rate = std::max(worst_thrust_rate, std::abs(thrust_rate - x.delta_T_dot_1ps));
    }
  }
  WARN("body rates vs the attitude's differences: worst " << worst_rate << " rad/s; thrust rate "
                                                          << worst_thrust_rate << " 1/s");
  // The differences' error is O(dt^2) (about 350 dt^2 on these paths, where the curvature's
  // third derivative steps at the clothoids' ends); a wrong term would be O(0.1-1) rad/s.
  CHECK(worst_rate < 1000.0 * dt * dt);
  CHECK(worst_thrust_rate < 1000.0 * dt * dt);
}

}  // namespace

TEST_CASE("time_parameterize: at constant speed, flatness and finite differences agree",
          "[trajectory]") {
  const qpath::Vehicle v;
  const qpath::Path path = compile_file("paths/race_track.yaml");
  for (const qpath::sim::YawMode yaw :
       {qpath::sim::YawMode::kZeroRate, qpath::sim::YawMode::kAlignWithPath}) {
    qpath::TrajectoryOptions o;
    o.rate_hz = 200.0;
    o.yaw = yaw;
    const auto s = qpath::time_parameterize(path, v, qpath::constant_speed_profile(path, 8.0), o);
    check_trajectory(s, v, o.rate_hz);
    // One lap at 8 m/s takes L / 8; on the first straight (level) the thrust is the closed form.
    CHECK(s.back().t_s == Approx(path.length_m() / 8.0).epsilon(1e-12));
    CHECK(s.back().l_m == Approx(path.length_m()).epsilon(1e-12));
    CHECK(s[1].delta_T ==
          Approx(std::hypot(v.gravity_mps2, v.c_d_1ps * 8.0) / std::abs(v.a_z_mps2)));
    if (yaw == qpath::sim::YawMode::kAlignWithPath) {
      // Body x stays in the plane of the path direction and z_B.
      for (const auto& x : s) {
        const Eigen::Matrix3d R = x.q_NB.toRotationMatrix();
        const Eigen::Vector3d T = x.v_N.normalized();
        CHECK(std::abs(T.dot(R.col(1))) < 1e-9);
      }
    } else {
      for (const auto& x : s) CHECK(x.omega_B_radps.z() == 0.0);
    }
  }
}

TEST_CASE("time_parameterize: seeded random jerk-limited profiles from hover on 3D paths",
          "[trajectory]") {
  const qpath::Vehicle v;
  std::mt19937 random(1217);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (const char* name : {"paths/race_track.yaml", "paths/helix.yaml", "paths/mixed_3d.yaml"}) {
    const qpath::Path path = compile_file(name);
    qpath::SpeedProfileOptions p;
    p.start_speed_mps = 0.0;
    p.accel_max_mps2 = 1.0 + 2.0 * uniform(random);
    p.jerk_max_mps3 = 2.0 + 6.0 * uniform(random);
    const qpath::SpeedProfileResult profile = qpath::speed_profile(path, v, p);
    qpath::TrajectoryOptions o;
    o.rate_hz = 100.0 + 200.0 * uniform(random);
    INFO(name << ": accel " << p.accel_max_mps2 << ", jerk " << *p.jerk_max_mps3 << ", rate "
              << o.rate_hz);
    const auto s = qpath::time_parameterize(path, v, profile.profile, o);
    check_trajectory(s, v, o.rate_hz);
    // It starts at rest with the plan's jerk, takes the profile's time and ends at the end.
    CHECK(s.front().l_dot_mps == 0.0);
    CHECK(s.back().t_s == Approx(profile.lap_time_s).epsilon(1e-6));
    CHECK(s.back().l_m == Approx(path.length_m()).epsilon(1e-12));
    // Its jerk along the path stays within the limit (the plan's own).
    for (std::size_t k = 1; k + 1 < s.size(); ++k) {
      const double l_ddot = [&](std::size_t i) {
        return (s[i + 1].l_dot_mps - s[i - 1].l_dot_mps) / (s[i + 1].t_s - s[i - 1].t_s);
      }(k);
      if (std::abs(l_ddot) > p.accel_max_mps2 * 1.01) FAIL("l_ddot " << l_ddot << " at " << k);
    }
  }
}

TEST_CASE("time_parameterize: a profile that stops before the end is an error", "[trajectory]") {
  const qpath::Vehicle v;
  const qpath::Path path = compile_file("paths/race_track.yaml");
  qpath::SpeedProfile p;
  p.l_m = {0.0, 10.0, 20.0, path.length_m()};
  p.speed_mps = {5.0, 0.0, 0.0, 5.0};
  CHECK_THROWS_WITH(qpath::time_parameterize(path, v, p),
                    Catch::StartsWith("the speed profile stops at l = 10.000 m before the end"));
  CHECK_THROWS_WITH(qpath::time_parameterize(path, v, qpath::constant_speed_profile(path, 0.0)),
                    Catch::StartsWith("the speed profile stops at l = 0.000 m"));
}

TEST_CASE("time_parameterize: an accel-only profile that ends in hover arrives (seeded)",
          "[trajectory]") {
  // Braking to rest over the last interval, the constant deceleration's distance fell a few
  // ulps short of it and the trajectory was refused: "the speed profile stops at l = 214.240 m
  // before the end" (the race track, --accel-max 2.5 --end-speed 0).
  const qpath::Vehicle v;
  std::mt19937 random(2142);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (const char* name : {"paths/race_track.yaml", "paths/gate_course.yaml", "paths/helix.yaml"}) {
    const qpath::Path path = compile_file(name);
    for (int trial = 0; trial < 6; ++trial) {
      qpath::SpeedProfileOptions p;
      p.end_speed_mps = 0.0;
      p.accel_max_mps2 = trial == 0 ? 2.5 : 0.5 + 4.0 * uniform(random);
      if (trial % 2 == 1) p.start_speed_mps = 0.0;
      const qpath::SpeedProfile profile = qpath::speed_profile(path, v, p).profile;
      INFO(name << " trial " << trial << ": accel " << p.accel_max_mps2);
      std::vector<qpath::TrajectorySample> s;
      REQUIRE_NOTHROW(s = qpath::time_parameterize(path, v, profile));
      // (Bisected, the stop's time comes out within rounding of the closed form's: l_dot 1e-9.)
      CHECK(s.back().l_dot_mps == Approx(0.0).margin(1e-6));
      CHECK(s.back().l_m == Approx(path.length_m()).epsilon(1e-12));
      CHECK(s.back().t_s == qpath::profile_duration_s(profile));
      // The last interval is flown in its closed-form time, 2 ds / (v0 + v1).
      const std::size_t n = profile.l_m.size();
      const double last = 2.0 * (profile.l_m[n - 1] - profile.l_m[n - 2]) /
                          (profile.speed_mps[n - 2] + profile.speed_mps[n - 1]);
      qpath::SpeedProfile head = profile;
      head.l_m.pop_back();
      head.speed_mps.pop_back();
      CHECK(qpath::profile_duration_s(profile) ==
            Approx(qpath::profile_duration_s(head) + last).epsilon(1e-9));
    }
  }
}

TEST_CASE("time_parameterize: a profile is flown over the path, from l = 0 to its end",
          "[trajectory]") {
  // A profile of 0 to 500 m flown on the 475.5 m gate course went on for 8.2 s at the path's
  // end: l held at 475.503 m with l_dot 3 m/s (a vehicle told to move that does not), and the
  // report's time was the profile's, not the flight's.
  const qpath::Vehicle v;
  const qpath::Path path = compile_file("paths/race_track.yaml");
  const double L = path.length_m();
  std::mt19937 random(2512);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    qpath::SpeedProfile p;
    const double speed = 1.0 + 9.0 * uniform(random), past = L * (1.0 + uniform(random));
    p.l_m = {0.0, past};
    p.speed_mps = {speed, speed};
    INFO("trial " << trial << ": " << speed << " m/s to " << past << " m");
    const double expected = L / speed;
    CHECK(qpath::flight_time_s(p, path) == Approx(expected).epsilon(1e-12));
    CHECK(qpath::profile_duration_s(p) == Approx(past / speed).epsilon(1e-12));
    const auto s = qpath::time_parameterize(path, v, p, {});
    CHECK(s.back().t_s == Approx(expected).epsilon(1e-12));
    CHECK(s.back().l_m == L);
    for (std::size_t k = 1; k + 1 < s.size(); ++k) REQUIRE(s[k].l_m > s[k - 1].l_m);
    CHECK(s.size() == static_cast<std::size_t>(std::ceil(expected * 100.0 - 1e-9)) + 1);
  }
  // Within the path, its own time.
  const qpath::SpeedProfile whole = qpath::constant_speed_profile(path, 7.0);
  CHECK(qpath::flight_time_s(whole, path) == qpath::profile_duration_s(whole));
  // A profile that starts after l = 0 or ends before the path's end has its end speeds held
  // there, as a check and pathsim read it (the trajectory started at the profile's first l,
  // 20 m into the path, at t = 0, and ended at its last); one that starts before l = 0 is flown
  // from l = 0; a single row is a constant speed.
  for (int trial = 0; trial < 20; ++trial) {
    const double v0 = 1.0 + 9.0 * uniform(random), v1 = 1.0 + 9.0 * uniform(random);
    const double a = L * (-0.5 + uniform(random)), b = L * (0.5 + 0.4 * uniform(random));
    qpath::SpeedProfile p;
    p.l_m = {a, b};
    p.speed_mps = {v0, v1};
    INFO("trial " << trial << ": " << v0 << " m/s at " << a << " m, " << v1 << " m/s at " << b);
    const double from = std::max(a, 0.0);
    const double v_from = p.flown_speed_at(from);
    const double expected = std::max(a, 0.0) / v0 + 2.0 * (b - from) / (v_from + v1) + (L - b) / v1;
    CHECK(qpath::flight_time_s(p, path) == Approx(expected).epsilon(1e-9));
    const auto s = qpath::time_parameterize(path, v, p, {});
    CHECK(s.front().l_m == 0.0);
    CHECK(s.front().l_dot_mps == Approx(a > 0.0 ? v0 : v_from).epsilon(1e-12));
    CHECK(s.back().l_m == L);
    CHECK(s.back().t_s == Approx(expected).epsilon(1e-9));
    CHECK(s.back().l_dot_mps == Approx(v1).epsilon(1e-12));
    for (std::size_t k = 1; k + 1 < s.size(); ++k) REQUIRE(s[k].l_m > s[k - 1].l_m);
  }
  qpath::SpeedProfile one;
  one.l_m = {50.0};
  one.speed_mps = {4.0};
  CHECK(qpath::time_parameterize(path, v, one, {}).back().t_s == Approx(L / 4.0).epsilon(1e-12));
  // Planned profiles (a review): the held stretch after a plan cut while braking (at 200 m,
  // -3 m/s^2) kept braking and stopped short; a plan written to 10 digits (its end 7.7e-9 m
  // short) had its rest held to the end and no trajectory; a plan to rest that ends 10 m short
  // ran from its rest to the end at 16.5 m/s (its last jerk) where it must stop, as pathsim does.
  qpath::SpeedProfileOptions o;
  o.start_speed_mps = o.end_speed_mps = 0.0;
  o.jerk_max_mps3 = 4.0;
  const qpath::SpeedProfileResult plan = qpath::speed_profile(path, v, o);
  qpath::SpeedProfile inner, rounded = plan.profile, shifted = plan.profile;
  for (std::size_t i = 0; i < plan.profile.l_m.size(); ++i) {
    const double l = plan.profile.l_m[i];
    rounded.l_m[i] = std::stod(fmt::format("{:.10g}", l));
    shifted.l_m[i] = l - 10.0;
    if (l < 20.0 || l > 200.0) continue;
    inner.l_m.push_back(l);
    inner.speed_mps.push_back(plan.profile.speed_mps[i]);
    inner.accel_mps2.push_back(plan.profile.accel_mps2[i]);
    inner.jerk_mps3.push_back(plan.profile.jerk_mps3[i]);
  }
  REQUIRE(inner.accel_mps2.back() < -1.0);
  const auto held = qpath::time_parameterize(path, v, inner, {});
  CHECK(held.back().l_m == L);
  CHECK(held.back().l_dot_mps == Approx(inner.speed_mps.back()).epsilon(1e-6));
  CHECK(held.front().l_dot_mps == Approx(inner.speed_mps.front()).epsilon(1e-6));
  for (std::size_t k = 1; k < held.size(); ++k) REQUIRE(held[k].l_m >= held[k - 1].l_m);
  const auto arrives = qpath::time_parameterize(path, v, rounded, {});
  CHECK(arrives.back().l_m == L);
  CHECK(arrives.back().t_s == Approx(plan.lap_time_s).epsilon(1e-4));  // (rows moved 1e-9 m)
  CHECK(arrives.back().l_dot_mps < 1e-6);
  CHECK_THROWS_AS(qpath::time_parameterize(path, v, shifted, {}), qpath::InputError);
  // Rows finer than the path's step near an end moved within the tolerance stay (the first
  // version moved every row within a step of the end onto it, and dropped them).
  qpath::SpeedProfile fine;
  for (int k = 0; k <= 100; ++k) {
    fine.l_m.push_back(1e-3 * k + 2e-9);  // (its first row 2e-9 m after 0, within the tolerance)
    fine.speed_mps.push_back(2.0 + 0.01 * k);
  }
  fine.l_m.push_back(L);
  fine.speed_mps.push_back(3.0);
  const qpath::SpeedProfile over = qpath::profile_over_path(fine, path);
  CHECK(over.l_m.size() == fine.l_m.size());
  CHECK(over.l_m.front() == 0.0);
  CHECK(over.l_m[1] == fine.l_m[1]);
}

TEST_CASE("mission_waypoints: leg times are the trajectory's (v^2 linear), on sparse profiles",
          "[trajectory]") {
  // The legs were timed with v linear in l between the profile's points while the trajectory
  // flies v^2 linear: on 0, 50, 100, L m at 3, 8, 5.5, 7 m/s, 35.67 s against 34.78.
  const qpath::Vehicle v;
  const qpath::Path path = compile_file("paths/race_track.yaml");
  std::mt19937 random(3478);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int trial = 0; trial < 8; ++trial) {
    qpath::SpeedProfile p;
    const int points = 2 + 2 * trial;
    for (int k = 0; k < points; ++k) {
      p.l_m.push_back(k + 1 == points ? path.length_m() : path.length_m() * k / (points - 1));
      p.speed_mps.push_back(1.0 + 8.0 * uniform(random));
    }
    const std::vector<qpath::Waypoint> w = qpath::mission_waypoints(path, p);
    double total = 0.0;
    for (std::size_t k = 1; k < w.size(); ++k) {
      REQUIRE(w[k].leg_speed_mps > 0.0);
      // (leg speed = chord / time: the chord again over it gives the time)
      total += (w[k].r_N - w[k - 1].r_N).norm() / w[k].leg_speed_mps;
    }
    INFO("trial " << trial << ", " << points << " points");
    CHECK(total == Approx(qpath::profile_duration_s(p)).epsilon(1e-9));
    const auto s = qpath::time_parameterize(path, v, p);
    CHECK(total == Approx(s.back().t_s).epsilon(1e-9));
  }
}

TEST_CASE("time_parameterize: a plan's jerk switches inside a sample without overshoot (seeded)",
          "[trajectory]") {
  // Each interval ran at the jerk of its first point: from hover at J = 20, a = 1 the jerk of
  // 10 m/s^3 ran on for the whole first 0.19 s where the plan holds it for 0.1 s, to |a| = 1.8
  // (--accel-max 1), and l_dot then jumped back by 0.015 m/s. Now where the jerk differs at the
  // next point it switches once inside, when the acceleration arrives at the next point's.
  const qpath::Vehicle v;
  std::mt19937 random(620);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (const char* name : {"paths/race_track.yaml", "paths/helix.yaml"}) {
    const qpath::Path path = compile_file(name);
    for (int trial = 0; trial < 4; ++trial) {
      qpath::SpeedProfileOptions p;
      p.start_speed_mps = 0.0;
      p.accel_max_mps2 = trial == 0 ? 1.0 : 0.5 + 2.5 * uniform(random);
      p.jerk_max_mps3 = trial == 0 ? 20.0 : 10.0 + 90.0 * uniform(random);
      const qpath::SpeedProfileResult r = qpath::speed_profile(path, v, p);
      qpath::TrajectoryOptions o;
      o.rate_hz = 100.0;
      INFO(name << " trial " << trial << ": accel " << p.accel_max_mps2 << ", jerk "
                << *p.jerk_max_mps3);
      const auto s = qpath::time_parameterize(path, v, r.profile, o);
      double worst_accel = 0.0, worst_jump = 0.0;
      for (std::size_t k = 0; k < s.size(); ++k) {
        worst_accel = std::max(worst_accel, std::abs(s[k].l_ddot_mps2));
        if (std::abs(s[k].l_dddot_mps3) > *p.jerk_max_mps3 * (1.0 + 1e-9)) FAIL("jerk at " << k);
        if (k + 1 < s.size()) {
          // The speed's step over a sample is within the acceleration limit's.
          const double dt = s[k + 1].t_s - s[k].t_s;
          worst_jump = std::max(
              worst_jump, std::abs(s[k + 1].l_dot_mps - s[k].l_dot_mps) - p.accel_max_mps2 * dt);
        }
      }
      CHECK(worst_accel <= p.accel_max_mps2 * (1.0 + 1e-9));
      CHECK(worst_jump <= 1e-9);
      CHECK(s.back().t_s == Approx(r.lap_time_s).epsilon(1e-6));
    }
  }
}

namespace {

// Checks that the attitude moves from sample to sample only as its body rates say (each step's
// rotation at most the larger |omega| times dt, to 1 %), keeps its sign (q . q_before >= 0) and
// that yaw (unwrapped) never steps by more than 0.1 rad.
void check_attitude_continuous(const std::vector<qpath::TrajectorySample>& s) {
  double worst_excess = 0.0, worst_yaw_step = 0.0;
  for (std::size_t k = 0; k + 1 < s.size(); ++k) {
    INFO("t = " << s[k].t_s);
    REQUIRE(s[k].q_NB.dot(s[k + 1].q_NB) >= 0.0);
    const double turned = s[k].q_NB.angularDistance(s[k + 1].q_NB);
    const double dt = s[k + 1].t_s - s[k].t_s;
    const double rate =
        std::max(s[k].omega_B_radps.norm(), s[k + 1].omega_B_radps.norm()) * 1.01 + 1e-3;
    worst_excess = std::max(worst_excess, turned - rate * dt);
    worst_yaw_step = std::max(worst_yaw_step,
                              std::abs(std::remainder(s[k + 1].yaw_rad - s[k].yaw_rad, 2 * M_PI)));
  }
  CHECK(worst_excess <= 0.0);
  CHECK(worst_yaw_step < 0.1);
}

}  // namespace

TEST_CASE("time_parameterize: yaw align through the thrust axis is continuous and bridged",
          "[trajectory]") {
  // On the vertical loop at 2.5 m/s the tangent passes along the thrust axis (at 23.07 s): the
  // projection of T across z_B turned by pi in one sample with r = 0 (a 314 rad/s step).
  const qpath::Vehicle v;
  const qpath::Path loop = compile_file("paths/vertical_loop.yaml");
  qpath::TrajectoryOptions o;
  o.yaw = qpath::sim::YawMode::kAlignWithPath;
  const auto s = qpath::time_parameterize(loop, v, qpath::constant_speed_profile(loop, 2.5), o);
  check_trajectory(s, v, o.rate_hz);
  check_attitude_continuous(s);
  // It still turns round, at most at pathsim's yaw rate limit where the heading is undefined,
  // and is the projected tangent where it is not (before the loop, after it).
  CHECK(std::abs(std::remainder(s.back().yaw_rad - s.front().yaw_rad, 2 * M_PI)) < 1e-6);
  double most = 0.0;
  for (const auto& x : s) most = std::max(most, std::abs(x.omega_B_radps.z()));
  CHECK(most <= qpath::sim::YawConfig{}.rate_max_radps * (1.0 + 1e-9));
  CHECK(most > 0.5);
  for (const auto& x : {s[100], s[s.size() - 100]}) {
    const Eigen::Vector3d along = x.v_N.normalized();
    CHECK(std::abs(along.dot(x.q_NB * Eigen::Vector3d::UnitY())) < 1e-9);
    CHECK(along.dot(x.q_NB * Eigen::Vector3d::UnitX()) > 0.5);  // (forward, across z_B)
  }

  // Seeded loops whose axis is tilted off the horizontal (the tangent passes near the thrust
  // axis, not through it, where its projection turns faster than any yaw rate) and climbs into
  // a near-vertical straight (80 to 89.9 deg), at random speeds and rates.
  std::mt19937 random(2307);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int trial = 0; trial < 8; ++trial) {
    const double heading = 360.0 * uniform(random), tilt = 12.0 * (uniform(random) - 0.5);
    const double h = heading * M_PI / 180.0, t = tilt * M_PI / 180.0;
    // (the axis across the heading, tilted by t toward down)
    const Eigen::Vector3d axis(-std::sin(h) * std::cos(t), std::cos(h) * std::cos(t), std::sin(t));
    const std::string yaml =
        trial % 2 == 0 ? fmt::format(
                             "name: tilted\nstart: {{position_m: [0, 0, -20], heading_deg: {}}}\n"
                             "commands:\n  - straight: {{length_m: 20}}\n  - turn: {{angle_deg: "
                             "360, radius_m: {}, axis: [{}, {}, {}]}}\n  - straight: {{length_m: "
                             "20}}\n",
                             heading, 6.0 + 8.0 * uniform(random), axis.x(), axis.y(), axis.z())
                       : fmt::format(
                             "name: climb\nstart: {{position_m: [0, 0, -20], heading_deg: {}}}\n"
                             "commands:\n  - straight: {{length_m: 20}}\n  - climb: {{to_deg: {}, "
                             "radius_m: {}}}\n  - straight: {{length_m: {}}}\n  - climb: {{to_deg: "
                             "0, radius_m: {}}}\n  - straight: {{length_m: 20}}\n",
                             heading, 80.0 + 9.9 * uniform(random), 5.0 + 10.0 * uniform(random),
                             5.0 + 15.0 * uniform(random), 5.0 + 10.0 * uniform(random));
    const qpath::Path path = qpath::test::compile(yaml);
    o.rate_hz = 50.0 + 250.0 * uniform(random);
    const double speed = 1.5 + 2.0 * uniform(random);
    INFO("trial " << trial << ": " << yaml << "at " << speed << " m/s, " << o.rate_hz << " Hz");
    const auto r = qpath::time_parameterize(path, v, qpath::constant_speed_profile(path, speed), o);
    check_trajectory(r, v, o.rate_hz);
    check_attitude_continuous(r);
  }
}

TEST_CASE("time_parameterize: yaw align follows a level turn faster than the yaw rate limit",
          "[trajectory]") {
  // A settled circle of 1.5 m at 3 m/s turns at 2 rad/s, past pathsim's 1.5 rad/s yaw limit, far
  // from the thrust axis: the bridge took every sample for undefined and held yaw 0 (body x up
  // to 180 deg off the way it flies). Align follows it: body x along the velocity.
  const qpath::Vehicle v;
  const qpath::Path circle = qpath::test::compile(
      "name: tight\nclosed: true\nstart: {position_m: [0, 0, -10], settled: true}\n"
      "defaults: {radius_m: 1.5}\ncommands:\n  - turn: {angle_deg: 360}\n");
  qpath::TrajectoryOptions o;
  o.yaw = qpath::sim::YawMode::kAlignWithPath;
  const auto s = qpath::time_parameterize(circle, v, qpath::constant_speed_profile(circle, 3.0), o);
  check_attitude_continuous(s);
  double least = 1.0;
  for (const auto& x : s) {
    least = std::min(least, x.v_N.normalized().dot(x.q_NB * Eigen::Vector3d::UnitX()));
  }
  CHECK(least > 0.8);  // (0.89: drag tilts the thrust off the turn plane; yaw 0 gave -1)
}

TEST_CASE("time_parameterize: align_error_rad is body x's angle from P T, and the note says so",
          "[trajectory]") {
  // A steep spiral (a 70 deg climb round a 0.8 m cylinder): at 5 m/s align's heading turns at
  // 2.6 rad/s near the thrust axis, past the 1.5 rad/s yaw limit, for three turns; the bridge
  // cannot follow it, and the note says how far off body x is. At 3 m/s it follows (no note).
  const qpath::Vehicle v;
  const qpath::Path spiral = qpath::test::compile(
      "name: steep\nstart: {position_m: [0, 0, -5], heading_deg: 90}\n"
      "defaults: {radius_m: 5}\ncommands:\n  - straight: {length_m: 10}\n"
      "  - climb: {by_deg: 70}\n  - helix: {angle_deg: 1080, cylinder_radius_m: 0.8}\n"
      "  - climb: {to_deg: 0}\n  - straight: {length_m: 10}\n");
  qpath::TrajectoryOptions o;
  o.yaw = qpath::sim::YawMode::kAlignWithPath;
  o.rate_hz = 50.0;
  for (const double speed : {3.0, 5.0}) {
    INFO(speed << " m/s");
    const auto s =
        qpath::time_parameterize(spiral, v, qpath::constant_speed_profile(spiral, speed), o);
    int bridged = 0;
    double worst = 0.0;
    for (const auto& x : s) {
      const Eigen::Vector3d z = x.q_NB * Eigen::Vector3d::UnitZ(),
                            bx = x.q_NB * Eigen::Vector3d::UnitX();
      const Eigen::Vector3d t = x.v_N.normalized();
      const Eigen::Vector3d across = t - t.dot(z) * z;
      if (across.norm() < qpath::kAlignMinAcross) {
        CHECK((std::isnan(x.align_error_rad) || x.align_error_rad == 0.0));
        continue;
      }
      // Body x turned from P T about z_B by the error (0 where align is followed).
      const double angle =
          std::atan2(across.normalized().cross(bx).dot(z), across.normalized().dot(bx));
      CHECK(std::abs(std::remainder(angle - x.align_error_rad, 2 * M_PI)) < 1e-6);
      if (x.align_bridged) ++bridged;
      if (!x.align_bridged) CHECK(x.align_error_rad == 0.0);
      worst = std::max(worst, std::abs(x.align_error_rad));
    }
    const std::string note = qpath::format_align_note(s);
    if (speed == 3.0) {
      CHECK(bridged == 0);
      CHECK(note.empty());
    } else {
      CHECK(bridged > 300);  // (of 761 samples: the whole spiral)
      CHECK(worst > 3.0);    // (the nose sweeps back and forth: up to 180 deg off)
      CHECK_THAT(note, Catch::Contains("bridged for") && Catch::Contains("too fast for the nose"));
      CHECK_THAT(note, Catch::Contains("in 1 stretch ("));
    }
  }
  // Yaw zero has no align error.
  o.yaw = qpath::sim::YawMode::kZeroRate;
  for (const auto& x :
       qpath::time_parameterize(spiral, v, qpath::constant_speed_profile(spiral, 5.0), o)) {
    CHECK(x.align_error_rad == 0.0);
  }
}

TEST_CASE("planned_profile_mismatch: a plan's own rows follow its motion, thinned ones do not",
          "[trajectory]") {
  const qpath::Vehicle v;
  const qpath::Path track = compile_file("paths/race_track.yaml");
  qpath::SpeedProfileOptions o;
  o.jerk_max_mps3 = 4.0;
  o.start_speed_mps = 0.0;
  const qpath::SpeedProfile plan = qpath::speed_profile(track, v, o).profile;
  REQUIRE(plan.planned());
  CHECK_FALSE(qpath::planned_profile_mismatch(plan));
  CHECK(qpath::plan_mismatch_note(plan).empty());
  // Every 500th row (5 m apart): the check interpolated the rows (FEASIBLE), the trajectory
  // stopped at l = 210 m ("before the end"), pathsim flew 28.7 s; nothing said why.
  qpath::SpeedProfile thinned = qpath::test::every_nth_point(plan, 500);
  const auto m = qpath::planned_profile_mismatch(thinned);
  REQUIRE(m);
  CHECK(m->l_m == Approx(20.0));  // (where the plan's acceleration ramp ends, at 1.5 m/s^2)
  CHECK(std::abs(m->reached_speed_mps - m->row_speed_mps) >
        qpath::plan_speed_tolerance_mps(m->row_speed_mps));
  CHECK_THAT(qpath::plan_mismatch_note(thinned), Catch::Contains("do not follow its own motion"));
  // Without its acceleration and jerk it is an unplanned profile, flown v^2 linear.
  thinned.accel_mps2.clear();
  thinned.jerk_mps3.clear();
  CHECK_FALSE(qpath::planned_profile_mismatch(thinned));
}

TEST_CASE("time_parameterize: plans that end at rest arrive (seeded accelerations and jerks)",
          "[trajectory]") {
  // The final stop of a plan at rest: its last row's motion (a jerk of 1e-15 from rounding)
  // stops short of the end by up to a sample, and a quadratic's cancellation put the stop at
  // 0.049 s instead of 0.119 s; a decelerating interval whose distance rises and falls again
  // was bracketed past its window into the cubic's far root (1e15 s). 18 of 96 plans from
  // pathcheck had no trajectory ("stops before the end", "1.9e17 samples").
  const qpath::Vehicle v;
  std::mt19937 random(1224);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  int count = 0;
  for (const char* name : {"paths/race_track.yaml", "paths/circle.yaml", "paths/flip_loop.yaml",
                           "paths/vertical_loop.yaml", "paths/mixed_3d.yaml"}) {
    const qpath::Path path = compile_file(name);
    for (int trial = 0; trial < 4; ++trial) {
      qpath::SpeedProfileOptions o;
      // (A jerk of 51 with 2.7 m/s^2 ramps to rest over 5 mm, within a sample: trial 3.)
      o.jerk_max_mps3 = trial == 0 ? 13.3 : trial == 3 ? 51.134 : 2.0 + 98.0 * uniform(random);
      o.accel_max_mps2 = trial == 0 ? 0.972 : trial == 3 ? 2.728 : 0.5 + 5.5 * uniform(random);
      o.end_speed_mps = 0.0;
      if (trial != 2) o.start_speed_mps = 0.0;
      INFO(name << ": jerk " << *o.jerk_max_mps3 << ", accel " << o.accel_max_mps2);
      const qpath::SpeedProfileResult r = qpath::speed_profile(path, v, o);
      const qpath::SpeedProfile& plan = r.profile;
      CHECK_FALSE(qpath::planned_profile_mismatch(plan));
      const auto s = qpath::time_parameterize(path, v, plan);
      // It arrives at the end at rest, with no acceleration, when the plan says: a stop whose
      // last ramp of jerk lay between the last two rows braked at full acceleration from the row
      // before and stopped short (the flip loop at jerk 51: 1.3 mm, 16.480 s of 16.534).
      CHECK(s.back().l_m == Approx(path.length_m()).margin(1e-9));
      // (The rows' motion, one switch of jerk from row to row, follows the plan to 1e-5 s and
      // 1e-3 m/s^2 where the last ramp spans rows.)
      CHECK(s.back().t_s == Approx(r.lap_time_s).epsilon(1e-5));
      CHECK(std::abs(s.back().l_ddot_mps2) < 0.01 * o.accel_max_mps2);
      CHECK(s.back().l_dot_mps < 1e-6);
      ++count;
    }
  }
  CHECK(count == 20);
}

TEST_CASE("time_parameterize: the attitude's sign is continuous in both yaw modes",
          "[trajectory]") {
  // Eigen's quaternion from a matrix picks a sign per sample: it flipped on the race track.
  const qpath::Vehicle v;
  for (const char* name : {"paths/race_track.yaml", "paths/flip_loop.yaml", "paths/helix.yaml"}) {
    const qpath::Path path = compile_file(name);
    for (const auto yaw : {qpath::sim::YawMode::kZeroRate, qpath::sim::YawMode::kAlignWithPath}) {
      qpath::TrajectoryOptions o;
      o.yaw = yaw;
      const auto s = qpath::time_parameterize(path, v, qpath::constant_speed_profile(path, 6.0), o);
      INFO(name);
      for (std::size_t k = 0; k + 1 < s.size(); ++k) REQUIRE(s[k].q_NB.dot(s[k + 1].q_NB) >= 0.0);
    }
  }
}

TEST_CASE("mission_waypoints: a planned profile's leg times are the trajectory's (seeded)",
          "[trajectory]") {
  // Timed v^2 linear, the first leg of a plan from hover was set to 2.882 m/s where the
  // trajectory flies it at 2.740, and legs were up to 14.9 % off.
  const qpath::Vehicle v;
  std::mt19937 random(404);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (const char* name : {"paths/race_track.yaml", "paths/helix.yaml", "paths/mixed_3d.yaml"}) {
    const qpath::Path path = compile_file(name);
    qpath::SpeedProfileOptions p;
    p.start_speed_mps = 0.0;
    p.end_speed_mps = 0.0;
    p.accel_max_mps2 = 1.0 + 2.0 * uniform(random);
    p.jerk_max_mps3 = 2.0 + 6.0 * uniform(random);
    const qpath::SpeedProfile profile = qpath::speed_profile(path, v, p).profile;
    REQUIRE(profile.planned());
    const std::vector<qpath::Waypoint> w = qpath::mission_waypoints(path, profile);
    qpath::TrajectoryOptions o;
    o.rate_hz = 1000.0;
    const auto s = qpath::time_parameterize(path, v, profile, o);
    INFO(name << ": accel " << p.accel_max_mps2 << ", jerk " << *p.jerk_max_mps3);
    // Each waypoint is reached when the trajectory reaches its arclength (linear between its
    // samples: within 1e-4 s at 1 kHz).
    double t = 0.0, worst = 0.0;
    std::size_t k = 0;
    for (std::size_t i = 1; i < w.size(); ++i) {
      REQUIRE(w[i].leg_speed_mps > 0.0);
      t += (w[i].r_N - w[i - 1].r_N).norm() / w[i].leg_speed_mps;
      while (k + 2 < s.size() && s[k + 1].l_m < w[i].l_m) ++k;
      const double u = (w[i].l_m - s[k].l_m) / (s[k + 1].l_m - s[k].l_m);
      worst = std::max(worst, std::abs(t - (s[k].t_s + u * (s[k + 1].t_s - s[k].t_s))));
    }
    CHECK(worst < 1e-4);
    CHECK(t == Approx(s.back().t_s).epsilon(1e-9));
  }
}
