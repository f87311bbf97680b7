#include "qpath/flight/heading_bridge.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace qpath {

namespace {

// A bridge over the samples strictly between a and b (a < 0: from the start; b past the end:
// to the end).
struct Bridge {
  long a = 0, b = 0;
};

// The cubic Hermite from (t0, y0, m0) to (t1, y1, m1) at t: value and rate.
void hermite(double t0, double y0, double m0, double t1, double y1, double m1, double t, double& y,
             double& m) {
  const double h = t1 - t0, s = (t - t0) / h;
  const double s2 = s * s, s3 = s2 * s;
  y = (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * h * m0 + (-2 * s3 + 3 * s2) * y1 +
      (s3 - s2) * h * m1;
  m = (6 * s2 - 6 * s) / h * y0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) / h * y1 +
      (3 * s2 - 2 * s) * m1;
}

// Fills the bridge into out (angle, rate) from the defined ends in track; returns its largest
// |rate| inside, and the bound it is held to.
double fill(const HeadingTrack& track, const Bridge& w, std::vector<double>& angle,
            std::vector<double>& rate, double rate_max, double& bound) {
  const long n = static_cast<long>(track.t_s.size());
  const bool from_start = w.a < 0, to_end = w.b >= n;
  // (A bridge over the whole track holds the carried frame's heading, 0.)
  const double ya = from_start ? (to_end ? 0.0 : track.angle_rad[w.b]) : track.angle_rad[w.a];
  const double yb = to_end ? ya : track.angle_rad[w.b];
  const double ma = from_start ? 0.0 : track.rate_radps[w.a];
  const double mb = to_end ? 0.0 : track.rate_radps[w.b];
  // (A run at an end is held at rest there: at its first or last sample.)
  const double ta = from_start ? track.t_s.front() : track.t_s[w.a];
  const double tb = to_end ? track.t_s.back() : track.t_s[w.b];
  bound = std::max({rate_max, std::abs(ma), std::abs(mb)});
  double peak = 0.0;
  for (long k = std::max(w.a + 1, 0L); k < std::min(w.b, n); ++k) {
    if (tb > ta) {
      hermite(ta, ya, ma, tb, yb, mb, track.t_s[k], angle[k], rate[k]);
    } else {
      angle[k] = ya;
      rate[k] = 0.0;
    }
    peak = std::max(peak, std::abs(rate[k]));
  }
  return peak;
}

}  // namespace

std::vector<bool> bridge_headings(HeadingTrack& track, double rate_max_radps) {
  const long n = static_cast<long>(track.t_s.size());
  std::vector<bool> bridged(n, false);
  // Unwrap: each defined heading within pi of the last defined one.
  long last = -1;
  for (long k = 0; k < n; ++k) {
    if (!track.defined[k]) continue;
    if (last >= 0) {
      const double d = track.angle_rad[k] - track.angle_rad[last];
      track.angle_rad[k] -= 2.0 * M_PI * std::round(d / (2.0 * M_PI));
    }
    last = k;
  }
  if (last < 0) {
    std::fill(track.angle_rad.begin(), track.angle_rad.end(), 0.0);
    std::fill(track.rate_radps.begin(), track.rate_radps.end(), 0.0);
    return std::vector<bool>(n, true);
  }
  // The runs of undefined samples, each between its defined neighbours.
  std::vector<Bridge> bridges;
  for (long k = 0; k < n; ++k) {
    if (track.defined[k]) continue;
    long e = k;
    while (e + 1 < n && !track.defined[e + 1]) ++e;
    bridges.push_back({k - 1, e + 1});
    k = e;
  }
  std::vector<double> angle = track.angle_rad, rate = track.rate_radps;
  std::vector<Bridge> done;
  for (std::size_t i = 0; i < bridges.size(); ++i) {
    Bridge w = bridges[i];
    for (;;) {
      double bound = 0.0;
      const double peak = fill(track, w, angle, rate, rate_max_radps, bound);
      const bool whole = w.a < 0 && w.b >= n;
      if (peak <= bound * (1.0 + 1e-12) || whole) break;
      // Widen by a tenth (at least a sample) on each side that can move, merging what it meets.
      const long grow = std::max(1L, (w.b - w.a) / 10);
      if (w.a >= 0) w.a = std::max(-1L, w.a - grow);
      if (w.b < n) w.b = std::min(n, w.b + grow);
      while (!done.empty() && w.a <= done.back().b) {
        w.a = std::min(w.a, done.back().a);
        done.pop_back();
      }
      while (i + 1 < bridges.size() && w.b >= bridges[i + 1].a) {
        w.b = std::max(w.b, bridges[i + 1].b);
        ++i;
      }
      // (An end reached is the track's end: held at rest there.)
      if (w.a >= 0 && !track.defined[w.a]) w.a = -1;
      if (w.b < n && !track.defined[w.b]) w.b = n;
    }
    done.push_back(w);
  }
  // Merged bridges were filled before they merged: fill each final one again.
  for (const Bridge& w : done) {
    double bound = 0.0;
    fill(track, w, angle, rate, rate_max_radps, bound);
    for (long k = std::max(w.a + 1, 0L); k < std::min(w.b, n); ++k) bridged[k] = true;
  }
  track.angle_rad = std::move(angle);
  track.rate_radps = std::move(rate);
  return bridged;
}

}  // namespace qpath
