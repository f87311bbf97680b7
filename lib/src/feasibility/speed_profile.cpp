#include "qpath/feasibility/speed_profile.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <tuple>

#include <fmt/format.h>

#include "qpath/feasibility/jerk_limit.hpp"
#include "qpath/source_location.hpp"

namespace qpath {

namespace {

// A column of the profile at l: linear between its points, clamped to the ends.
double interpolate(const std::vector<double>& l_m, const std::vector<double>& column, double l) {
  if (l_m.empty() || column.size() != l_m.size()) return 0.0;
  if (std::isnan(l)) return NAN;  // (no interval holds it)
  if (l <= l_m.front()) return column.front();
  if (l >= l_m.back()) return column.back();
  const auto it = std::upper_bound(l_m.begin(), l_m.end(), l);
  const std::size_t i = static_cast<std::size_t>(it - l_m.begin());
  const double s = (l - l_m[i - 1]) / (l_m[i] - l_m[i - 1]);
  return column[i - 1] + s * (column[i] - column[i - 1]);
}

}  // namespace

double SpeedProfile::speed_at(double l) const {
  return interpolate(l_m, speed_mps, l);
}
double SpeedProfile::flown_speed_at(double l) const {
  if (l_m.empty() || speed_mps.size() != l_m.size()) return 0.0;
  if (std::isnan(l)) return NAN;  // (no interval holds it)
  if (l <= l_m.front()) return speed_mps.front();
  if (l >= l_m.back()) return speed_mps.back();
  const auto it = std::upper_bound(l_m.begin(), l_m.end(), l);
  const std::size_t i = static_cast<std::size_t>(it - l_m.begin()) - 1;
  if (l == l_m[i]) return speed_mps[i];
  const double v2 = speed_mps[i] * speed_mps[i] + 2.0 * interval_accel_mps2(i) * (l - l_m[i]);
  return std::sqrt(std::max(0.0, v2));
}
double SpeedProfile::interval_accel_mps2(std::size_t i) const {
  const double v0 = speed_mps[i], v1 = speed_mps[i + 1];
  return (v1 * v1 - v0 * v0) / (2.0 * (l_m[i + 1] - l_m[i]));
}
double SpeedProfile::accel_at(double l) const {
  return beyond_ends(l) ? 0.0 : interpolate(l_m, accel_mps2, l);
}
double SpeedProfile::jerk_at(double l) const {
  return beyond_ends(l) ? 0.0 : interpolate(l_m, jerk_mps3, l);
}
bool SpeedProfile::beyond_ends(double l) const {
  if (l_m.empty()) return false;
  const double tolerance = 1e-6 * std::max(1.0, l_m.back() - l_m.front());
  return l < l_m.front() - tolerance || l > l_m.back() + tolerance;
}

namespace {

using Eigen::Vector3d;

// The profile stays this much (relative) inside every limit, so that checking it (an unplanned
// one with l_ddot and l_dddot from finite differences) passes.
constexpr double kSlack = 1e-5;

// Rounds of lowering a jerk-limited plan's speeds and accelerations near the places where it
// falls short, and how much each round takes away (speed, acceleration limit, at most down to
// kLeastAccelShare of --accel-max).
constexpr int kRepairRounds = 30;
constexpr double kRepairSpeedFactor = 0.95, kRepairAccelFactor = 0.8, kLeastAccelShare = 0.05;

// The limit with the smallest margin at one sample at constant speed.
Limit worst_limit_at(const SampleGeometry& g, double V, const Vehicle& v) {
  return requirement_at(g, {V, 0.0, 0.0}, v).worst_limit();
}

// Top of the lowest feasible speed interval of one sample: step up from hover, then bisect.
std::pair<double, Limit> pointwise_limit(const SampleGeometry& g, const Vehicle& v,
                                         const SpeedProfileOptions& o) {
  if (constant_speed_margin(g, 0.0, v) < o.margin) return {0.0, worst_limit_at(g, 0.0, v)};
  double ok = 0.0;
  double bad = -1.0;
  for (double V = o.scan_step_mps; V < o.speed_max_mps + o.scan_step_mps; V += o.scan_step_mps) {
    const double speed = std::min(V, o.speed_max_mps);
    if (constant_speed_margin(g, speed, v) < o.margin) {
      bad = speed;
      break;
    }
    ok = speed;
    if (speed >= o.speed_max_mps) break;
  }
  if (bad < 0.0) return {o.speed_max_mps, Limit::kThrustMax};
  for (int i = 0; i < 40 && bad - ok > 1e-6; ++i) {
    const double mid = 0.5 * (ok + bad);
    (constant_speed_margin(g, mid, v) >= o.margin ? ok : bad) = mid;
  }
  return {ok, worst_limit_at(g, bad, v)};
}

// Largest forward acceleration and largest deceleration (both >= 0) at speed V that keep the
// thrust within its maximum: |t0 + a T| <= R, with t0 the thrust at constant speed.
std::pair<double, double> thrust_accel_bounds(const SampleGeometry& g, double V, const Vehicle& v,
                                              double margin) {
  const Vector3d gravity(0.0, 0.0, v.gravity_mps2);
  const Vector3d t0 = V * V * g.kappa_N + v.c_d_1ps * V * g.T_N - gravity;
  const double R = (1.0 - margin) * v.delta_T_max * std::abs(v.a_z_mps2);
  const double b = t0.dot(g.T_N);
  const double disc = b * b - t0.squaredNorm() + R * R;
  if (disc < 0.0) return {0.0, 0.0};
  const double root = std::sqrt(disc);
  return {std::max(0.0, -b + root), std::max(0.0, b + root)};
}

// The lowest of v within w metres of each point l (around the lap on a closed path): a limit
// that holds wherever a window of that reach is averaged (a sliding minimum, O(n)).
std::vector<double> lowest_within(const std::vector<double>& l, const std::vector<double>& v,
                                  double w, bool closed) {
  const std::size_t n = l.size();
  const double length = l.back() - l.front();
  std::vector<std::pair<double, double>> points;  // (l, v), increasing l
  for (std::size_t i = 0; closed && i < n; ++i) {
    if (l[i] - length >= l.front() - w && i + 1 < n) points.emplace_back(l[i] - length, v[i]);
  }
  for (std::size_t i = 0; i < n; ++i) points.emplace_back(l[i], v[i]);
  for (std::size_t i = 1; closed && i < n; ++i) {
    if (l[i] + length <= l.back() + w) points.emplace_back(l[i] + length, v[i]);
  }
  std::deque<std::size_t> window;  // indices of points, their v increasing
  std::vector<double> out(n);
  std::size_t next = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (; next < points.size() && points[next].first <= l[i] + w; ++next) {
      while (!window.empty() && points[window.back()].second >= points[next].second) {
        window.pop_back();
      }
      window.push_back(next);
    }
    while (points[window.front()].first < l[i] - w) window.pop_front();
    out[i] = points[window.front()].second;
  }
  return out;
}

// The forward and backward passes under the speeds `top`, with the acceleration at sample i at
// most accel_max[i] and within the thrust's bounds at accel_margin; periodic: round a closed lap.
std::vector<double> accel_limited_passes(const std::vector<SampleGeometry>& geometry,
                                         std::vector<double> v, const Vehicle& vehicle,
                                         const std::vector<double>& accel_max, double accel_margin,
                                         bool periodic) {
  const std::size_t n = geometry.size();
  const auto accel = [&](std::size_t i, double V) {
    return std::min(accel_max[i], thrust_accel_bounds(geometry[i], V, vehicle, accel_margin).first);
  };
  const auto decel = [&](std::size_t i, double V) {
    return std::min(accel_max[i],
                    thrust_accel_bounds(geometry[i], V, vehicle, accel_margin).second);
  };
  const auto forward = [&] {
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const double ds = geometry[i + 1].l_m - geometry[i].l_m;
      // The step's acceleration must suit both of its ends.
      const double reach = std::sqrt(v[i] * v[i] + 2.0 * accel(i, v[i]) * ds);
      const double a = std::min(accel(i, v[i]), accel(i + 1, reach));
      v[i + 1] = std::min(v[i + 1], std::sqrt(v[i] * v[i] + 2.0 * a * ds));
    }
  };
  const auto backward = [&] {
    for (std::size_t i = n - 1; i > 0; --i) {
      const double ds = geometry[i].l_m - geometry[i - 1].l_m;
      const double reach = std::sqrt(v[i] * v[i] + 2.0 * decel(i, v[i]) * ds);
      const double a = std::min(decel(i, v[i]), decel(i - 1, reach));
      v[i - 1] = std::min(v[i - 1], std::sqrt(v[i] * v[i] + 2.0 * a * ds));
    }
  };
  if (!periodic || n < 2) {
    forward();
    backward();
  } else {
    // l = 0 and l = L are one place: each pass goes round until its value there is the same at
    // both ends. A forward lap only lowers v.back() if its chain from v.front() never meets a
    // limit, and then (accelerations >= 0) v.back() >= v.front(); likewise backward. So a pass
    // settles in two or three laps; the cap only guards against rounding.
    constexpr int kMaxLaps = 8;
    for (int lap = 0; lap < kMaxLaps; ++lap) {
      v.front() = std::min(v.front(), v.back());
      forward();
      if (v.back() >= v.front()) break;
    }
    // Lowering the end keeps every forward step; the backward pass then brakes into it.
    v.back() = std::min(v.back(), v.front());
    for (int lap = 0; lap < kMaxLaps; ++lap) {
      v.back() = std::min(v.back(), v.front());
      backward();
      if (v.front() >= v.back()) break;
    }
    // Braking only lowers v.front() (v.front() <= v.back() after a lap): exactly periodic.
    v.front() = v.back() = std::min(v.front(), v.back());
  }
  return v;
}

// A given end speed, held where the averaged motion's mean would otherwise miss it: the
// plan's speeds within the window's half (at that speed) and one sample of the end, marked as
// held (the repair never lowers them).
void hold_end_speed(const std::vector<double>& l, double window_s, double speed, bool at_start,
                    std::vector<double>& top, std::vector<bool>& held) {
  const std::size_t n = l.size();
  const double reach = speed * 0.5 * window_s + (n > 1 ? l[1] - l[0] : 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double from_end = at_start ? l[i] - l.front() : l.back() - l[i];
    if (from_end <= reach) {
      top[i] = std::min(top[i], speed);
      held[i] = true;
    }
  }
}

// How a plan is made and checked: the passes under `top` with the acceleration limit
// `accel_cap`, then (with a jerk limit) the average over window_s. The repair lowers `top`
// and `accel_cap`.
struct Planner {
  const Path& path;
  const Vehicle& vehicle;
  const std::vector<SampleGeometry>& geometry;
  const std::vector<double>& l;
  std::optional<double> jerk_max_mps3;
  double window_s;
  bool periodic;
  double check_margin;            // the margin asked for, which the plan's check requires
  std::vector<double> top;        // the speeds the plan stays under
  std::vector<bool> held;         // speeds a given end speed holds (never lowered)
  std::vector<double> accel_cap;  // acceleration limit per sample

  // The plan with the thrust's acceleration bounds at accel_margin.
  AveragedMotion plan(double accel_margin) const {
    const std::vector<double> v =
        accel_limited_passes(geometry, top, vehicle, accel_cap, accel_margin, periodic);
    AveragedMotion planned{{l, v, {}, {}}, 0.0};
    for (std::size_t i = 0; i + 1 < l.size(); ++i) {
      const double mean = 0.5 * (v[i] + v[i + 1]);
      planned.duration_s += mean > 0.0 ? (l[i + 1] - l[i]) / mean : INFINITY;
    }
    if (jerk_max_mps3 && std::isfinite(planned.duration_s)) {
      planned = average_in_time(planned.profile, window_s, periodic);
    }
    return planned;
  }
  // The plan's check as it is flown (its own speed, acceleration and jerk); keep: per sample.
  CheckReport check(const AveragedMotion& m, bool keep) const {
    return check_progression(path, vehicle, progression_along(path, m.profile),
                             {check_margin, keep});
  }
};

// Repairs a jerk-limited plan short of the margin where the thrust's bound does not see it (the
// tilt rate, the thrust rate, the minimum thrust: the flip loop at J = 60 needed 4.0 rad/s of
// 3.5 at its top): round by round, the speeds within the window's reach of each place short of
// the margin are lowered by 5 % (not those a given end speed holds) and the acceleration limit
// there by 20 %, which lowers the jerk with it (|j| <= 2 a / tau), from the plan at plan_margin.
// Feasibility need not be monotone in speed; where the rounds do not make it feasible, the plan
// with the best worst margin is kept, its check says where and why. Returns the rounds taken.
int repair_plan(Planner& p, double plan_margin, double accel_max_mps2, AveragedMotion& planned,
                CheckReport& check) {
  const std::size_t n = p.l.size();
  AveragedMotion best = planned;
  CheckReport best_check = check;
  const double reach = *std::max_element(p.top.begin(), p.top.end()) * p.window_s;
  const double length = p.l.back() - p.l.front();
  int round = 0;
  for (CheckReport detail = p.check(planned, true); round < kRepairRounds; ++round) {
    std::vector<double> short_at;  // the places short of the margin
    for (const Requirement& r : detail.samples) {
      if (!(r.worst_margin() >= p.check_margin)) short_at.push_back(r.l_m);
    }
    if (short_at.empty()) break;
    std::vector<bool> lower(n, false);
    for (const double at : short_at) {
      for (const double shift : {0.0, -length, length}) {
        if (shift != 0.0 && !p.periodic) continue;
        const auto from = std::lower_bound(p.l.begin(), p.l.end(), at + shift - reach);
        const auto to = std::upper_bound(p.l.begin(), p.l.end(), at + shift + reach);
        for (auto it = from; it < to; ++it)
          lower[static_cast<std::size_t>(it - p.l.begin())] = true;
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!lower[i]) continue;
      if (!p.held[i]) p.top[i] *= kRepairSpeedFactor;
      p.accel_cap[i] =
          std::max(kLeastAccelShare * accel_max_mps2, p.accel_cap[i] * kRepairAccelFactor);
    }
    if (p.periodic) p.top.front() = p.top.back() = std::min(p.top.front(), p.top.back());
    planned = p.plan(plan_margin);
    if (!planned.profile.planned()) break;  // (it stops: the window does not average it)
    detail = p.check(planned, true);
    if (detail.worst_margin > best_check.worst_margin || detail.feasible) {
      best = planned;
      best_check = detail;
    }
    if (detail.feasible) break;
  }
  planned = best;
  check = std::move(best_check);
  check.samples.clear();
  return round + (check.feasible ? 1 : 0);
}

}  // namespace

void validate_speed_profile_options(const SpeedProfileOptions& o) {
  constexpr const char* kWhat = "speed profile";
  require_check_inputs(kWhat, o.margin);
  // (Written so that NaN fails every range.)
  const auto require = [kWhat](const char* quantity, double value, double lo, double hi,
                               const char* unit) {
    if (!(value >= lo && value <= hi)) {
      throw InputError(fmt::format("{}: expected {} in [{:g}, {:g}] {}, got {}", kWhat, quantity,
                                   lo, hi, unit, value));
    }
  };
  require("an acceleration limit", o.accel_max_mps2, kMinProfileAccelMps2, kMaxProfileAccelMps2,
          "m/s^2");
  require("a speed cap", o.speed_max_mps, kMinSpeedCapMps, kMaxSpeedMps, "m/s");
  if (o.start_speed_mps) require("a start speed", *o.start_speed_mps, 0.0, kMaxSpeedMps, "m/s");
  if (o.end_speed_mps) require("an end speed", *o.end_speed_mps, 0.0, kMaxSpeedMps, "m/s");
  if (!(o.scan_step_mps > 0.0 && o.scan_step_mps <= kMaxSpeedMps)) {
    throw InputError(fmt::format("{}: expected a scan step in (0, {:g}] m/s, got {}", kWhat,
                                 kMaxSpeedMps, o.scan_step_mps));
  }
  if (!o.jerk_max_mps3) return;
  require("a jerk limit", *o.jerk_max_mps3, kMinJerkMps3, kMaxJerkMps3, "m/s^3");
  const double window_s = 2.0 * o.accel_max_mps2 / *o.jerk_max_mps3;
  if (window_s > kMaxJerkWindowS) {
    throw InputError(fmt::format(
        "{}: a jerk limit of {:g} m/s^3 with an acceleration limit of {:g} m/s^2 averages over "
        "2 accel/jerk = {:g} s; expected a window of at most {:g} s (a jerk limit of at least "
        "{:g} m/s^3)",
        kWhat, *o.jerk_max_mps3, o.accel_max_mps2, window_s, kMaxJerkWindowS,
        2.0 * o.accel_max_mps2 / kMaxJerkWindowS));
  }
}

SpeedProfileResult speed_profile(const Path& path, const Vehicle& vehicle,
                                 const SpeedProfileOptions& options) {
  validate_speed_profile_options(options);
  SpeedProfileOptions o = options;
  o.margin += kSlack;
  SpeedProfileResult result;
  const std::vector<SampleGeometry> geometry = sample_geometry(path);
  const std::size_t n = geometry.size();
  result.limit_speed_mps.resize(n);
  result.limit.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto [speed, limit] = pointwise_limit(geometry[i], vehicle, o);
    result.limit_speed_mps[i] = speed;
    result.limit[i] = limit;
  }
  if (n == 0) return result;
  std::vector<double> l(n);
  for (std::size_t i = 0; i < n; ++i) l[i] = geometry[i].l_m;
  const double slowest =
      *std::min_element(result.limit_speed_mps.begin(), result.limit_speed_mps.end());
  result.constant_speed_time_s = slowest > 0.0 ? path.length_m() / slowest : INFINITY;
  const double window_s = o.jerk_max_mps3 ? 2.0 * o.accel_max_mps2 / *o.jerk_max_mps3 : 0.0;
  Planner planner{path,
                  vehicle,
                  geometry,
                  l,
                  o.jerk_max_mps3,
                  window_s,
                  path.closed && !o.start_speed_mps && !o.end_speed_mps,
                  options.margin,
                  result.limit_speed_mps,
                  std::vector<bool>(n, false),
                  std::vector<double>(n, o.accel_max_mps2)};
  // The speeds the profile stays under. Averaging over window_s mixes the speeds of places up
  // to the fastest times window_s apart.
  std::vector<double>& top = planner.top;
  if (o.jerk_max_mps3) {
    top = lowest_within(l, top, *std::max_element(top.begin(), top.end()) * window_s, path.closed);
  }
  // An end speed is a demand, not a cap: beyond what the path allows there it cannot be met.
  for (const auto& [speed, at, where] : {std::tuple{o.start_speed_mps, top.front(), "start"},
                                         std::tuple{o.end_speed_mps, top.back(), "end"}}) {
    if (speed && *speed > at * (1.0 + 1e-12)) {
      throw InputError(fmt::format(
          "a speed of {:.6g} m/s at the {} is more than the vehicle's limits allow there ({:.6g} "
          "m/s{}); expected at most that",
          *speed, where, at, o.jerk_max_mps3 ? " within a jerk-limit window" : ""));
    }
  }
  // The averaged motion's speed at an end is the mean over a window around it: it meets a
  // given end speed exactly where the plan holds that speed for the window's half (at rest it
  // does already: the mean waits at the start until the window begins to move).
  if (o.start_speed_mps) {
    if (o.jerk_max_mps3 && *o.start_speed_mps > 0.0) {
      hold_end_speed(l, window_s, *o.start_speed_mps, true, top, planner.held);
    }
    top.front() = std::min(top.front(), *o.start_speed_mps);
    planner.held.front() = true;
  }
  if (o.end_speed_mps) {
    if (o.jerk_max_mps3 && *o.end_speed_mps > 0.0) {
      hold_end_speed(l, window_s, *o.end_speed_mps, false, top, planner.held);
    }
    top.back() = std::min(top.back(), *o.end_speed_mps);
    planner.held.back() = true;
  }
  AveragedMotion planned = planner.plan(o.margin);
  if (o.jerk_max_mps3 && planned.profile.planned()) {
    CheckReport check = planner.check(planned, false);
    // Averaging mixes the thrust's acceleration bounds of neighbouring speeds, so where they
    // bind the mean may pass them by a little: the passes then keep a wider margin there,
    // doubled until the averaged profile keeps the margin asked for (on the race track, the
    // helix: at most one round).
    for (double extra = 1e-3; !check.feasible && extra < 0.2; extra *= 2.0) {
      planned = planner.plan(o.margin + extra);
      check = planner.check(planned, false);
    }
    if (!check.feasible) {
      result.repair_rounds = repair_plan(planner, o.margin, o.accel_max_mps2, planned, check);
    }
    result.check = std::move(check);
  }
  // Braking for the path near an end can still keep the profile below a given end speed.
  for (const auto& [speed, got, where] :
       {std::tuple{o.start_speed_mps, planned.profile.speed_mps.front(), "start"},
        std::tuple{o.end_speed_mps, planned.profile.speed_mps.back(), "end"}}) {
    if (speed && std::abs(got - *speed) > 1e-9 * std::max(1.0, *speed)) {
      throw InputError(fmt::format(
          "a speed of {:.6g} m/s at the {} cannot be met: the limits and the acceleration limit "
          "nearby allow {:.6g} m/s there; expected at most that",
          *speed, where, got));
    }
  }
  result.profile = planned.profile;
  result.lap_time_s = planned.duration_s;
  result.min_speed_mps =
      *std::min_element(result.profile.speed_mps.begin(), result.profile.speed_mps.end());
  return result;
}

std::string profile_coverage_note(const SpeedProfile& profile, const Path& path) {
  if (profile.l_m.empty()) return "";
  const double length = path.length_m();
  const double tolerance = std::max(path.step_m, 1e-6 * length);
  const double first = profile.l_m.front(), last = profile.l_m.back();
  // (A profile that runs a little past the end, its length rounded up, covers the path.)
  const double past = std::max(path.step_m, 0.01 * length);
  if (first <= tolerance && last >= length - tolerance && last <= length + past) return "";
  if (first <= tolerance && last > length) {
    return fmt::format(
        "the profile runs from l = {:.6g} to {:.6g} m, the path '{}' from 0 to {:.6g} m: its "
        "speeds beyond the path's end are not used (a profile of another path?)",
        first, last, path.name, length);
  }
  return fmt::format(
      "the profile runs from l = {:.6g} to {:.6g} m, the path '{}' from 0 to {:.6g} m: its speed "
      "at {} holds beyond it (a profile of another path?)",
      first, last, path.name, length,
      first > tolerance && last < length - tolerance ? "either end"
      : first > tolerance                            ? "its start"
                                                     : "its end");
}

std::vector<Progression> progression_along(const Path& path, const SpeedProfile& profile) {
  const std::size_t n = path.samples.size();
  std::vector<Progression> out(n);
  if (profile.planned()) {
    for (std::size_t i = 0; i < n; ++i) {
      const double l = path.samples[i].l_m;
      out[i] = {profile.speed_at(l), profile.accel_at(l), profile.jerk_at(l)};
    }
    return out;
  }
  std::vector<double> half_v2(n);
  for (std::size_t i = 0; i < n; ++i) {
    out[i].speed_mps = profile.flown_speed_at(path.samples[i].l_m);
    half_v2[i] = 0.5 * out[i].speed_mps * out[i].speed_mps;
  }
  if (n < 3) return out;
  const auto derivative = [&](const std::vector<double>& f, std::size_t i) {
    const std::size_t a = i == 0 ? 0 : i - 1;
    const std::size_t b = i + 1 == n ? n - 1 : i + 1;
    return (f[b] - f[a]) / (path.samples[b].l_m - path.samples[a].l_m);
  };
  std::vector<double> accel(n);
  for (std::size_t i = 0; i < n; ++i) accel[i] = out[i].accel_mps2 = derivative(half_v2, i);
  for (std::size_t i = 0; i < n; ++i) out[i].jerk_mps3 = out[i].speed_mps * derivative(accel, i);
  return out;
}

}  // namespace qpath
