#include "qpath/feasibility/design_velocity.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <ceres/ceres.h>
#include <fmt/format.h>

namespace qpath {

namespace {

// The samples [begin, end) of one command.
struct SampleRange {
  std::size_t begin = 0, end = 0;
};

std::vector<SampleRange> command_ranges(const std::vector<SampleGeometry>& geometry,
                                        std::size_t commands) {
  std::vector<SampleRange> ranges(commands);
  std::vector<bool> seen(commands, false);
  for (std::size_t i = 0; i < geometry.size(); ++i) {
    const auto c = static_cast<std::size_t>(geometry[i].command);
    if (c >= commands) continue;
    if (!seen[c]) ranges[c].begin = i, seen[c] = true;
    ranges[c].end = i + 1;
  }
  return ranges;
}

// Residual of one interval end: smallest margin over the candidate samples of a command at
// speed V minus the required margin; its derivative is that of the active sample and limit
// (margins_at_speed). The candidates are the samples near the smallest margin at the bracket's
// ends; the root is verified against every sample afterwards.
class WorstMarginCost final : public ceres::SizedCostFunction<1, 1> {
 public:
  WorstMarginCost(const std::vector<SampleGeometry>& geometry, std::vector<std::size_t> samples,
                  const Vehicle& vehicle, double margin)
      : geometry_(geometry), samples_(std::move(samples)), vehicle_(vehicle), margin_(margin) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double V = parameters[0][0];
    double worst = INFINITY, slope = 0.0;
    for (const std::size_t i : samples_) {
      const MarginsAtSpeed m = margins_at_speed(geometry_[i], V, vehicle_);
      for (std::size_t k = 0; k < kLimitCount; ++k) {
        if (m.value[k] < worst) worst = m.value[k], slope = m.d_dspeed[k];
      }
    }
    if (!std::isfinite(worst)) return false;
    residuals[0] = worst - margin_;
    if (jacobians != nullptr && jacobians[0] != nullptr) jacobians[0][0] = slope;
    return true;
  }

 private:
  const std::vector<SampleGeometry>& geometry_;
  std::vector<std::size_t> samples_;
  const Vehicle& vehicle_;
  double margin_;
};

// Candidates for the residual: the samples of a range with the smallest margins at speed lo and
// at hi (at most `count` of each), and the smallest margins there.
struct Candidates {
  std::vector<std::size_t> samples;
  double min_lo = INFINITY, min_hi = INFINITY;
};

Candidates candidates(const std::vector<SampleGeometry>& geometry, std::size_t begin,
                      std::size_t end, double lo, double hi, const Vehicle& vehicle,
                      std::size_t count) {
  std::vector<std::pair<double, std::size_t>> at_lo, at_hi;
  at_lo.reserve(end - begin);
  at_hi.reserve(end - begin);
  for (std::size_t i = begin; i < end; ++i) {
    at_lo.emplace_back(requirement_at(geometry[i], {lo, 0.0, 0.0}, vehicle).worst_margin(), i);
    at_hi.emplace_back(requirement_at(geometry[i], {hi, 0.0, 0.0}, vehicle).worst_margin(), i);
  }
  Candidates out;
  for (auto* list : {&at_lo, &at_hi}) {
    const std::size_t n = std::min(count, list->size());
    std::partial_sort(list->begin(), list->begin() + static_cast<std::ptrdiff_t>(n), list->end());
    for (std::size_t k = 0; k < n; ++k) out.samples.push_back((*list)[k].second);
  }
  if (!at_lo.empty()) out.min_lo = at_lo.front().first, out.min_hi = at_hi.front().first;
  std::sort(out.samples.begin(), out.samples.end());
  out.samples.erase(std::unique(out.samples.begin(), out.samples.end()), out.samples.end());
  return out;
}

// Samples per bracket end that the residual follows (the rest is checked after the solve).
constexpr std::size_t kCandidates = 32;

// A bracketed end of a feasible interval: the margin crosses the required one in [lo, hi].
struct Crossing {
  std::size_t command = 0;
  double lo = 0.0, hi = 0.0;
  bool rising = false;  // infeasible below, feasible above
  double speed = 0.0;   // the solved speed
};

double full_margin(const std::vector<SampleGeometry>& geometry, SampleRange r, double V,
                   const Vehicle& vehicle) {
  return worst_margin_at_speed(geometry, r.begin, r.end, V, vehicle).margin;
}

// Whether every sample of indices keeps the margin at speed V (stops at the first that does
// not: the scan's speeds above v_max are decided by the first few samples).
bool all_keep(const std::vector<SampleGeometry>& geometry, const std::vector<std::size_t>& indices,
              double V, const Vehicle& vehicle, double margin) {
  const Progression p{V, 0.0, 0.0};
  for (const std::size_t i : indices) {
    if (requirement_at(geometry[i], p, vehicle).worst_margin() < margin) return false;
  }
  return true;
}

// Root of full_margin - margin in [lo, hi] by bisection (the fallback, and what tests compare).
double bisect(const std::vector<SampleGeometry>& geometry, SampleRange r, const Vehicle& vehicle,
              double margin, double lo, double hi, bool rising) {
  for (int i = 0; i < 100 && hi - lo > 1e-12 * std::max(1.0, hi); ++i) {
    const double mid = 0.5 * (lo + hi);
    const bool ok = full_margin(geometry, r, mid, vehicle) >= margin;
    if (ok != rising) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

ceres::Solver::Options solver_options(int max_iterations) {
  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
    o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    o.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  } else if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)) {
    o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    o.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  } else {
    o.linear_solver_type = ceres::DENSE_QR;
  }
  o.max_num_iterations = max_iterations;
  o.function_tolerance = 1e-16;
  o.gradient_tolerance = 1e-30;
  o.parameter_tolerance = 1e-13;
  o.num_threads = 1;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  return o;
}

// The binding place at an interval end: the worst sample just on the infeasible side.
SpeedBound bound_at(const std::vector<SampleGeometry>& geometry, SampleRange r, double V,
                    bool infeasible_above, const Vehicle& vehicle) {
  const double probe = V * (infeasible_above ? 1.0 + 1e-9 : 1.0 - 1e-9);
  const WorstMargin w = worst_margin_at_speed(geometry, r.begin, r.end, probe, vehicle);
  const Requirement req = requirement_at(geometry[w.sample], {V, 0.0, 0.0}, vehicle);
  SpeedBound b;
  b.speed_mps = V;
  b.place = {w.limit,
             req.l_m,
             req.command,
             requirement_value(req, w.limit),
             limit_bound(vehicle, w.limit),
             req.margins[static_cast<int>(w.limit)],
             V};
  return b;
}

// Intersection of two sorted lists of disjoint intervals.
std::vector<SpeedInterval> intersect(const std::vector<SpeedInterval>& a,
                                     const std::vector<SpeedInterval>& b) {
  std::vector<SpeedInterval> out;
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    SpeedInterval s;
    const SpeedInterval& x = a[i];
    const SpeedInterval& y = b[j];
    if (x.lo_mps >= y.lo_mps) {
      s.lo_mps = x.lo_mps, s.lo_bound = x.lo_bound;
    } else {
      s.lo_mps = y.lo_mps, s.lo_bound = y.lo_bound;
    }
    if (x.hi_mps <= y.hi_mps) {
      s.hi_mps = x.hi_mps, s.hi_bound = x.hi_bound;
    } else {
      s.hi_mps = y.hi_mps, s.hi_bound = y.hi_bound;
    }
    if (s.lo_mps <= s.hi_mps) out.push_back(s);
    if (x.hi_mps < y.hi_mps) {
      ++i;
    } else {
      ++j;
    }
  }
  return out;
}

}  // namespace

DesignVelocityReport design_velocity(const Path& path, const Vehicle& vehicle,
                                     const DesignVelocityOptions& options) {
  DesignVelocityReport report;
  report.margin = options.margin;
  report.speed_max_mps = options.speed_max_mps;
  const std::vector<SampleGeometry> geometry = sample_geometry(path);
  std::size_t commands = path.commands.size();
  for (const SampleGeometry& g : geometry) {
    commands = std::max(commands, static_cast<std::size_t>(g.command) + 1);
  }
  const std::vector<SampleRange> ranges = command_ranges(geometry, commands);

  // 1. Bracket: scan speeds on a thinned set of samples of each command.
  if (!(options.speed_max_mps > 0.0 && options.speed_max_mps <= 1e4) ||
      !(options.scan_step_mps > 0.0 && options.speed_max_mps / options.scan_step_mps <= 1e6)) {
    throw InputError(
        fmt::format("--vmax: expected a top speed in (0, 1e4] m/s scanned in at most "
                    "1e6 steps, got {:g} m/s in steps of {:g} m/s",
                    options.speed_max_mps, options.scan_step_mps));
  }
  const int scan_points = std::max(
      1, static_cast<int>(std::ceil(options.speed_max_mps / options.scan_step_mps - 1e-9)));
  const double h = options.speed_max_mps / scan_points;
  const auto stride = static_cast<std::size_t>(
      std::max(1.0, std::floor(options.scan_spacing_m / std::max(path.step_m, 1e-12))));
  std::vector<Crossing> crossings;
  std::vector<std::vector<bool>> feasible_at(commands);  // per command, per scan speed
  for (std::size_t c = 0; c < commands; ++c) {
    const SampleRange r = ranges[c];
    std::vector<std::size_t> thin;
    for (std::size_t i = r.begin; i < r.end; i += stride) thin.push_back(i);
    if (r.end > r.begin && thin.back() != r.end - 1) thin.push_back(r.end - 1);
    feasible_at[c].resize(scan_points + 1);
    for (int j = 0; j <= scan_points; ++j) {
      feasible_at[c][j] =
          thin.empty() || all_keep(geometry, thin, j * h, vehicle, options.margin);
      if (j > 0 && feasible_at[c][j] != feasible_at[c][j - 1]) {
        crossings.push_back({c, (j - 1) * h, j * h, feasible_at[c][j], 0.0});
      }
    }
  }

  // 2. Make each bracket hold a sign change of the full-sample margin (the thinned scan can be
  // off by a little), then solve all interval ends in one bounded Ceres problem.
  std::vector<Candidates> chosen;
  for (Crossing& x : crossings) {
    const SampleRange r = ranges[x.command];
    Candidates c;
    for (int k = 0; k < 8; ++k) {
      c = candidates(geometry, r.begin, r.end, x.lo, x.hi, vehicle, kCandidates);
      const bool lo_ok = c.min_lo >= options.margin, hi_ok = c.min_hi >= options.margin;
      if (lo_ok == !x.rising && hi_ok == x.rising) break;
      if (lo_ok != !x.rising) x.lo = std::max(0.0, x.lo - h);
      if (hi_ok != x.rising) x.hi = std::min(options.speed_max_mps, x.hi + h);
    }
    x.speed = 0.5 * (x.lo + x.hi);
    chosen.push_back(std::move(c));
  }
  if (!crossings.empty()) {
    ceres::Problem::Options problem_options;
    problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    for (std::size_t k = 0; k < crossings.size(); ++k) {
      Crossing& x = crossings[k];
      problem.AddResidualBlock(
          new WorstMarginCost(geometry, std::move(chosen[k].samples), vehicle, options.margin),
          nullptr, &x.speed);
      problem.SetParameterLowerBound(&x.speed, 0, x.lo);
      problem.SetParameterUpperBound(&x.speed, 0, x.hi);
    }
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options(options.max_iterations), &problem, &summary);
    report.solver.problems = 1;
    report.solver.parameters = static_cast<int>(crossings.size());
    report.solver.iterations = static_cast<int>(summary.iterations.size());
    report.solver.usable = summary.IsSolutionUsable();
    report.solver.brief_report = summary.BriefReport() + "\n";
    // Verify each root against the sampled check; bisect where Ceres fell short.
    for (Crossing& x : crossings) {
      const SampleRange r = ranges[x.command];
      const double residual = full_margin(geometry, r, x.speed, vehicle) - options.margin;
      if (!summary.IsSolutionUsable() || !(std::abs(residual) < 1e-9)) {
        x.speed = bisect(geometry, r, vehicle, options.margin, x.lo, x.hi, x.rising);
        ++report.solver.fallbacks;
      }
    }
  }

  // 3. Intervals per command, then their intersection for the whole path.
  std::size_t next = 0;
  for (std::size_t c = 0; c < commands; ++c) {
    CommandVelocity cv;
    cv.command = static_cast<int>(c);
    cv.name = c < path.commands.size() ? path.commands[c].name : fmt::format("command {}", c);
    const SampleRange r = ranges[c];
    std::optional<SpeedInterval> open;
    if (feasible_at[c][0]) open = SpeedInterval{0.0, 0.0, std::nullopt, std::nullopt};
    for (; next < crossings.size() && crossings[next].command == c; ++next) {
      const Crossing& x = crossings[next];
      if (x.rising) {
        open = SpeedInterval{x.speed, 0.0, bound_at(geometry, r, x.speed, false, vehicle),
                             std::nullopt};
      } else if (open) {
        open->hi_mps = x.speed;
        open->hi_bound = bound_at(geometry, r, x.speed, true, vehicle);
        cv.intervals.push_back(*open);
        open.reset();
      }
    }
    if (open) {
      open->hi_mps = options.speed_max_mps;
      cv.intervals.push_back(*open);
    }
    cv.v_max_mps = cv.intervals.empty() ? 0.0 : cv.intervals.back().hi_mps;
    report.commands.push_back(cv);
  }
  if (!report.commands.empty()) {
    report.intervals = report.commands.front().intervals;
    for (std::size_t c = 1; c < report.commands.size(); ++c) {
      report.intervals = intersect(report.intervals, report.commands[c].intervals);
    }
  }
  report.v_max_mps = report.intervals.empty() ? 0.0 : report.intervals.back().hi_mps;
  return report;
}

std::string format_intervals(const std::vector<SpeedInterval>& intervals) {
  if (intervals.empty()) return "none";
  std::string out;
  for (const SpeedInterval& s : intervals) {
    if (!out.empty()) out += " u ";
    out += fmt::format("[{:.4g}, {:.4g}{}]", s.lo_mps, s.hi_mps, s.hi_bound ? "" : "+");
  }
  return out;
}

namespace {

std::string bound_text(const Path& path, const SpeedBound& b) {
  return fmt::format("{} at l = {:.2f} m in {}", limit_name(b.place.limit), b.place.l_m,
                     command_label(path, b.place.command));
}

}  // namespace

std::string format_design_velocity(const DesignVelocityReport& r, const Path& path) {
  std::string out = fmt::format(
      "feasible constant speeds (margin {:.3g} %, searched up to {:.4g} m/s): "
      "{} m/s\n",
      100.0 * r.margin, r.speed_max_mps, format_intervals(r.intervals));
  if (r.intervals.empty()) {
    out += "  v_max: none (no constant speed is feasible)\n";
  } else {
    const SpeedInterval& top = r.intervals.back();
    out += fmt::format("  v_max {:.4f} m/s", r.v_max_mps);
    out += top.hi_bound ? fmt::format(", bound by {}\n", bound_text(path, *top.hi_bound))
                        : " (the end of the search range)\n";
    for (const SpeedInterval& s : r.intervals) {
      if (s.lo_bound) {
        out += fmt::format("  feasible again from {:.4f} m/s: below it {}\n", s.lo_mps,
                           bound_text(path, *s.lo_bound));
      }
    }
  }
  out += "  per command:\n";
  for (const CommandVelocity& c : r.commands) {
    out += fmt::format("    {:<40} v_max {:8.4f} m/s  {}", command_label(path, c.command),
                       c.v_max_mps, format_intervals(c.intervals));
    if (!c.intervals.empty() && c.intervals.back().hi_bound) {
      out += fmt::format("  ({} at l = {:.2f} m)",
                         limit_name(c.intervals.back().hi_bound->place.limit),
                         c.intervals.back().hi_bound->place.l_m);
    }
    out += "\n";
  }
  return out;
}

}  // namespace qpath
