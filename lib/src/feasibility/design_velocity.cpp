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

// Candidates for the residual: the samples with the smallest margins at speed lo and at hi
// (at most `count` of each) among those of `pool`, and the smallest margins there.
struct Candidates {
  std::vector<std::size_t> samples;
  double min_lo = INFINITY, min_hi = INFINITY;
};

Candidates candidates(const std::vector<SampleGeometry>& geometry,
                      const std::vector<std::size_t>& pool, double lo, double hi,
                      const Vehicle& vehicle, std::size_t count) {
  std::vector<std::pair<double, std::size_t>> at_lo, at_hi;
  at_lo.reserve(pool.size());
  at_hi.reserve(pool.size());
  for (const std::size_t i : pool) {
    at_lo.emplace_back(constant_speed_margin(geometry[i], lo, vehicle), i);
    at_hi.emplace_back(constant_speed_margin(geometry[i], hi, vehicle), i);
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

// Every sample of a range, as a pool for candidates.
std::vector<std::size_t> all_samples(SampleRange r) {
  std::vector<std::size_t> pool(r.end - r.begin);
  for (std::size_t i = 0; i < pool.size(); ++i) pool[i] = r.begin + i;
  return pool;
}

// The samples within `radius` of the `seeds` thinned samples with the smallest margins at speed
// lo and at hi: where the full-resolution minimum lies when the margins are smooth along the
// path (the thinned samples are `radius` apart).
std::vector<std::size_t> near_worst_thinned(const std::vector<SampleGeometry>& geometry,
                                            const std::vector<std::size_t>& thin, SampleRange r,
                                            std::size_t radius, double lo, double hi,
                                            const Vehicle& vehicle, std::size_t seeds) {
  const Candidates worst = candidates(geometry, thin, lo, hi, vehicle, seeds);
  std::vector<std::size_t> pool;
  std::size_t covered = r.begin;                  // samples below this are in the pool already
  for (const std::size_t seed : worst.samples) {  // sorted
    const std::size_t first = std::max({covered, r.begin, seed - std::min(seed, radius)});
    const std::size_t end = std::min(r.end, seed + radius + 1);
    for (std::size_t i = first; i < end; ++i) pool.push_back(i);
    covered = std::max(covered, end);
  }
  return pool;
}

// Samples per bracket end that the residual follows (the rest is checked after the solve).
constexpr std::size_t kCandidates = 32;
// Thinned samples per bracket end whose neighbourhoods the candidates are first chosen from.
constexpr std::size_t kSeeds = 4;
// The samples whose margin at a solved end is within this of the smallest there join the
// candidates when the end fails its check.
constexpr double kNearBinding = 1e-4;
// Solves with the candidates grown by the samples binding at the solved speed, before all
// samples are taken.
constexpr int kRounds = 3;

// A bracketed end of a feasible interval: the margin crosses the required one in [lo, hi].
struct Crossing {
  std::size_t command = 0;
  double lo = 0.0, hi = 0.0;
  bool rising = false;                  // infeasible below, feasible above
  double speed = 0.0;                   // the solved speed
  double scan_lo = 0.0, scan_hi = 0.0;  // the bracket as the scan found it
  std::vector<std::size_t> candidates;  // the samples the residual follows (sorted)
  // Set by check_end at the solved speed:
  double residual = INFINITY;     // smallest margin over all samples minus the required one
  std::vector<std::size_t> near;  // the samples within kNearBinding of that smallest margin
  SpeedBound bound;               // the binding place
};

double full_margin(const std::vector<SampleGeometry>& geometry, SampleRange r, double V,
                   const Vehicle& vehicle) {
  return worst_margin_at_speed(geometry, r.begin, r.end, V, vehicle).margin;
}

// Whether every sample of indices keeps the margin at speed V. Stops at the first that does not,
// trying first the one that did not at the last call (`suspect`, a position in indices, updated):
// the scan's speeds above v_max are then decided by one sample each.
bool all_keep(const std::vector<SampleGeometry>& geometry, const std::vector<std::size_t>& indices,
              double V, const Vehicle& vehicle, double margin, std::size_t& suspect) {
  const auto keeps = [&](std::size_t k) {
    return constant_speed_margin(geometry[indices[k]], V, vehicle) >= margin;
  };
  if (suspect < indices.size() && !keeps(suspect)) return false;
  for (std::size_t k = 0; k < indices.size(); ++k) {
    if (k != suspect && !keeps(k)) {
      suspect = k;
      return false;
    }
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

// Margins this close count as a tie (a settled turn's samples differ by rounding only).
constexpr double kTie = 1e-12;

// Checks a solved interval end against every sample of its command: sets its residual (the
// smallest margin there minus the required one), the samples near that smallest margin and the
// binding place: the sample and limit with the smallest margin at the end's speed, of ties the
// first along the path (a settled turn's plateau: where it starts).
void check_end(const std::vector<SampleGeometry>& geometry, SampleRange r, const Vehicle& vehicle,
               double margin, Crossing& x) {
  const double V = x.speed;
  std::vector<double> margins(r.end - r.begin);
  double smallest = INFINITY;
  for (std::size_t i = r.begin; i < r.end; ++i) {
    margins[i - r.begin] = constant_speed_margin(geometry[i], V, vehicle);
    smallest = std::min(smallest, margins[i - r.begin]);
  }
  x.near.clear();
  std::size_t binding = r.end;
  for (std::size_t i = r.begin; i < r.end; ++i) {
    if (margins[i - r.begin] <= smallest + kNearBinding) x.near.push_back(i);
    if (binding == r.end && margins[i - r.begin] <= smallest + kTie) binding = i;
  }
  x.residual = smallest - margin;
  x.bound = {};
  x.bound.speed_mps = V;
  if (binding == r.end) return;  // no finite margin: the check fails
  const Requirement req = requirement_at(geometry[binding], {V, 0.0, 0.0}, vehicle);
  const Limit limit = req.worst_limit();
  x.bound.place = {limit,
                   req.l_m,
                   req.command,
                   requirement_value(req, limit),
                   limit_bound(vehicle, limit),
                   req.margins[static_cast<int>(limit)],
                   V};
}

// Widens the crossing's bracket until the candidates' smallest margins change sign across it
// (the thinned scan can be off by a little) and sets its candidates; pool(lo, hi) gives the
// samples they come from.
template <class Pool>
void bracket(Crossing& x, const std::vector<SampleGeometry>& geometry, const Pool& pool,
             double step, double speed_max, double margin, const Vehicle& vehicle) {
  Candidates c;
  for (int k = 0; k < 8; ++k) {
    c = candidates(geometry, pool(x.lo, x.hi), x.lo, x.hi, vehicle, kCandidates);
    const bool lo_ok = c.min_lo >= margin, hi_ok = c.min_hi >= margin;
    if (lo_ok == !x.rising && hi_ok == x.rising) break;
    if (lo_ok != !x.rising) x.lo = std::max(0.0, x.lo - step);
    if (hi_ok != x.rising) x.hi = std::min(speed_max, x.hi + step);
  }
  x.speed = 0.5 * (x.lo + x.hi);
  x.candidates = std::move(c.samples);
}

// Solves the crossings' speeds in one bounded Ceres problem (a parameter each, with the residual
// over its candidates), adds the run to the report and says whether its solution is usable.
bool solve_crossings(const std::vector<Crossing*>& crossings,
                     const std::vector<SampleGeometry>& geometry, const Vehicle& vehicle,
                     double margin, int max_iterations, SolverReport& report) {
  if (crossings.empty()) return true;
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (std::size_t k = 0; k < crossings.size(); ++k) {
    Crossing& x = *crossings[k];
    problem.AddResidualBlock(new WorstMarginCost(geometry, x.candidates, vehicle, margin), nullptr,
                             &x.speed);
    problem.SetParameterLowerBound(&x.speed, 0, x.lo);
    problem.SetParameterUpperBound(&x.speed, 0, x.hi);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(max_iterations), &problem, &summary);
  ++report.problems;
  report.parameters += static_cast<int>(crossings.size());
  report.iterations += static_cast<int>(summary.iterations.size());
  report.usable = report.usable && summary.IsSolutionUsable();
  report.brief_report += summary.BriefReport() + "\n";
  return summary.IsSolutionUsable();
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
  require_check_inputs("design velocity", options.margin);
  DesignVelocityReport report;
  report.margin = options.margin;
  report.speed_max_mps = options.speed_max_mps;
  report.scan_step_mps = options.scan_step_mps;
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
  std::vector<std::vector<std::size_t>> thinned(commands);
  for (std::size_t c = 0; c < commands; ++c) {
    const SampleRange r = ranges[c];
    std::vector<std::size_t>& thin = thinned[c];
    for (std::size_t i = r.begin; i < r.end; i += stride) thin.push_back(i);
    if (r.end > r.begin && thin.back() != r.end - 1) thin.push_back(r.end - 1);
    feasible_at[c].resize(scan_points + 1);
    std::size_t suspect = 0;
    for (int j = 0; j <= scan_points; ++j) {
      feasible_at[c][j] =
          thin.empty() || all_keep(geometry, thin, j * h, vehicle, options.margin, suspect);
      if (j > 0 && feasible_at[c][j] != feasible_at[c][j - 1]) {
        Crossing x;
        x.command = c;
        x.lo = x.scan_lo = (j - 1) * h;
        x.hi = x.scan_hi = j * h;
        x.rising = feasible_at[c][j];
        crossings.push_back(std::move(x));
      }
    }
  }

  // 2. Make each bracket hold a sign change of the candidates' margin and solve all interval
  // ends in one bounded Ceres problem; then check every end against all samples of its command.
  // The candidates first come from near the thinned samples with the smallest margins. An end
  // that fails the check gets the samples that bind at its solved speed as candidates too and
  // is solved again; one that still fails is bracketed and solved with candidates from all
  // samples, and bisected if even that fails (a fallback).
  std::vector<Crossing*> pending;
  for (Crossing& x : crossings) {
    const SampleRange r = ranges[x.command];
    const auto near = [&](double lo, double hi) {
      return near_worst_thinned(geometry, thinned[x.command], r, stride, lo, hi, vehicle, kSeeds);
    };
    bracket(x, geometry, near, h, options.speed_max_mps, options.margin, vehicle);
    pending.push_back(&x);
  }
  // Solves the ends and checks each against all samples of its command; returns those that fail.
  const auto solve_and_check = [&](const std::vector<Crossing*>& ends) {
    const bool usable = solve_crossings(ends, geometry, vehicle, options.margin,
                                        options.max_iterations, report.solver);
    std::vector<Crossing*> failed;
    for (Crossing* x : ends) {
      check_end(geometry, ranges[x->command], vehicle, options.margin, *x);
      if (!usable || !(std::abs(x->residual) < 1e-9)) failed.push_back(x);
    }
    return failed;
  };
  std::vector<Crossing*> exhaustive;
  for (int round = 0; round < kRounds && !pending.empty(); ++round) {
    std::vector<Crossing*> again;
    for (Crossing* x : solve_and_check(pending)) {
      // The samples that bind at the solved speed join the candidates (an end that had them
      // all would be solved the same again).
      std::vector<std::size_t> merged;
      std::set_union(x->candidates.begin(), x->candidates.end(), x->near.begin(), x->near.end(),
                     std::back_inserter(merged));
      const bool grew = merged.size() > x->candidates.size();
      x->candidates = std::move(merged);
      (grew && round + 1 < kRounds ? again : exhaustive).push_back(x);
    }
    pending = std::move(again);
  }
  if (!exhaustive.empty()) {
    for (Crossing* x : exhaustive) {
      x->lo = x->scan_lo, x->hi = x->scan_hi;
      const std::vector<std::size_t> every = all_samples(ranges[x->command]);
      const auto pool = [&every](double, double) { return every; };
      bracket(*x, geometry, pool, h, options.speed_max_mps, options.margin, vehicle);
    }
    for (Crossing* x : solve_and_check(exhaustive)) {
      x->speed =
          bisect(geometry, ranges[x->command], vehicle, options.margin, x->lo, x->hi, x->rising);
      check_end(geometry, ranges[x->command], vehicle, options.margin, *x);
      ++report.solver.fallbacks;
    }
  }

  // 3. Intervals per command, then their intersection for the whole path.
  std::size_t next = 0;
  for (std::size_t c = 0; c < commands; ++c) {
    CommandVelocity cv;
    cv.command = static_cast<int>(c);
    cv.name = c < path.commands.size() ? path.commands[c].name : fmt::format("command {}", c);
    std::optional<SpeedInterval> open;
    if (feasible_at[c][0]) open = SpeedInterval{0.0, 0.0, std::nullopt, std::nullopt};
    for (; next < crossings.size() && crossings[next].command == c; ++next) {
      const Crossing& x = crossings[next];
      if (x.rising) {
        open = SpeedInterval{x.speed, 0.0, x.bound, std::nullopt};
      } else if (open) {
        open->hi_mps = x.speed;
        open->hi_bound = x.bound;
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
  return out + " m/s";
}

namespace {

std::string bound_text(const Path& path, const SpeedBound& b) {
  return fmt::format("{} at l = {:.2f} m in {}", limit_name(b.place.limit), b.place.l_m,
                     command_label(path, b.place.command));
}

}  // namespace

std::string format_design_velocity(const DesignVelocityReport& r, const Path& path) {
  std::string out = coarse_sampling_note(path) +
                    fmt::format(
                        "feasible constant speeds (margin {:.3g} %, searched up to {:.4g} m/s): "
                        "{}\n",
                        100.0 * r.margin, r.speed_max_mps, format_intervals(r.intervals));
  if (r.intervals.empty()) {
    out += fmt::format(
        "  v_max: none (no constant speed found feasible: scanned every {:g} m/s, a feasible band "
        "narrower than that can be missed)\n",
        r.scan_step_mps);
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
  std::size_t width = 0;  // of the labels, so that the columns line up
  for (const CommandVelocity& c : r.commands) {
    width = std::max(width, command_label(path, c.command).size());
  }
  for (const CommandVelocity& c : r.commands) {
    out += fmt::format("    {:<{}} v_max {:8.4f} m/s  {}", command_label(path, c.command), width,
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
