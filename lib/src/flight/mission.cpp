#include "qpath/flight/mission.hpp"

#include <algorithm>
#include <cmath>

namespace qpath {

namespace {

// Distance of p from the segment a-b [m].
double distance_to_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double s = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (p - (a + s * ab)).norm();
}

// Whether every sample strictly between i and j lies within tolerance of the chord i-j.
bool chord_holds(const PathSamples& s, std::size_t i, std::size_t j, double tolerance) {
  for (std::size_t k = i + 1; k < j; ++k) {
    if (distance_to_segment(s[k].r_N, s[i].r_N, s[j].r_N) > tolerance) return false;
  }
  return true;
}

// Time to fly the profile from l0 to l1 (trapezoids on the profile's points, as the trajectory
// times an unplanned profile) [s].
double time_between(const SpeedProfile& p, double l0, double l1) {
  const double step = 0.01;
  const int n = std::max(1, static_cast<int>(std::ceil((l1 - l0) / step)));
  double t = 0.0;
  for (int k = 0; k < n; ++k) {
    const double a = l0 + (l1 - l0) * k / n, b = l0 + (l1 - l0) * (k + 1) / n;
    const double mean = 0.5 * (p.speed_at(a) + p.speed_at(b));
    t += mean > 0.0 ? (b - a) / mean : INFINITY;
  }
  return t;
}

}  // namespace

std::vector<Waypoint> mission_waypoints(const Path& path, const SpeedProfile& profile,
                                        const MissionOptions& options) {
  std::vector<Waypoint> out;
  const PathSamples& s = path.samples;
  if (s.empty()) return out;
  out.push_back({s.front().r_N, s.front().l_m, 0.0});
  std::size_t i = 0;
  while (i + 1 < s.size()) {
    // Grow the leg while it holds (the chord test is monotone enough on a smooth path; each
    // candidate is checked in full).
    std::size_t j = i + 1;
    while (j + 1 < s.size() && s[j + 1].l_m - s[i].l_m <= options.spacing_m &&
           chord_holds(s, i, j + 1, options.chord_tolerance_m)) {
      ++j;
    }
    const double time = time_between(profile, s[i].l_m, s[j].l_m);
    const double length = (s[j].r_N - s[i].r_N).norm();
    out.push_back({s[j].r_N, s[j].l_m, std::isfinite(time) && time > 0.0 ? length / time : 0.0});
    i = j;
  }
  return out;
}

}  // namespace qpath
