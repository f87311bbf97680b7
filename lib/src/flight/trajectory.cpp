#include "qpath/flight/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "qpath/flight/heading_bridge.hpp"
#include "qpath/sim/reference_model.hpp"
#include "qpath/source_location.hpp"

namespace qpath {

namespace {

using Eigen::Vector3d;

// Most samples a trajectory may have (10^7: a day at 100 Hz).
constexpr double kMaxSamples = 1e7;

// The progression at one instant.
struct Progress {
  double t_s = 0.0, l_m = 0.0, l_dot = 0.0, l_ddot = 0.0, l_dddot = 0.0;
};

// Distance covered from a point of the profile after u seconds: constant acceleration a for an
// unplanned profile (v^2 linear in l), constant jerk j from the point's own acceleration for a
// planned one; where a plan's jerk differs at the next point, it switches to that jerk j2 once
// (at u1) inside the interval, when the acceleration is such that it arrives at the next point's.
struct Motion {
  double v = 0.0, a = 0.0, j = 0.0;
  //! For an unplanned profile (constant acceleration to the next point's speed), the closed
  //! form of the time to the next point, 2 ds / (v0 + v1) [s]; 0 otherwise.
  double constant_accel_time_s = 0.0;
  double j2 = 0.0;       //!< jerk after the switch [m/s^3]
  double u1 = INFINITY;  //!< time of the switch (never: the interval at one jerk) [s]
  double da = 0.0;       //!< the next point's acceleration less this one's [m/s^2]
  bool switches = false;
  double distance(double u) const {
    if (!(u > u1)) return u * (v + u * (a / 2.0 + u * j / 6.0));
    const double w = u - u1;
    return distance(u1) + w * (speed(u1) + w * (accel(u1) / 2.0 + w * j2 / 6.0));
  }
  double speed(double u) const {
    if (!(u > u1)) return v + u * (a + u * j / 2.0);
    const double w = u - u1;
    return speed(u1) + w * (accel(u1) + w * j2 / 2.0);
  }
  double accel(double u) const { return !(u > u1) ? a + u * j : accel(u1) + (u - u1) * j2; }
  //! The least speed over [0, T]: at the ends, the switch and where the acceleration crosses 0.
  double least_speed(double T) const {
    const double u_switch = std::min(u1, T);
    double least = std::min({speed(0.0), speed(u_switch), speed(T)});
    if (j != 0.0 && -a / j > 0.0 && -a / j < u_switch) least = std::min(least, speed(-a / j));
    if (u1 < T && j2 != 0.0) {
      const double u = u1 - accel(u1) / j2;
      if (u > u1 && u < T) least = std::min(least, speed(u));
    }
    return least;
  }
  double jerk(double u) const { return !(u > u1) ? j : j2; }
  // For an interval of T seconds: the switch that makes the acceleration arrive at a + da.
  void arrive_in(double T) {
    if (switches) u1 = std::clamp((da - j2 * T) / (j - j2), 0.0, T);
  }
};

// The motion from point i of the profile to the next.
Motion motion_at(const SpeedProfile& p, std::size_t i) {
  if (p.planned()) {
    Motion m{p.speed_mps[i], p.accel_mps2[i], p.jerk_mps3[i]};
    m.j2 = p.jerk_mps3[i + 1];
    m.da = p.accel_mps2[i + 1] - p.accel_mps2[i];
    m.switches = m.j2 != m.j;
    return m;
  }
  const double v0 = p.speed_mps[i], v1 = p.speed_mps[i + 1];
  const double ds = p.l_m[i + 1] - p.l_m[i];
  return {v0, p.interval_accel_mps2(i), 0.0, v0 + v1 > 0.0 ? 2.0 * ds / (v0 + v1) : 0.0};
}

// When the motion at one jerk first comes to rest (speed v + a u + j u^2 / 2 down to 0), after
// u = 0; infinity where it never does [s].
double stop_time(const Motion& m) {
  if (m.j == 0.0) return m.a < 0.0 ? -m.v / m.a : INFINITY;
  // The roots of j u^2 / 2 + a u + v = 0, the smaller positive one, in the form that keeps its
  // digits where the jerk is tiny: q / j and 2 v / q, with q = -(a + sign(a) sqrt(disc)).
  const double disc = m.a * m.a - 2.0 * m.j * m.v;
  if (disc < 0.0) return INFINITY;
  const double q = -(m.a + std::copysign(std::sqrt(disc), m.a));
  double best = INFINITY;
  for (const double u : {q / m.j, q != 0.0 ? 2.0 * m.v / q : INFINITY}) {
    if (u > 0.0) best = std::min(best, u);
  }
  return best;
}

// The time over ds at one jerk; or nothing where it does not reach ds (stops short of it). The
// distance grows while the speed is positive, up to the stop: the root of distance(u) = ds there,
// bracketed from the mean of the two speeds and bisected (from rest under a jerk: (6 ds /
// j)^(1/3)). A motion that comes to rest short of ds where the next point is at rest (a plan's
// final stop, up to a sample short of the end, or rounding a few ulps short) arrives at its stop.
std::optional<double> one_jerk_time(const Motion& m, double ds, double v_next) {
  const double stop = stop_time(m);
  if (std::isfinite(stop) && !(m.distance(stop) >= ds)) {
    if (m.constant_accel_time_s > 0.0 && m.distance(m.constant_accel_time_s) >= ds * (1.0 - 1e-9)) {
      return m.constant_accel_time_s;
    }
    if (v_next == 0.0 && m.distance(stop) > 0.0) return stop;
    return std::nullopt;
  }
  const double mean = 0.5 * (m.v + v_next);
  double lo = 0.0, hi = mean > 0.0 ? ds / mean : 1.0;
  for (int i = 0; i < 80 && !(m.distance(hi) >= ds) && hi < stop; ++i) hi *= 2.0;
  hi = std::min(hi, stop);  // (past the stop the distance falls again: a cubic's far root)
  if (!(m.distance(hi) >= ds) || !(hi > 0.0)) return std::nullopt;
  for (int i = 0; i < 100 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (m.distance(mid) < ds ? lo : hi) = mid;
  }
  return hi;
}

// A plan's final stop, where the one jerk of its last row stops short of the end: the stop with
// the switch to the end row's jerk (the ramp of jerk up to no acceleration, which may lie
// between the last two rows). The reach of such a switch rises and falls again with the time,
// so it is not searched by distance: the time at which the motion arrives at the end's
// acceleration at rest (its speed there falls with the time: bisected), taken where it covers
// the interval closer than the one jerk's stop (one_stop_m) and never reverses.
std::optional<double> stop_with_switch(Motion& m, double ds, double one_stop_m, double T1) {
  const auto arriving_speed = [&m](double T) {
    m.arrive_in(T);
    return m.speed(T);
  };
  double lo = 0.0, hi = T1;
  for (int i = 0; i < 80 && arriving_speed(hi) > 0.0; ++i) hi *= 2.0;
  if (!(arriving_speed(hi) <= 0.0)) return std::nullopt;
  for (int i = 0; i < 100 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (arriving_speed(mid) > 0.0 ? lo : hi) = mid;
  }
  arriving_speed(hi);
  const double floor = -1e-9 * (1.0 + std::abs(m.v));
  if (m.least_speed(hi) >= floor && std::abs(m.distance(hi) - ds) < std::abs(one_stop_m - ds)) {
    return hi;
  }
  return std::nullopt;
}

// The time the motion takes over ds (and, for a plan whose jerk differs at the next point, its
// switch): at one jerk, the root of distance(u) = ds, bracketed from the mean of the two speeds
// and bisected (from rest under a jerk: (6 ds / j)^(1/3)). With a switch, the same root with
// the switch that makes the acceleration arrive at the next point's, taken where it also
// arrives nearer the next point's speed and never reverses (a final stop: stop_with_switch;
// else the interval keeps one jerk).
double time_over(Motion& m, double ds, double v_next, double l_m) {
  Motion one = m;
  one.switches = false;
  one.u1 = INFINITY;
  const std::optional<double> T1 = one_jerk_time(one, ds, v_next);
  if (m.switches) {
    const auto reach = [&m](double T) {
      m.arrive_in(T);
      return m.distance(T);
    };
    const double mean = 0.5 * (m.v + v_next);
    double lo = 0.0, hi = T1 ? *T1 : mean > 0.0 ? ds / mean : 1.0;
    // (A plan's interval takes about ds / mean; far beyond it the cubics' other roots lie, of
    // motions that reverse.)
    const double longest = mean > 0.0 ? 8.0 * ds / mean : INFINITY;
    for (int i = 0; i < 80 && !(reach(hi) >= ds) && hi < longest; ++i) hi *= 2.0;
    if (!(reach(hi) >= ds) && mean > 0.0) {
      // The distance at T rises and falls again (a stop near the interval's end): doubling can
      // step over the window where it reaches ds; a finer scan from a quarter of the mean's time
      // finds it.
      for (hi = 0.25 * ds / mean; !(reach(hi) >= ds) && hi < longest; hi *= 1.05) lo = hi;
    }
    if (reach(hi) >= ds) {
      for (int i = 0; i < 100 && hi - lo > 1e-15 * hi; ++i) {
        const double mid = 0.5 * (lo + hi);
        (reach(mid) < ds ? lo : hi) = mid;
      }
      m.arrive_in(hi);
      // (Rounding may leave a stop at the switch a few ulps below zero.)
      const double floor = -1e-9 * (1.0 + std::abs(m.v));
      const bool forward = m.least_speed(hi) >= floor;
      if (forward &&
          (!T1 || (hi <= 2.0 * *T1 && hi >= 0.5 * *T1 &&
                   std::abs(m.speed(hi) - v_next) < std::abs(one.speed(*T1) - v_next)))) {
        return hi;
      }
    }
  }
  if (m.switches && T1 && v_next == 0.0 && one.distance(*T1) < ds) {
    if (const std::optional<double> T = stop_with_switch(m, ds, one.distance(*T1), *T1)) return *T;
  }
  if (!T1) {
    throw InputError(
        fmt::format("the speed profile stops at l = {:.3f} m before the end; a "
                    "trajectory in time cannot pass it",
                    l_m));
  }
  m = one;
  return *T1;
}

// The time at each point of the profile, from 0 at its first, and the motion of each interval.
std::vector<double> times_of(const SpeedProfile& p, std::vector<Motion>* motions = nullptr) {
  const std::size_t n = p.l_m.size();
  std::vector<double> t(n, 0.0);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    Motion m = motion_at(p, i);
    t[i + 1] = t[i] + time_over(m, p.l_m[i + 1] - p.l_m[i], p.speed_mps[i + 1], p.l_m[i]);
    if (motions) motions->push_back(m);
  }
  return t;
}

// The progression through the profile at t = 0, 1/rate, ... and at its end.
std::vector<Progress> progress_in_time(const SpeedProfile& p, double rate_hz) {
  const std::size_t n = p.l_m.size();
  std::vector<Motion> motions;
  const std::vector<double> t = times_of(p, &motions);
  const double total = t.back();
  if (total * rate_hz + 2.0 > kMaxSamples) {
    throw InputError(
        fmt::format("the trajectory would take {:.4g} samples ({:.6g} s at {} Hz), "
                    "more than the limit of {:g}; expected a lower --rate",
                    total * rate_hz + 2.0, total, rate_hz, kMaxSamples));
  }
  std::vector<double> times;
  for (long k = 0; static_cast<double>(k) / rate_hz < total; ++k) {
    times.push_back(static_cast<double>(k) / rate_hz);
  }
  times.push_back(total);
  std::vector<Progress> out;
  std::size_t i = 0;
  for (const double tk : times) {
    while (i + 2 < n && t[i + 1] <= tk) ++i;
    const Motion& m = motions[i];
    const double u = std::clamp(tk - t[i], 0.0, t[i + 1] - t[i]);
    out.push_back({tk, std::clamp(p.l_m[i] + m.distance(u), p.l_m[i], p.l_m[i + 1]),
                   std::max(0.0, m.speed(u)), m.accel(u), m.jerk(u)});
  }
  if (!p.planned() && out.size() > 2) {
    // An unplanned profile's acceleration steps: its jerk over a sample, as the vehicle meets it.
    for (std::size_t k = 0; k < out.size(); ++k) {
      const std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 == out.size() ? k : k + 1;
      out[k].l_dddot = (out[b].l_ddot - out[a].l_ddot) / (out[b].t_s - out[a].t_s);
    }
  }
  return out;
}

// A unit vector along the part of u across the unit z, or nothing when u is (nearly) along z.
bool across(const Vector3d& u, const Vector3d& z, Vector3d& out) {
  const Vector3d w = u - u.dot(z) * z;
  if (w.norm() < 1e-9 * std::max(1.0, u.norm())) return false;
  out = w.normalized();
  return true;
}

}  // namespace

std::string format_align_note(const std::vector<TrajectorySample>& trajectory) {
  double bridged_s = 0.0, first_s = NAN, last_s = NAN, worst_rad = NAN;
  int stretches = 0;
  bool undefined = false;
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const TrajectorySample& s = trajectory[i];
    if (!s.align_bridged) continue;
    if (i == 0 || !trajectory[i - 1].align_bridged) ++stretches;
    if (std::isnan(first_s)) first_s = s.t_s;
    last_s = s.t_s;
    if (i + 1 < trajectory.size()) bridged_s += trajectory[i + 1].t_s - s.t_s;
    if (std::isnan(s.align_error_rad)) {
      undefined = true;
    } else {
      worst_rad = std::isnan(worst_rad) ? std::abs(s.align_error_rad)
                                        : std::max(worst_rad, std::abs(s.align_error_rad));
    }
  }
  if (stretches == 0) return {};
  const double axis_deg = std::asin(kAlignMinAcross) * 180.0 / M_PI;
  const std::string undefined_there =
      fmt::format("within {:.1f} deg of the thrust axis align's heading is undefined", axis_deg);
  const std::string off =
      std::isnan(worst_rad)
          ? undefined_there
          : fmt::format("body x is up to {:.1f} deg off the path's heading there{}{}",
                        worst_rad * 180.0 / M_PI,
                        worst_rad > M_PI / 2 ? ", the turn too fast for the nose to follow" : "",
                        undefined ? "; " + undefined_there : "");
  return fmt::format(
      "yaw align: the heading is bridged for {:.2f} s in {} stretch{} (from t = {:.2f} to {:.2f} "
      "s), where the path's tangent nears the thrust axis or its heading turns faster than the "
      "{:g} rad/s yaw rate limit: {}\n",
      bridged_s, stretches, stretches == 1 ? "" : "es", first_s, last_s,
      sim::YawConfig{}.rate_max_radps, off);
}

std::optional<PlanMismatch> planned_profile_mismatch(const SpeedProfile& p) {
  if (!p.planned() || p.l_m.size() < 2) return std::nullopt;
  std::optional<PlanMismatch> worst;
  double worst_off = 1.0;  // (relative to the tolerance: beyond it only)
  for (std::size_t i = 0; i + 1 < p.l_m.size(); ++i) {
    Motion m = motion_at(p, i);
    const double v_row = p.speed_mps[i + 1];
    double v = NAN;
    try {
      v = m.speed(time_over(m, p.l_m[i + 1] - p.l_m[i], v_row, p.l_m[i]));
    } catch (const InputError&) {
      return PlanMismatch{i + 1, p.l_m[i + 1], NAN, v_row};  // (it stops before the row)
    }
    const double off = std::abs(v - v_row) / plan_speed_tolerance_mps(v_row);
    if (off > worst_off) {
      worst_off = off;
      worst = PlanMismatch{i + 1, p.l_m[i + 1], v, v_row};
    }
  }
  return worst;
}

std::string plan_mismatch_note(const SpeedProfile& profile) {
  const std::optional<PlanMismatch> m = planned_profile_mismatch(profile);
  if (!m) return {};
  return fmt::format(
      "the planned profile's rows do not follow its own motion: from the row before, its "
      "speed, acceleration and jerk reach l = {:.3f} m at {}, the row says {:.4f} m/s. A check "
      "and pathsim read the rows (interpolated between them), a trajectory or mission flies the "
      "motion, so they differ there (a thinned or edited plan, or a jerk too high for its "
      "rows?); expected every row of pathcheck --profile-out --jerk-max, or l_m,speed_mps alone "
      "(flown v^2 linear)",
      m->l_m,
      std::isnan(m->reached_speed_mps) ? std::string("no speed (it stops before)")
                                       : fmt::format("{:.4f} m/s", m->reached_speed_mps),
      m->row_speed_mps);
}

double profile_duration_s(const SpeedProfile& profile) {
  return profile.l_m.size() < 2 ? 0.0 : times_of(profile).back();
}

SpeedProfile profile_over_path(const SpeedProfile& profile, const Path& path) {
  const double length = path.length_m();
  const std::vector<double>& l = profile.l_m;
  if (l.empty() || (l.front() == 0.0 && l.back() == length)) return profile;
  const bool planned = profile.planned();
  // Ends within this of the path's are the path's (profile_coverage_note's tolerance: a profile
  // written to 10 digits ends 7.7e-9 m short, and one that ends at rest would not reach L).
  const double tolerance = std::max(path.step_m, 1e-6 * length);
  // A held stretch's rows start and end this far inside it: the rows beside it keep their own
  // motion, the stretch none (a row's acceleration and jerk are those leaving it).
  const double inset = 1e-9 * std::max(1.0, length);
  SpeedProfile out;
  const auto push = [&](double at, double speed, double accel, double jerk) {
    out.l_m.push_back(at);
    out.speed_mps.push_back(speed);
    if (!planned) return;
    out.accel_mps2.push_back(accel);
    out.jerk_mps3.push_back(jerk);
  };
  // The profile's state at a cut inside it, as a check reads it (an unplanned one's flown speed).
  const auto cut = [&](double at) {
    if (planned) {
      push(at, profile.speed_at(at), profile.accel_at(at), profile.jerk_at(at));
    } else {
      push(at, profile.flown_speed_at(at), 0.0, 0.0);
    }
  };
  if (l.front() > tolerance) {  // held from l = 0: its first speed, no acceleration
    push(0.0, profile.speed_mps.front(), 0.0, 0.0);
    if (planned) push(l.front() - inset, profile.speed_mps.front(), 0.0, 0.0);
  } else if (l.front() < -tolerance) {
    cut(0.0);
  }
  for (std::size_t i = 0; i < l.size(); ++i) {
    // (Its ends within the tolerance are moved onto the path's; rows between them stay.)
    const bool first = i == 0, last = i + 1 == l.size();
    const double at = first && std::abs(l[i]) <= tolerance           ? 0.0
                      : last && std::abs(l[i] - length) <= tolerance ? length
                                                                     : l[i];
    if (at < 0.0 || at > length || (!out.l_m.empty() && !(at > out.l_m.back()))) continue;
    push(at, profile.speed_mps[i], planned ? profile.accel_mps2[i] : 0.0,
         planned ? profile.jerk_mps3[i] : 0.0);
  }
  if (l.back() < length - tolerance) {  // held to the end: its last speed, no acceleration
    if (planned) push(l.back() + inset, profile.speed_mps.back(), 0.0, 0.0);
    push(length, profile.speed_mps.back(), 0.0, 0.0);
  } else if (l.back() > length + tolerance) {
    cut(length);
  }
  return out;
}

double flight_time_s(const SpeedProfile& profile, const Path& path) {
  return profile_duration_s(profile_over_path(profile, path));
}

std::vector<double> profile_times_at(const SpeedProfile& profile, const std::vector<double>& l_m) {
  std::vector<double> out;
  if (profile.l_m.size() < 2) return std::vector<double>(l_m.size(), 0.0);
  std::vector<Motion> motions;
  const std::vector<double> t = times_of(profile, &motions);
  std::size_t i = 0;
  for (const double l : l_m) {
    while (i + 2 < profile.l_m.size() && profile.l_m[i + 1] <= l) ++i;
    // The root of distance(u) = l - l_i within the interval (its distance only grows).
    const double d = l - profile.l_m[i];
    double lo = 0.0, hi = t[i + 1] - t[i];
    if (!(d > 0.0)) hi = 0.0;
    for (int k = 0; k < 100 && hi - lo > 1e-15 * hi && motions[i].distance(hi) > d; ++k) {
      const double mid = 0.5 * (lo + hi);
      (motions[i].distance(mid) < d ? lo : hi) = mid;
    }
    out.push_back(t[i] + hi);
  }
  return out;
}

SpeedProfile constant_speed_profile(const Path& path, double speed_mps) {
  if (!(speed_mps >= 0.0 && speed_mps <= kMaxSpeedMps)) {
    throw InputError(fmt::format("trajectory: expected a speed in [0, {:g}] m/s, got {}",
                                 kMaxSpeedMps, speed_mps));
  }
  SpeedProfile p;
  p.l_m = {0.0, std::max(path.length_m(), 1e-9)};
  p.speed_mps = {speed_mps, speed_mps};
  return p;
}

std::vector<TrajectorySample> time_parameterize(const Path& path, const Vehicle& vehicle,
                                                const SpeedProfile& profile,
                                                const TrajectoryOptions& options) {
  if (!(options.rate_hz >= kMinTrajectoryRateHz && options.rate_hz <= kMaxTrajectoryRateHz)) {
    throw InputError(fmt::format("trajectory rate: expected [{:g}, {:g}] Hz, got {}",
                                 kMinTrajectoryRateHz, kMaxTrajectoryRateHz, options.rate_hz));
  }
  std::vector<TrajectorySample> out;
  const SpeedProfile flown = profile_over_path(profile, path);
  if (path.samples.empty() || flown.l_m.size() < 2) return out;
  const Vector3d gravity(0.0, 0.0, vehicle.gravity_mps2);
  const double a_z = std::abs(vehicle.a_z_mps2);
  const bool align = options.yaw == sim::YawMode::kAlignWithPath;
  // Align's yaw rate limit: pathsim's (its yaw law's) [rad/s].
  const double yaw_rate_max = sim::YawConfig{}.rate_max_radps;
  // Pass 1: the kinematics, the thrust and z_B, and a body x carried without yaw rate (yaw
  // zero's, the frame align's headings are measured in): turned from the sample before by the
  // smallest rotation that takes z_B there, whose axis is across z_B. (z_B starts as at hover,
  // the first sample sets it; x_B along the start's direction, else north, else east.)
  Vector3d x_B = path.samples.front().T(), z_B(0.0, 0.0, 1.0);
  std::vector<Vector3d> carried, z_axes, z_dots, tangents;
  std::vector<double> tangent_across;  // align: |P T| / |T|
  HeadingTrack track;
  for (const Progress& g : progress_in_time(flown, options.rate_hz)) {
    const double l = std::clamp(g.l_m, 0.0, path.length_m());
    const sim::TrajectoryPoint k = sim::path_reference(path, l, g.l_dot, g.l_ddot, g.l_dddot);
    TrajectorySample s;
    s.t_s = g.t_s;
    s.l_m = l;
    s.l_dot_mps = g.l_dot;
    s.l_ddot_mps2 = g.l_ddot;
    s.l_dddot_mps3 = g.l_dddot;
    s.r_N = k.r_N;
    s.v_N = k.v_N;
    s.a_N = k.a_N;
    s.j_N = k.j_N;
    // eq 12-14: the specific thrust and its rate set z_B, delta_T and the tilt rates.
    const Vector3d t = k.a_N - gravity + vehicle.c_d_1ps * k.v_N;
    const Vector3d t_dot = k.j_N + vehicle.c_d_1ps * k.a_N;
    const double thrust = t.norm();
    const Vector3d z_before = z_B;
    if (thrust > 1e-9) z_B = -t / thrust;  // (in free fall z_B is kept)
    s.delta_T = thrust / a_z;
    s.delta_T_dot_1ps = thrust > 1e-9 ? -z_B.dot(t_dot) / a_z : 0.0;
    z_dots.push_back(thrust > 1e-9 ? Vector3d(-(t_dot - z_B.dot(t_dot) * z_B) / thrust)
                                   : Vector3d::Zero());
    const Vector3d toward = Eigen::Quaterniond::FromTwoVectors(z_before, z_B) * x_B;
    Vector3d x_new;
    if (across(toward, z_B, x_new) || across(x_B, z_B, x_new) ||
        across(Vector3d::UnitX(), z_B, x_new) || across(Vector3d::UnitY(), z_B, x_new)) {
      x_B = x_new;
    }
    carried.push_back(x_B);
    z_axes.push_back(z_B);
    if (align) {
      // The heading of P T about z_B from the carried x, and its rate: x_B = P T / |P T| with
      // P = I - z z^T gives r = (T_dot . y - (z . T)(z_dot . y)) / |P T|.
      const PathSample p = path.at(l);
      tangents.push_back(k.T_N);
      const Vector3d tangent_rate = g.l_dot * (p.k1 * p.N1() + p.k2 * p.N2());
      const Vector3d across_T = k.T_N - k.T_N.dot(z_B) * z_B;
      const double length = across_T.norm();
      const Vector3d y_align = length > 1e-9 ? Vector3d(z_B.cross(across_T / length)) : z_B;
      track.t_s.push_back(s.t_s);
      track.angle_rad.push_back(std::atan2(across_T.dot(z_B.cross(x_B)), across_T.dot(x_B)));
      track.rate_radps.push_back(
          length > 1e-9
              ? (tangent_rate.dot(y_align) - z_B.dot(k.T_N) * z_dots.back().dot(y_align)) / length
              : 0.0);
      // (Near the thrust axis the rate grows as 1 / |P T|: there defined only within the limit.
      // Away from it a fast turn is the path's own, and align follows it.)
      const double across = length / k.T_N.norm();
      tangent_across.push_back(across);
      track.defined.push_back(
          across >= kAlignMinAcross &&
          (across >= kAlignNearAxis || std::abs(track.rate_radps.back()) <= yaw_rate_max));
    }
    out.push_back(s);
  }
  // Align is bridged where the tangent is near the thrust axis (or, near it, turns faster than
  // the limit).
  const std::vector<double> exact_heading = track.angle_rad;  // (wrapped as measured)
  const std::vector<bool> bridged =
      align ? bridge_headings(track, yaw_rate_max) : std::vector<bool>{};
  // Pass 2: body x, the attitude (its sign kept: q . q_before >= 0) and the body rates.
  for (std::size_t i = 0; i < out.size(); ++i) {
    TrajectorySample& s = out[i];
    const Vector3d& z = z_axes[i];
    Vector3d x = carried[i];
    // (Align's r is the track's: the bridge's, or pass 1's of P T where it is not bridged.)
    const double r = align ? track.rate_radps[i] : 0.0;
    if (align && bridged[i]) {
      const double angle = track.angle_rad[i];
      x = std::cos(angle) * x + std::sin(angle) * z.cross(x);
      s.align_bridged = true;
      const double off = angle - exact_heading[i];
      s.align_error_rad = tangent_across[i] >= kAlignMinAcross
                              ? off - 2.0 * M_PI * std::round(off / (2.0 * M_PI))
                              : NAN;
    } else if (align) {
      across(tangents[i], z, x);
    }
    const Vector3d y = z.cross(x);
    Eigen::Matrix3d R;
    R << x, y, z;
    s.q_NB = Eigen::Quaterniond(R).normalized();
    if (i > 0 && s.q_NB.dot(out[i - 1].q_NB) < 0.0) s.q_NB.coeffs() *= -1.0;
    s.yaw_rad = std::atan2(R(1, 0), R(0, 0));
    // z_dot = omega x z_B = q x_B - p y_B; x_dot . y_B = r.
    s.omega_B_radps.x() = -z_dots[i].dot(y);
    s.omega_B_radps.y() = z_dots[i].dot(x);
    s.omega_B_radps.z() = r;
  }
  return out;
}

}  // namespace qpath
