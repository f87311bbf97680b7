#include "qpath/path/path_summary.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace qpath {

PathSummary summarize(const Path& path) {
  PathSummarizer summarizer;
  summarizer.add(path.samples);
  return summarizer.summary(path.commands.size(), path.closed);
}

void PathSummarizer::add(std::span<const PathSample> samples) {
  if (samples.empty()) return;
  if (samples_ == 0) first_ = samples.front();
  if (samples_ == 0 && samples.size() >= 2) step_m_ = samples[1].l_m - samples[0].l_m;
  if (samples_ == 1) step_m_ = samples.front().l_m - first_.l_m;
  for (const PathSample& p : samples) {
    max_curvature_1pm_ = std::max(max_curvature_1pm_, p.curvature());
    max_curvature_rate_1pm2_ = std::max(max_curvature_rate_1pm2_, std::hypot(p.dk1, p.dk2));
  }
  samples_ += samples.size();
  last_ = samples.back();
}

PathSummary PathSummarizer::summary(std::size_t commands, bool closed) const {
  PathSummary s;
  s.samples = samples_;
  s.commands = commands;
  s.closed = closed;
  s.max_curvature_1pm = max_curvature_1pm_;
  s.max_curvature_rate_1pm2 = max_curvature_rate_1pm2_;
  if (samples_ > 0) {
    const Eigen::Vector3d T = last_.T();
    s.length_m = last_.l_m;
    s.end_position_m = last_.r_N;
    s.end_heading_deg = heading_deg(T);
    s.end_climb_deg = climb_deg(T);
    s.closure = closure_error(first_, last_);
    s.ends_meet = ends_meet(s.closure, s.length_m, step_m_, max_curvature_1pm_);
  }
  return s;
}

void add_settled_end(PathSummary& summary, const GeneratorState& end, double omega_n_1pm) {
  if (summary.closed) return;
  const FrameState settled = settle_frame({end.q_NF, end.filter}, omega_n_1pm);
  const Eigen::Vector3d T = settled.T(), T_end = end.q_NF * Eigen::Vector3d::UnitX();
  summary.settled_heading_deg = heading_deg(T);
  summary.settled_climb_deg = climb_deg(T);
  summary.turn_to_settle_deg = angle_between_rad(T_end, T) * 180.0 / M_PI;
}

std::optional<std::string> settled_end_text(const PathSummary& s, int decimals) {
  // (By the angle between the directions, not by their headings: near the vertical a heading is
  // rounding noise.)
  if (!s.settled_heading_deg || !s.settled_climb_deg) return std::nullopt;
  if (display_value(s.turn_to_settle_deg, decimals) == 0.0) return std::nullopt;
  return fmt::format("heading {:.{}f} deg, climb {:.{}f} deg",
                     display_heading(*s.settled_heading_deg, decimals), decimals,
                     display_value(*s.settled_climb_deg, decimals), decimals);
}

double display_value(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  const double rounded = std::round(v * scale) / scale;
  return rounded == 0.0 ? 0.0 : rounded;
}

double display_heading(double heading_deg, int decimals) {
  const double rounded = display_value(heading_deg, decimals);
  return rounded == -180.0 ? 180.0 : rounded;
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
      display_value(s.end_position_m.z(), 6), display_heading(s.end_heading_deg, 6),
      display_value(s.end_climb_deg, 6));
  if (const auto settled = settled_end_text(s, 6)) {
    out += fmt::format("  still turning at the end (the curvature filter's lag): settles at {}\n",
                       *settled);
  }
  if (s.closed) {
    out += fmt::format(
        "  closed path: closure error {:.3g} m in position, {:.3g} deg in "
        "direction\n",
        s.closure.position_m, s.closure.direction_rad * 180.0 / M_PI);
    if (!s.ends_meet) {
      out +=
          "  warning: its ends do NOT meet (a closed path's meet to 1e-9 m per m and 1e-6 rad): "
          "pathsim refuses --laps above 1 for it, and its CSV reads as an open path\n";
    }
  }
  return out;
}

}  // namespace qpath
