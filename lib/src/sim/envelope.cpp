#include "qpath/sim/envelope.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

namespace qpath::sim {

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  for (double& v : values) {
    if (std::isnan(v)) v = std::numeric_limits<double>::infinity();
  }
  std::sort(values.begin(), values.end());
  // numpy's arithmetic for its default ("linear"), operation for operation, so that the same
  // numbers come out to the last bit: the position (n - 1) q, and the interpolation from the
  // nearer end (numpy's _lerp: b - (b - a)(1 - t) from t = 0.5 on).
  const double position = static_cast<double>(values.size() - 1) * std::clamp(q, 0.0, 1.0);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  const double t = position - static_cast<double>(below);
  const double a = values[below], b = values[above];
  if (a == b || t == 0.0) return a;
  if (std::isinf(b)) return b;  // toward a diverged flight (NaN counted as infinite)
  const double difference = b - a;
  return t >= 0.5 ? b - difference * (1.0 - t) : a + difference * t;
}

std::vector<EnvelopePoint> flight_envelope(const std::vector<EnvelopeFlight>& flights) {
  std::vector<std::string> vehicles;  // in order of first appearance
  for (const EnvelopeFlight& f : flights) {
    if (std::find(vehicles.begin(), vehicles.end(), f.vehicle) == vehicles.end()) {
      vehicles.push_back(f.vehicle);
    }
  }
  const auto vehicle_rank = [&vehicles](const std::string& v) {
    return std::find(vehicles.begin(), vehicles.end(), v) - vehicles.begin();
  };
  using Key = std::tuple<std::ptrdiff_t, bool, double>;  // vehicle, PCH off, speed
  std::map<Key, std::vector<const EnvelopeFlight*>> groups;
  for (const EnvelopeFlight& f : flights) {
    groups[{vehicle_rank(f.vehicle), !f.pch, f.speed_mps}].push_back(&f);
  }
  std::vector<EnvelopePoint> points;
  for (const auto& [key, members] : groups) {
    EnvelopePoint p;
    p.vehicle = members.front()->vehicle;
    p.pch = members.front()->pch;
    p.speed_mps = members.front()->speed_mps;
    p.vmax_mps = members.front()->vmax_mps;
    std::vector<double> cross_track;
    for (const EnvelopeFlight* f : members) {
      cross_track.push_back(f->max_cross_track_m);
      p.reached += f->reached_end ? 1 : 0;
    }
    p.flights = members.size();
    p.median_cross_track_m = quantile(cross_track, 0.5);
    p.p95_cross_track_m = quantile(cross_track, 0.95);
    p.max_cross_track_m = quantile(cross_track, 1.0);
    points.push_back(p);
  }
  return points;
}

}  // namespace qpath::sim
