#include "qpath/path/path_constraints.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace qpath {

namespace {

constexpr double kDegToRad = M_PI / 180.0;
// Met to these (the solver gets far closer on a problem it can solve).
constexpr double kPositionTolerance_m = 1e-6;
constexpr double kDirectionTolerance_rad = 1e-6;

std::vector<double> components(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

double wrapped(double angle_rad) {
  return std::remainder(angle_rad, 2.0 * M_PI);
}

// Newton steps on (r(l) - point) . T(l) = 0 from l, within [from, L].
double nearest_from(const Path& path, const Eigen::Vector3d& point, double l, double from_m) {
  const double length = path.length_m();
  for (int iteration = 0; iteration < 4; ++iteration) {
    const PathSample s = path.at(l);
    l = std::clamp(l + (point - s.r_N).dot(s.T()), from_m, length);
  }
  return l;
}

// The index of the first sample at or after from_m (the sample count if none).
std::size_t first_sample_from(const Path& path, double from_m) {
  const auto first = std::lower_bound(path.samples.begin(), path.samples.end(), from_m,
                                      [](const PathSample& s, double l) { return s.l_m < l; });
  return static_cast<std::size_t>(first - path.samples.begin());
}

// The arclength in [from, L] where the path passes nearest to point: the nearest sample, then
// Newton steps on (r(l) - point) . T(l) = 0.
double passage(const Path& path, const Eigen::Vector3d& point, double from_m) {
  std::size_t best = first_sample_from(path, from_m);
  if (best == path.samples.size()) best = path.samples.size() - 1;
  double best_d2 = INFINITY;
  // |dr/dl| = 1: a sample dl further on is at most dl nearer, so the samples within
  // (distance - best distance) of one are no nearer than the best and are skipped.
  const double samples_per_m = 1.0 / path.step_m;
  for (std::size_t i = best; i < path.samples.size();) {
    const double d2 = (path.samples[i].r_N - point).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = i;
    }
    const double skip = (std::sqrt(d2) - std::sqrt(best_d2)) * samples_per_m - 2.0;
    i += skip >= 1.0 ? static_cast<std::size_t>(skip) : 1;
  }
  return nearest_from(path, point, path.samples[best].l_m, from_m);
}

// An earlier pass of a gate with a direction counts only if it heads within this of the way
// asked (a path that crosses itself at a gate grazes it the wrong way first) [rad].
constexpr double kEarlierPassHeading_rad = M_PI / 3.0;

// The gate's passage: where the path first passes within its tolerance after from_m, heading
// its way if it has a direction (gates are passed in order: a path that passes gate 1, then
// gate 2, then near gate 1 again passes gate 1 the first time), else where it passes nearest
// (passage).
double gate_passage(const Path& path, const Gate& gate, double from_m) {
  const Eigen::Vector3d& point = gate.position_m;
  const double tolerance_m = gate.tolerance_m;
  const double nearest = passage(path, point, from_m);
  // An earlier pass is another one only this far before (within it, the same pass).
  const double apart_m = 10.0 * tolerance_m + 2.0 * path.step_m;
  const double samples_per_m = 1.0 / path.step_m;
  for (std::size_t i = first_sample_from(path, from_m);
       i < path.samples.size() && path.samples[i].l_m < nearest - apart_m;) {
    const double d = (path.samples[i].r_N - point).norm();
    if (d <= tolerance_m + path.step_m) {
      const double l = nearest_from(path, point, path.samples[i].l_m, from_m);
      const PathSample at = path.at(l);
      const bool heading =
          !gate.direction || at.T().dot(*gate.direction) >= std::cos(kEarlierPassHeading_rad);
      if (l < nearest - apart_m && (at.r_N - point).norm() <= tolerance_m && heading) return l;
    }
    // |dr/dl| = 1: the path comes no nearer than d - dl within dl.
    const double skip = (d - tolerance_m) * samples_per_m - 1.0;
    i += skip >= 1.0 ? static_cast<std::size_t>(skip) : 1;
  }
  return nearest;
}

// How far direction t is from the unit direction d, as two components across d (along e1 and
// e2, a basis perpendicular to d): the rotation that turns d into t as a vector, its angle
// (0 to pi) along the way t leans off d, so that a heading error and a climb error are separate
// equations and the residual is the angle itself; a backwards t is never met. Exactly backwards
// (t = -d), where t leans no way, it is (pi, 0).
std::vector<double> direction_miss(const Eigen::Vector3d& t, const Eigen::Vector3d& d,
                                   const Eigen::Vector3d& e1, const Eigen::Vector3d& e2) {
  const double a = t.dot(e1), b = t.dot(e2);
  const double lean = std::hypot(a, b);
  const double angle = std::atan2(lean, t.dot(d));
  if (lean == 0.0) return {angle, 0.0};
  return {a * (angle / lean), b * (angle / lean)};
}

// A basis across direction d: e2 the part of "down" across d (north if d is vertical), e1 = e2 x d
// (to the right of d for a level d).
std::pair<Eigen::Vector3d, Eigen::Vector3d> across(const Eigen::Vector3d& d) {
  Eigen::Vector3d e2 = Eigen::Vector3d::UnitZ() - d.z() * d;
  if (e2.norm() < 1e-6) e2 = Eigen::Vector3d::UnitX() - d.x() * d;
  e2.normalize();
  return {e2.cross(d), e2};
}

std::vector<double> direction_miss(const Eigen::Vector3d& t, const Eigen::Vector3d& d) {
  const auto [e1, e2] = across(d);
  return direction_miss(t, d, e1, e2);
}

}  // namespace

double ConstraintResidual::error() const {
  double sum = 0.0;
  for (const double v : values) sum += v * v;
  return std::sqrt(sum);
}

std::string ConstraintResidual::text() const {
  const double scale = angular ? 180.0 / M_PI : 1.0;
  return fmt::format("residual {:.3g} {} (tolerance {:.3g}){}", error() * scale,
                     angular ? "deg" : "m", tolerance * scale, met() ? "" : " NOT MET");
}

std::vector<ConstraintResidual> constraint_residuals(const Script& script, const Path& path) {
  std::vector<ConstraintResidual> out;
  if (path.samples.empty()) return out;
  const PathSample& first = path.samples.front();
  const PathSample& last = path.samples.back();
  if (script.closed && script.free_count() > 0) {
    const double tolerance = std::max(1e-9, kPositionTolerance_m * path.length_m() / 1000.0);
    out.push_back({"closure position", script.closed_where, components(last.r_N - first.r_N), 3,
                   tolerance, false, path.length_m()});
    out.push_back({"closure direction", script.closed_where, direction_miss(last.T(), first.T()), 2,
                   kDirectionTolerance_rad, true, path.length_m()});
  }
  double from = 0.0;
  for (std::size_t i = 0; i < script.gates.size(); ++i) {
    const Gate& gate = script.gates[i];
    const double l = gate_passage(path, gate, from);
    from = l;
    const PathSample s = path.at(l);
    const Eigen::Vector3d miss = s.r_N - gate.position_m;
    // Across the path (two equations); the along-track part is zero unless the gate lies beyond
    // an end of the path, where it says by how much.
    out.push_back({fmt::format("gate {} position", i + 1),
                   gate.where,
                   {miss.dot(s.N1()), miss.dot(s.N2()), miss.dot(s.T())},
                   2,
                   gate.tolerance_m,
                   false,
                   l});
    if (gate.direction) {
      out.push_back({fmt::format("gate {} direction", i + 1), gate.where,
                     direction_miss(s.T(), *gate.direction), 2, kDirectionTolerance_rad, true, l});
    }
  }
  const EndPose& end = script.end;
  const Eigen::Vector3d t = last.T();
  if (end.position_m) {
    out.push_back({"end position", end.where, components(last.r_N - *end.position_m), 3,
                   kPositionTolerance_m, false, path.length_m()});
  }
  if (end.heading_deg) {
    out.push_back({"end heading",
                   end.where,
                   {wrapped(std::atan2(t.y(), t.x()) - *end.heading_deg * kDegToRad)},
                   1,
                   kDirectionTolerance_rad,
                   true,
                   path.length_m()});
  }
  if (end.climb_deg) {
    out.push_back({"end climb",
                   end.where,
                   {std::asin(std::clamp(-t.z(), -1.0, 1.0)) - *end.climb_deg * kDegToRad},
                   1,
                   kDirectionTolerance_rad,
                   true,
                   path.length_m()});
  }
  return out;
}

std::size_t residual_component_count(const Script& script) {
  std::size_t count = script.closed && script.free_count() > 0 ? 3 + 2 : 0;
  for (const Gate& gate : script.gates) count += gate.direction ? 3 + 2 : 3;
  const EndPose& end = script.end;
  count += (end.position_m ? 3 : 0) + (end.heading_deg ? 1 : 0) + (end.climb_deg ? 1 : 0);
  return count;
}

}  // namespace qpath
