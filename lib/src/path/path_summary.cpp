#include "qpath/path/path_summary.hpp"

#include <cmath>

#include <fmt/format.h>

namespace qpath {

PathSummary summarize(const Path& path) {
  PathSummary s;
  s.length_m = path.length_m();
  s.samples = path.samples.size();
  s.commands = path.commands.size();
  s.closed = path.closed;
  for (const PathSample& p : path.samples) {
    s.max_curvature_1pm = std::max(s.max_curvature_1pm, p.curvature());
    s.max_curvature_rate_1pm2 = std::max(s.max_curvature_rate_1pm2, std::hypot(p.dk1, p.dk2));
  }
  if (!path.samples.empty()) {
    const PathSample& end = path.samples.back();
    const Eigen::Vector3d T = end.T();
    s.end_position_m = end.r_N;
    s.end_heading_deg = std::atan2(T.y(), T.x()) * 180.0 / M_PI;
    s.end_climb_deg = std::asin(std::clamp(-T.z(), -1.0, 1.0)) * 180.0 / M_PI;
  }
  s.closure = closure_error(path);
  return s;
}

double display_value(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  const double rounded = std::round(v * scale) / scale;
  return rounded == 0.0 ? 0.0 : rounded;
}

std::string format_summary(const PathSummary& s, const std::string& name) {
  std::string out = fmt::format("{}: {} command{}, length {:.3f} m, {} samples\n", name, s.commands,
                                s.commands == 1 ? "" : "s", s.length_m, s.samples);
  const std::string min_radius = s.max_curvature_1pm > 0.0
                                     ? fmt::format("min radius {:.4g} m", 1.0 / s.max_curvature_1pm)
                                     : std::string("straight throughout");
  out += fmt::format("  max curvature {:.6g} 1/m ({}), max curvature rate {:.6g} 1/m^2\n",
                     s.max_curvature_1pm, min_radius, s.max_curvature_rate_1pm2);
  out += fmt::format(
      "  end position [{:.6f}, {:.6f}, {:.6f}] m, heading {:.6f} deg, climb "
      "{:.6f} deg\n",
      display_value(s.end_position_m.x(), 6), display_value(s.end_position_m.y(), 6),
      display_value(s.end_position_m.z(), 6), display_value(s.end_heading_deg, 6),
      display_value(s.end_climb_deg, 6));
  if (s.closed) {
    out += fmt::format(
        "  closed path: closure error {:.3g} m in position, {:.3g} deg in "
        "direction\n",
        s.closure.position_m, s.closure.direction_rad * 180.0 / M_PI);
  }
  return out;
}

}  // namespace qpath
