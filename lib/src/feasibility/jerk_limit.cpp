#include "qpath/feasibility/jerk_limit.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

#include <fmt/format.h>

#include "qpath/source_location.hpp"

namespace qpath {

namespace {

// A stretch of constant acceleration: l(t0 + u) = l0 + v0 u + a u^2 / 2 from t0 to the next
// stretch's t0 (for ever after the last one).
struct Stretch {
  double t0 = 0.0, l0 = 0.0, v0 = 0.0, a = 0.0;
  double area0 = 0.0;  //!< integral of l over time from the first stretch's t0 to t0 [m s]
};

// The motion l(t) made of stretches, with its speed, acceleration and time integral.
class Motion {
 public:
  explicit Motion(std::vector<Stretch> stretches) : s_(std::move(stretches)) {
    for (std::size_t k = 1; k < s_.size(); ++k) {
      const Stretch& p = s_[k - 1];
      const double u = s_[k].t0 - p.t0;
      s_[k].area0 = p.area0 + p.l0 * u + p.v0 * u * u / 2.0 + p.a * u * u * u / 6.0;
    }
  }
  double position(double t) const {
    const Stretch& s = at(t);
    const double u = t - s.t0;
    return s.l0 + s.v0 * u + s.a * u * u / 2.0;
  }
  double speed(double t) const {
    const Stretch& s = at(t);
    return s.v0 + s.a * (t - s.t0);
  }
  // Right-continuous: at a switch, the acceleration after it.
  double accel(double t) const { return at(t).a; }
  // Left-continuous: at a switch, the acceleration before it.
  double accel_before(double t) const {
    const auto it = std::lower_bound(s_.begin(), s_.end(), t,
                                     [](const Stretch& s, double v) { return s.t0 < v; });
    return it == s_.begin() ? s_.front().a : std::prev(it)->a;
  }
  double area(double t) const { return area(t, index(t, 0, s_.size() - 1)); }
  // The integral of l up to t, in stretch k (index(t, ...)).
  double area(double t, std::size_t k) const {
    const Stretch& s = s_[k];
    const double u = t - s.t0;
    return s.area0 + s.l0 * u + s.v0 * u * u / 2.0 + s.a * u * u * u / 6.0;
  }
  // The index of the last stretch that starts at or before t (0 for earlier t), known to lie in
  // [from, to]: index(t) of times t1 <= t <= t2 lies between index(t1) and index(t2).
  std::size_t index(double t, std::size_t from, std::size_t to) const {
    const auto it = std::upper_bound(s_.begin() + static_cast<std::ptrdiff_t>(from),
                                     s_.begin() + static_cast<std::ptrdiff_t>(to) + 1, t,
                                     [](double v, const Stretch& s) { return v < s.t0; });
    return it == s_.begin() ? 0 : static_cast<std::size_t>(it - s_.begin()) - 1;
  }
  std::size_t last_index() const { return s_.size() - 1; }

 private:
  const Stretch& at(double t) const { return s_[index(t, 0, s_.size() - 1)]; }
  std::vector<Stretch> s_;
};

// The mean of l over the window [t - h, t + h] (window_s = 2 h), with the stretches of both ends.
// The bisection below narrows a bracket of such times; the stretches of the times inside it lie
// between those of its ends, so each is found in a shrinking range (the same stretch, the same
// bits as a search of all of them, in a few steps once the bracket is narrow).
struct WindowMean {
  double t = 0.0;
  std::size_t back = 0, front = 0;  // the stretches of t - h and t + h
  double mean = 0.0;
};
WindowMean window_mean(const Motion& m, double t, double h, double window_s, const WindowMean& lo,
                       const WindowMean& hi) {
  WindowMean w{t, m.index(t - h, lo.back, hi.back), m.index(t + h, lo.front, hi.front), 0.0};
  w.mean = (m.area(t + h, w.front) - m.area(t - h, w.back)) / window_s;
  return w;
}

// The stretches of one pass over the profile from t = 0 (v^2 linear in l between its points:
// constant acceleration, time 2 ds / (v_i + v_i+1)).
std::vector<Stretch> stretches_of(const SpeedProfile& p) {
  std::vector<Stretch> out;
  double t = 0.0;
  for (std::size_t i = 0; i + 1 < p.l_m.size(); ++i) {
    const double ds = p.l_m[i + 1] - p.l_m[i];
    const double sum = p.speed_mps[i] + p.speed_mps[i + 1];
    if (!(sum > 0.0)) {
      throw InputError(
          fmt::format("the speed profile stops at l = {:.3f} m, between its ends; a "
                      "motion in time cannot pass it",
                      p.l_m[i]));
    }
    const double a =
        (p.speed_mps[i + 1] * p.speed_mps[i + 1] - p.speed_mps[i] * p.speed_mps[i]) / (2.0 * ds);
    out.push_back({t, p.l_m[i], p.speed_mps[i], a});
    t += 2.0 * ds / sum;
  }
  out.push_back({t, p.l_m.back(), p.speed_mps.back(), 0.0});  // on at the end speed
  return out;
}

// The profile's motion over all time, from the stretches of its one pass: laps before and after
// it (periodic), or its end speeds held before and after it.
Motion whole_motion(const SpeedProfile& p, std::vector<Stretch> lap, double window_s,
                    bool periodic) {
  const double T = lap.back().t0;
  const double L = p.l_m.back() - p.l_m.front();
  std::vector<Stretch> all;
  if (periodic) {
    lap.pop_back();  // the next lap goes on from there
    const int laps = 1 + static_cast<int>(std::ceil(window_s / T));
    for (int k = -laps; k <= laps; ++k) {
      for (Stretch s : lap) {
        s.t0 += k * T;
        s.l0 += k * L;
        all.push_back(s);
      }
    }
    return Motion(std::move(all));
  }
  const double v0 = p.speed_mps.front();
  all.push_back({-2.0 * window_s, p.l_m.front() - 2.0 * window_s * v0, v0, 0.0});
  all.insert(all.end(), lap.begin(), lap.end());
  return Motion(std::move(all));
}

}  // namespace

AveragedMotion average_in_time(const SpeedProfile& profile, double window_s, bool periodic) {
  AveragedMotion out;
  out.profile.l_m = profile.l_m;
  if (profile.l_m.size() < 2) {
    out.profile = profile;
    out.profile.accel_mps2.assign(profile.l_m.size(), 0.0);
    out.profile.jerk_mps3.assign(profile.l_m.size(), 0.0);
    return out;
  }
  const std::vector<Stretch> lap = stretches_of(profile);
  const Motion m = whole_motion(profile, lap, window_s, periodic);
  const double h = 0.5 * window_s;
  // (A bracket of every stretch.)
  const WindowMean first{0.0, 0, 0, 0.0}, last{0.0, m.last_index(), m.last_index(), 0.0};
  // Arrives at the last point after the lap and half a window (at rest: all of the window).
  WindowMean lo = window_mean(m, -h, h, window_s, first, last);
  const WindowMean end = window_mean(m, lap.back().t0 + h, h, window_s, first, last);
  std::vector<double> times;
  for (const double l : profile.l_m) {
    // The last time the mean is at most l (from rest, the mean waits at the start until the
    // window begins to move).
    // (At the last point of a profile that ends at rest the mean reaches l only at `end`, and
    // its rounding may put it a few ulps past l there: it arrives then, at rest, not before
    // with a residual speed of 1e-9 m/s.)
    WindowMean a = lo, b = end;
    if (end.mean <= l + 1e-9 * (1.0 + std::abs(l))) {
      a = b;
    } else {
      for (int i = 0; i < 200 && b.t - a.t > 1e-13 * (1.0 + std::abs(b.t)); ++i) {
        const WindowMean mid = window_mean(m, 0.5 * (a.t + b.t), h, window_s, a, b);
        (mid.mean <= l ? a : b) = mid;
      }
    }
    lo = a;
    times.push_back(a.t);
    // The window's ends; arriving at `end`, its back is at the end's stretch exactly ((T + h) - h
    // may round to before it, into the braking, and take its acceleration for the jerk).
    const double back = a.t == end.t ? lap.back().t0 : a.t - h, front = a.t + h;
    out.profile.speed_mps.push_back(
        std::max(0.0, (m.position(front) - m.position(back)) / window_s));
    out.profile.accel_mps2.push_back((m.speed(front) - m.speed(back)) / window_s);
    // The jerk leaving each point, as the motion from it to the next starts; at the last point
    // the jerk arriving there (a stop at rest ends with a ramp of jerk up to 0 acceleration,
    // which may lie between the last two points: the right limit, 0, would brake at full
    // acceleration from the point before and stop short of the end).
    const bool arriving = times.size() == profile.l_m.size();
    out.profile.jerk_mps3.push_back(arriving
                                        ? (m.accel_before(front) - m.accel_before(back)) / window_s
                                        : (m.accel(front) - m.accel(back)) / window_s);
  }
  out.duration_s = times.back() - times.front();
  return out;
}

}  // namespace qpath
