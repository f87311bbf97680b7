#include "qpath/flight/mission.hpp"

#include <algorithm>
#include <cmath>

#include "qpath/flight/trajectory.hpp"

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

// Whether the straight leg i-j stands for the path between: every sample strictly between lies
// within tolerance of it, and the path runs along it without turning back (each sample's
// distance along the chord at least the one before's, up to j's). Without the second, a
// tolerance as wide as the path made a closed lap one leg from its start to itself, 0 m long.
bool chord_holds(const PathSamples& s, std::size_t i, std::size_t j, double tolerance) {
  const Eigen::Vector3d& a = s[i].r_N;
  const Eigen::Vector3d ab = s[j].r_N - a;
  double along = 0.0;
  for (std::size_t k = i + 1; k <= j; ++k) {
    const double next = (s[k].r_N - a).dot(ab);
    if (next < along) return false;
    along = next;
    if (k < j && distance_to_segment(s[k].r_N, a, s[j].r_N) > tolerance) return false;
  }
  return true;
}

// Time to fly the profile from l0 to l1 as the trajectory flies an unplanned profile: v^2
// linear between its points (constant acceleration), so over each piece between them exactly
// 2 dl / (v_a + v_b) [s].
double time_between(const SpeedProfile& p, double l0, double l1) {
  double t = 0.0;
  double a = l0, va = p.flown_speed_at(l0);
  auto next = std::upper_bound(p.l_m.begin(), p.l_m.end(), l0);
  while (a < l1) {
    const double b = next != p.l_m.end() && *next < l1 ? *next : l1;
    const double vb = p.flown_speed_at(b);
    t += va + vb > 0.0 ? 2.0 * (b - a) / (va + vb) : INFINITY;
    a = b;
    va = vb;
    if (next != p.l_m.end()) ++next;
  }
  return t;
}

}  // namespace

std::vector<Waypoint> mission_waypoints(const Path& path, const SpeedProfile& profile,
                                        const MissionOptions& options) {
  std::vector<Waypoint> out;
  const PathSamples& s = path.samples;
  if (s.empty()) return out;
  const auto holds = [&](std::size_t i, std::size_t j) {
    return s[j].l_m - s[i].l_m <= options.spacing_m &&
           chord_holds(s, i, j, options.chord_tolerance_m);
  };
  std::vector<std::size_t> stops = {0};
  while (stops.back() + 1 < s.size()) {
    // Grow the leg while it holds (the chord test is monotone enough on a smooth path; each
    // candidate is checked in full).
    const std::size_t i = stops.back();
    std::size_t j = i + 1;
    while (j + 1 < s.size() && holds(i, j + 1)) ++j;
    stops.push_back(j);
  }
  // A last leg too short to be flown (a 20.3 m straight at 10 m spacing: 10, 20, 20.3 m) and the
  // leg before share their way where both hold (10, 15.15, 20.3 m).
  const std::size_t n = stops.size();
  if (n >= 3 && (s[stops[n - 1]].r_N - s[stops[n - 2]].r_N).norm() < kMissionAcceptanceRadius_m) {
    const std::size_t from = stops[n - 3], to = stops[n - 1];
    const double middle_m = 0.5 * (s[from].l_m + s[to].l_m);
    std::size_t k = from + 1;
    while (k + 1 < to && s[k].l_m < middle_m) ++k;
    if (holds(from, k) && holds(k, to)) stops[n - 2] = k;
  }
  for (const std::size_t k : stops) out.push_back({s[k].r_N, s[k].l_m, 0.0});
  // A planned profile is flown with its own speed, acceleration and jerk: the trajectory's
  // times at the waypoints (v^2-linear times were up to 15 % off a leg's).
  std::vector<double> reached;
  if (profile.planned()) {
    std::vector<double> l;
    for (const Waypoint& w : out) l.push_back(w.l_m);
    reached = profile_times_at(profile_over_path(profile, path), l);
  }
  for (std::size_t k = 1; k < out.size(); ++k) {
    const double time = profile.planned() ? reached[k] - reached[k - 1]
                                          : time_between(profile, out[k - 1].l_m, out[k].l_m);
    const double length = (out[k].r_N - out[k - 1].r_N).norm();
    out[k].leg_speed_mps = std::isfinite(time) && time > 0.0 ? length / time : 0.0;
  }
  return out;
}

}  // namespace qpath
