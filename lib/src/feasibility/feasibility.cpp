#include "qpath/feasibility/feasibility.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <utility>

#include <fmt/format.h>

namespace qpath {

namespace {

using Eigen::Vector3d;

// Below this |t| [m/s^2] the thrust direction is undefined; rates are taken at this floor.
constexpr double kThrustFloor = 1e-9;

// Margin of a value against an upper bound, and of a value against a lower bound.
double upper_margin(double value, double bound) {
  return 1.0 - value / bound;
}
double lower_margin(double value, double bound) {
  return bound > 0.0 ? value / bound - 1.0 : INFINITY;
}

// What a specific thrust t and its rate t_dot ask of the vehicle (eq 13, 14).
struct ThrustAndRates {
  double delta_T;          // |t| / |a_z| [-]
  double tilt_rate_radps;  // |t x t_dot| / |t|^2 = sqrt(p^2 + q^2) [rad/s]
  double thrust_rate_1ps;  // t . t_dot / (|t| |a_z|) = d delta_T / dt [1/s]
};

// (Inline: out of line, t and t_dot went through the stack and the loads that read them back
// stalled; it is evaluated at every sample of every trial of the fit.)
inline ThrustAndRates thrust_and_rates(const Vector3d& t, const Vector3d& t_dot, const Vehicle& v) {
  const double t_norm = std::max(t.norm(), kThrustFloor);
  const double az = std::abs(v.a_z_mps2);
  return {t.norm() / az, t.cross(t_dot).norm() / (t_norm * t_norm), t.dot(t_dot) / (t_norm * az)};
}

}  // namespace

std::string limit_name(Limit limit) {
  switch (limit) {
    case Limit::kThrustMax:
      return "thrust_max";
    case Limit::kThrustMin:
      return "thrust_min";
    case Limit::kTiltRate:
      return "tilt_rate";
    case Limit::kThrustRate:
      return "thrust_rate";
  }
  return "?";
}

double Requirement::worst_margin() const {
  return *std::min_element(margins.begin(), margins.end());
}

Limit Requirement::worst_limit() const {
  return static_cast<Limit>(std::min_element(margins.begin(), margins.end()) - margins.begin());
}

SampleGeometry geometry_of(const PathSample& s) {
  const Vector3d T = s.T(), N1 = s.N1(), N2 = s.N2();
  SampleGeometry g;
  g.l_m = s.l_m;
  g.command = s.command;
  g.T_N = T;
  g.kappa_N = s.k1 * N1 + s.k2 * N2;
  g.eta_N = s.dk1 * N1 + s.dk2 * N2 - (s.k1 * s.k1 + s.k2 * s.k2) * T;
  return g;
}

std::vector<SampleGeometry> sample_geometry(const Path& path) {
  std::vector<SampleGeometry> out;
  out.reserve(path.samples.size());
  for (const PathSample& s : path.samples) out.push_back(geometry_of(s));
  return out;
}

Margins margins_of(double delta_T, double tilt_rate_radps, double thrust_rate_1ps,
                   const Vehicle& v) {
  Margins m{};
  m[static_cast<int>(Limit::kThrustMax)] = upper_margin(delta_T, v.delta_T_max);
  m[static_cast<int>(Limit::kThrustMin)] = lower_margin(delta_T, v.delta_T_min);
  m[static_cast<int>(Limit::kTiltRate)] =
      upper_margin(std::abs(tilt_rate_radps), v.body_rate_max_radps);
  m[static_cast<int>(Limit::kThrustRate)] =
      upper_margin(std::abs(thrust_rate_1ps), v.thrust_rate_max_1ps);
  return m;
}

Requirement requirement_at(const SampleGeometry& g, const Progression& p, const Vehicle& v) {
  const double V = p.speed_mps, A = p.accel_mps2, J = p.jerk_mps3;
  const Vector3d gravity(0.0, 0.0, v.gravity_mps2);
  // eq 5 and 8 in N: a = R_NF (l_ddot, k1 V^2, k2 V^2), j = R_NF (l_dddot - V^3 |k|^2, ...).
  const Vector3d a = V * V * g.kappa_N + A * g.T_N;
  const Vector3d j = J * g.T_N + V * V * V * g.eta_N + 3.0 * V * A * g.kappa_N;
  // eq 12, 13, 15: specific thrust t = a - g + c_d v and its rate t_dot = j + c_d a.
  const Vector3d t = a - gravity + v.c_d_1ps * V * g.T_N;
  const Vector3d t_dot = j + v.c_d_1ps * a;
  const ThrustAndRates x = thrust_and_rates(t, t_dot, v);
  Requirement r;
  r.l_m = g.l_m;
  r.command = g.command;
  r.speed_mps = V;
  r.accel_mps2 = A;
  r.delta_T = x.delta_T;
  r.tilt_rate_radps = x.tilt_rate_radps;
  r.thrust_rate_1ps = x.thrust_rate_1ps;
  r.margins = margins_of(r.delta_T, r.tilt_rate_radps, r.thrust_rate_1ps, v);
  return r;
}

double constant_speed_margin(const SampleGeometry& g, double V, const Vehicle& v) {
  // requirement_at's expressions in its order: with A = J = 0 the terms left out are zeros,
  // which change no sum (at most the sign of a zero, which no margin sees).
  const Vector3d gravity(0.0, 0.0, v.gravity_mps2);
  const Vector3d a = V * V * g.kappa_N;
  const Vector3d t = a - gravity + v.c_d_1ps * V * g.T_N;
  const Vector3d t_dot = V * V * V * g.eta_N + v.c_d_1ps * a;
  const ThrustAndRates x = thrust_and_rates(t, t_dot, v);
  const Margins m = margins_of(x.delta_T, x.tilt_rate_radps, x.thrust_rate_1ps, v);
  return *std::min_element(m.begin(), m.end());
}

MarginsAtSpeed margins_at_speed(const SampleGeometry& g, double V, const Vehicle& v) {
  const Vector3d gravity(0.0, 0.0, v.gravity_mps2);
  const double c = v.c_d_1ps, az = std::abs(v.a_z_mps2);
  // t(V) = V^2 kappa + c V T - g, t_dot(V) = V^3 eta + c V^2 kappa, and their V-derivatives.
  const Vector3d t = V * V * g.kappa_N + c * V * g.T_N - gravity;
  const Vector3d dt = 2.0 * V * g.kappa_N + c * g.T_N;
  const Vector3d u = V * V * V * g.eta_N + c * V * V * g.kappa_N;
  const Vector3d du = 3.0 * V * V * g.eta_N + 2.0 * c * V * g.kappa_N;
  const double n = std::max(t.norm(), kThrustFloor);
  const double dn = t.dot(dt) / n;
  // thrust
  const double delta = t.norm() / az, d_delta = dn / az;
  // tilt rate |t x t_dot| / |t|^2
  const Vector3d w = t.cross(u);
  const Vector3d dw = dt.cross(u) + t.cross(du);
  const double wn = w.norm();
  const double dwn = wn > 0.0 ? w.dot(dw) / wn : dw.norm();
  const double tilt = wn / (n * n);
  const double d_tilt = dwn / (n * n) - 2.0 * wn * dn / (n * n * n);
  // thrust rate t . t_dot / (|t| |a_z|)
  const double s = t.dot(u), ds = dt.dot(u) + t.dot(du);
  const double rate = s / (n * az);
  const double d_rate = (ds / n - s * dn / (n * n)) / az;
  const double sign = rate >= 0.0 ? 1.0 : -1.0;

  MarginsAtSpeed m;
  m.value = margins_of(delta, tilt, rate, v);
  const int tmax = static_cast<int>(Limit::kThrustMax), tmin = static_cast<int>(Limit::kThrustMin);
  const int tilt_i = static_cast<int>(Limit::kTiltRate),
            rate_i = static_cast<int>(Limit::kThrustRate);
  m.d_dspeed[tmax] = -d_delta / v.delta_T_max;
  m.d_dspeed[tmin] = v.delta_T_min > 0.0 ? d_delta / v.delta_T_min : 0.0;
  m.d_dspeed[tilt_i] = -d_tilt / v.body_rate_max_radps;
  m.d_dspeed[rate_i] = -sign * d_rate / v.thrust_rate_max_1ps;
  return m;
}

double requirement_value(const Requirement& r, Limit limit) {
  switch (limit) {
    case Limit::kThrustMax:
    case Limit::kThrustMin:
      return r.delta_T;
    case Limit::kTiltRate:
      return std::abs(r.tilt_rate_radps);
    case Limit::kThrustRate:
      return std::abs(r.thrust_rate_1ps);
  }
  return 0.0;
}

double limit_bound(const Vehicle& v, Limit limit) {
  switch (limit) {
    case Limit::kThrustMax:
      return v.delta_T_max;
    case Limit::kThrustMin:
      return v.delta_T_min;
    case Limit::kTiltRate:
      return v.body_rate_max_radps;
    case Limit::kThrustRate:
      return v.thrust_rate_max_1ps;
  }
  return 0.0;
}

void require_check_inputs(const char* what, double margin, std::optional<double> speed_mps) {
  if (!(margin >= 0.0 && margin <= kMaxMargin)) {
    throw InputError(
        fmt::format("{}: expected a margin in [0, {:g}], got {}", what, kMaxMargin, margin));
  }
  if (speed_mps && !(*speed_mps >= 0.0 && *speed_mps <= kMaxSpeedMps)) {
    throw InputError(fmt::format("{}: expected a speed in [0, {:g}] m/s, got {}", what,
                                 kMaxSpeedMps, *speed_mps));
  }
}

CheckAccumulator::CheckAccumulator(const Vehicle& vehicle, const CheckOptions& options)
    : vehicle_(vehicle), options_(options) {
  require_check_inputs("check", options.margin);
  report_.required_margin = options.margin;
}

const Requirement& CheckAccumulator::add(const SampleGeometry& geometry,
                                         const Progression& progression) {
  last_ = requirement_at(geometry, progression, vehicle_);
  const Requirement& r = last_;
  for (const Limit limit : kAllLimits) {
    const int k = static_cast<int>(limit);
    // (A requirement that is not a number is short of every margin: it must never pass.)
    const double m = std::isnan(r.margins[k]) ? -INFINITY : r.margins[k];
    const auto place = [&] {
      return WorstPlace{
          limit, r.l_m,      r.command, requirement_value(r, limit), limit_bound(vehicle_, limit),
          m,     r.speed_mps};
    };
    if (!report_.worst[k] || m < report_.worst[k]->margin) report_.worst[k] = place();
    if (m < options_.margin) {
      auto [it, inserted] = short_of_.try_emplace({r.command, k}, place());
      if (!inserted && m < it->second.margin) it->second = place();
    }
    report_.worst_margin = std::min(report_.worst_margin, m);
  }
  if (options_.keep_samples) report_.samples.push_back(r);
  return last_;
}

CheckReport CheckAccumulator::finish() {
  CheckReport report = std::move(report_);
  for (const auto& entry : short_of_) report.violations.push_back(entry.second);
  std::stable_sort(report.violations.begin(), report.violations.end(),
                   [](const WorstPlace& a, const WorstPlace& b) { return a.margin < b.margin; });
  report.feasible = report.violations.empty();
  return report;
}

CheckReport check_progression(const Path& path, const Vehicle& vehicle,
                              const std::vector<Progression>& progression,
                              const CheckOptions& options) {
  CheckAccumulator check(vehicle, options);
  const std::size_t n = std::min(path.samples.size(), progression.size());
  check.reserve(options.keep_samples ? n : 0);
  for (std::size_t i = 0; i < n; ++i) check.add(geometry_of(path.samples[i]), progression[i]);
  return check.finish();
}

CheckReport check_constant_speed(const Path& path, const Vehicle& vehicle, double speed_mps,
                                 const CheckOptions& options) {
  require_check_inputs("check", options.margin, speed_mps);
  CheckAccumulator check(vehicle, options);
  check.reserve(options.keep_samples ? path.samples.size() : 0);
  const Progression motion{speed_mps, 0.0, 0.0};
  for (const PathSample& sample : path.samples) check.add(geometry_of(sample), motion);
  return check.finish();
}

WorstMargin worst_margin_at_speed(const std::vector<SampleGeometry>& geometry, std::size_t begin,
                                  std::size_t end, double speed_mps, const Vehicle& vehicle) {
  WorstMargin worst;
  const Progression p{speed_mps, 0.0, 0.0};
  for (std::size_t i = begin; i < end && i < geometry.size(); ++i) {
    const Requirement r = requirement_at(geometry[i], p, vehicle);
    for (const Limit limit : kAllLimits) {
      const double m = r.margins[static_cast<int>(limit)];
      if (m < worst.margin) worst = {m, limit, i};
    }
  }
  return worst;
}

std::string command_label(const Path& path, int command) {
  if (command < 0 || command >= static_cast<int>(path.commands.size())) {
    return fmt::format("command {}", command);
  }
  const CommandSpan& span = path.commands[command];
  const std::string where = span.where.str();
  if (span.name.empty()) return fmt::format("command {}", command);  // e.g. read from a CSV
  return where.empty() ? fmt::format("command {} ({})", command, span.name)
                       : fmt::format("command {} ({}, {})", command, span.name, where);
}

namespace {

const char* unit_of(Limit limit) {
  switch (limit) {
    case Limit::kThrustMax:
    case Limit::kThrustMin:
      return "";
    case Limit::kTiltRate:
      return " rad/s";
    case Limit::kThrustRate:
      return " 1/s";
  }
  return "";
}

std::string what_of(Limit limit) {
  switch (limit) {
    case Limit::kThrustMax:
    case Limit::kThrustMin:
      return "delta_T";
    case Limit::kTiltRate:
      return "tilt rate";
    case Limit::kThrustRate:
      return "thrust rate";
  }
  return "";
}

std::string place_text(const WorstPlace& p, const Path& path, double required) {
  const bool lower = p.limit == Limit::kThrustMin;
  const double excess = lower ? 1.0 - p.value / p.bound : p.value / p.bound - 1.0;
  std::string verdict;
  if (p.margin < 0.0) {
    verdict = fmt::format("{} by {:.2f} %", lower ? "below" : "over", 100.0 * excess);
  } else if (p.margin < required) {
    verdict = fmt::format("within the limit but margin {:.2f} % < {:.2f} %", 100.0 * p.margin,
                          100.0 * required);
  } else {
    verdict = fmt::format("margin {:.2f} %", 100.0 * p.margin);
  }
  return fmt::format("{:<11} l = {:9.2f} m  {}: {} {:.4g}{} {} {:.4g}{} at {:.3g} m/s, {}",
                     limit_name(p.limit), p.l_m, command_label(path, p.command), what_of(p.limit),
                     p.value, unit_of(p.limit), lower ? "vs min" : "vs max", p.bound,
                     unit_of(p.limit), p.speed_mps, verdict);
}

}  // namespace

bool sampled_coarser_than_checks(const Path& path) {
  return path.step_m > kResolveStepMax_m * (1.0 + 1e-9);
}

std::string coarse_sampling_note(const Path& path) {
  if (!sampled_coarser_than_checks(path)) return {};
  return fmt::format(
      "  (checked at the path's samples only, every {:g} m: a limit can be broken between them; "
      "samples every {:g} m resolve the curvature filter)\n",
      path.step_m, kResolveStepMax_m);
}

std::string format_check_report(const CheckReport& r, const Path& path, std::size_t max_places) {
  std::string out = coarse_sampling_note(path);
  if (r.feasible) {
    out += fmt::format(
        "  FEASIBLE: every limit holds with margin >= {:.3g} % (worst margin "
        "{:.2f} %)\n",
        100.0 * r.required_margin, 100.0 * r.worst_margin);
  } else {
    std::set<int> commands;
    for (const WorstPlace& p : r.violations) commands.insert(p.command);
    out += fmt::format(
        "  INFEASIBLE: {} limit{} short in {} command{} (required margin {:.3g} %, "
        "worst margin {:.2f} %)\n",
        r.violations.size(), r.violations.size() == 1 ? "" : "s", commands.size(),
        commands.size() == 1 ? "" : "s", 100.0 * r.required_margin, 100.0 * r.worst_margin);
    out += "  worst places (per command and limit, worst first):\n";
    for (std::size_t i = 0; i < r.violations.size() && i < max_places; ++i) {
      out += "    " + place_text(r.violations[i], path, r.required_margin) + "\n";
    }
    if (r.violations.size() > max_places) {
      out += fmt::format("    ... and {} more\n", r.violations.size() - max_places);
    }
  }
  out += "  per limit, whole path:\n";
  for (const auto& w : r.worst) {
    if (w && std::isfinite(w->margin))
      out += "    " + place_text(*w, path, r.required_margin) + "\n";
  }
  return out;
}

}  // namespace qpath
