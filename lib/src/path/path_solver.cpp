#include "qpath/path/path_solver.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>

#include <ceres/ceres.h>
#include <fmt/format.h>
#include <Eigen/Dense>

#include "qpath/parallel_for.hpp"

namespace qpath {

namespace {

// Angles weigh as lengths of this lever arm in the least-squares sum: 0.1 rad ~ 1 m [m/rad].
constexpr double kAngleWeight_m = 10.0;

// Where the solver's unknowns live in the script: command index and free range index.
struct Unknown {
  std::size_t command = 0;
  std::size_t range = 0;
};

// How far a path meets its constraints: not every one; not every one, but each within a thousand
// tolerances (the search's sampling can leave the closure there, and the polish at the final step
// meets it: the gate course fitted for the racer ends its search at 8-33 tolerances; fitted for
// the hummingbird at 7 m/s, far from a solution, at 5.6e7); every one (within its tolerance);
// or every one a hundred times over (where the solver stops: a constraint no free value moves,
// such as the direction of a lap of turns, keeps the sampling's small error, so the cost alone
// never gets there).
enum class Met { no, near, all, well };

Met how_met(const std::vector<ConstraintResidual>& blocks) {
  const auto within = [&blocks](double share) {
    return std::all_of(blocks.begin(), blocks.end(), [share](const ConstraintResidual& b) {
      return b.error() <= share * b.tolerance;
    });
  };
  return within(0.01) ? Met::well : within(1.0) ? Met::all : within(1000.0) ? Met::near : Met::no;
}

// Not every constraint met (Met::no or Met::near).
bool unmet(Met m) {
  return m == Met::no || m == Met::near;
}

// The constraints' residuals as one vector of a script whose free values are x.
class PathResiduals {
 public:
  PathResiduals(const Script& script, GenerateOptions generate, unsigned threads,
                double relative_probe = 1e-5)
      : script_(script),
        generate_(generate),
        probe_generate_(generate),
        threads_(threads),
        relative_probe_(relative_probe) {
    generate_.cache = &cache_;        // commands before a changed value resolve as before
    probe_generate_.cache = nullptr;  // (probes run in parallel; they start at the change)
    for (std::size_t c = 0; c < script.commands.size(); ++c) {
      for (std::size_t r = 0; r < script.commands[c].free.size(); ++r) unknowns_.push_back({c, r});
    }
    size_ = residual_component_count(script);
  }

  std::size_t unknowns() const { return unknowns_.size(); }
  std::size_t size() const { return size_; }
  int evaluations() const { return evaluations_; }
  const FreeRange& range(std::size_t j) const {
    const Unknown& u = unknowns_[j];
    return script_.commands[u.command].free[u.range];
  }
  std::size_t command(std::size_t j) const { return unknowns_[j].command; }

  //! The script with free values x.
  Script with(const double* x) const {
    Script s = script_;
    for (std::size_t j = 0; j < unknowns_.size(); ++j) {
      set_free_value(s.commands[unknowns_[j].command], range(j).key, x[j]);
    }
    return s;
  }

  //! The constraint residuals of a script's path.
  std::vector<ConstraintResidual> blocks(const Script& s) const {
    ++evaluations_;
    return constraint_residuals(s, generate_path(s, generate_));
  }

  //! The weighted residual vector at x; false where the path cannot be built there. With met,
  //! also how far the constraints are met. Keeps the path at x for the probes of jacobian(x).
  bool evaluate(const double* x, double* out, Met* met = nullptr) const {
    base_.valid = false;
    base_.blocks.clear();
    const Script s = with(x);
    GenerateOptions generate = generate_;
    generate.checkpoints = &base_.checkpoints;
    try {
      base_.path = generate_path(s, generate);
    } catch (const InputError&) {
      return false;
    }
    ++evaluations_;
    base_.x.assign(x, x + unknowns_.size());
    base_.valid = true;
    base_.blocks = constraint_residuals(s, base_.path);
    return weigh(base_.blocks, out, met);
  }

  //! The constraints of the last evaluate() (empty where its path could not be built).
  const std::vector<ConstraintResidual>& evaluated_blocks() const { return base_.blocks; }

  //! The constraint residuals at x: the last evaluate()'s if it was at x (the same path, bit
  //! for bit: it was generated cold), else those of a path generated now.
  std::vector<ConstraintResidual> blocks_at(const std::vector<double>& x) const {
    if (base_.valid && base_.x == x) return base_.blocks;
    return blocks(with(x.data()));
  }

  //! evaluate at a probe that differs from the last evaluated x in free value j alone: the path
  //! is the same up to j's command, so only the rest is generated (generate_path_from).
  bool evaluate_probe(const double* x, std::size_t j, double* out) const {
    for (std::size_t i = 0; i < unknowns_.size(); ++i) {
      if (i != j && !(base_.valid && x[i] == base_.x[i])) return evaluate(x, out);
    }
    const Script s = with(x);
    std::vector<ConstraintResidual> b;
    GenerateOptions probe = probe_generate_;
    probe.hints = &base_.checkpoints;  // each Newton starts where the base's ended
    try {
      b = constraint_residuals(
          s, generate_path_from(s, probe, base_.path, base_.checkpoints, command(j)));
    } catch (const InputError&) {
      return false;
    }
    ++evaluations_;
    return weigh(b, out, nullptr);
  }

  //! Forward differences of evaluate (backward at the upper bound, or where the forward probe
  //! cannot be built); false where neither can. Call right after evaluate(x). Relative step 1e-5:
  //! well above the noise of the generator's own Newton solves (about 1e-9), and truncation about
  //! 1e-5 relative; plenty for Levenberg-Marquardt and Gauss-Newton, at one path per free value.
  bool jacobian(const double* x, const double* r, double* jac /* row-major size x n */) const {
    const std::size_t n = unknowns_.size();
    const bool from_base = base_.valid && std::equal(x, x + n, base_.x.begin());
    // The probes start from the path at x: with it, they are independent and run in parallel.
    std::vector<char> ok(n, 0);
    const auto column = [&](std::size_t j) {
      std::vector<double> probe(x, x + n), moved(size_);
      const FreeRange& b = range(j);
      const double h = relative_probe_ * std::max(1.0, std::abs(x[j]));
      double to = std::min(x[j] + h, b.max);
      probe[j] = to;
      ok[j] = to > x[j] && evaluate_probe(probe.data(), j, moved.data());
      if (!ok[j]) {
        to = std::max(x[j] - h, b.min);
        probe[j] = to;
        ok[j] = to < x[j] && evaluate_probe(probe.data(), j, moved.data());
      }
      if (!ok[j]) return;
      for (std::size_t i = 0; i < size_; ++i) jac[i * n + j] = (moved[i] - r[i]) / (to - x[j]);
    };
    parallel_for(n, from_base ? threads_ : 1, column);
    return std::all_of(ok.begin(), ok.end(), [](char c) { return c != 0; });
  }

 private:
  // The blocks as one weighted vector into out (and how far they are met into met).
  static bool weigh(const std::vector<ConstraintResidual>& blocks, double* out, Met* met) {
    std::size_t k = 0;
    for (const ConstraintResidual& block : blocks) {
      for (const double v : block.values) out[k++] = block.angular ? kAngleWeight_m * v : v;
    }
    if (met) *met = how_met(blocks);
    return true;
  }

  // The path of the last evaluate(), where its probes start from.
  struct Base {
    bool valid = false;
    std::vector<double> x;
    Path path;
    PathCheckpoints checkpoints;
    std::vector<ConstraintResidual> blocks;
  };

  Script script_;
  GenerateOptions generate_;
  GenerateOptions probe_generate_;  // generate_ without the cache
  unsigned threads_ = 1;
  double relative_probe_ = 1e-5;
  std::vector<Unknown> unknowns_;
  std::size_t size_ = 0;
  mutable std::atomic<int> evaluations_ = 0;
  mutable ResolveCache cache_;
  mutable Base base_;
};

// The residuals for Ceres: one parameter block holding every free value.
class SolveCost : public ceres::CostFunction {
 public:
  explicit SolveCost(const PathResiduals& residuals) : residuals_(residuals) {
    set_num_residuals(static_cast<int>(residuals.size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(residuals.unknowns()));
  }
  bool Evaluate(double const* const* parameters, double* r, double** jacobians) const override {
    if (!residuals_.evaluate(parameters[0], r)) return false;
    return !jacobians || !jacobians[0] || residuals_.jacobian(parameters[0], r, jacobians[0]);
  }

 private:
  const PathResiduals& residuals_;
};

// How many independent equations the constraints stand for at x: per constraint its dimension,
// less the components that hold whatever the free values are (zero and with zero derivatives).
int count_equations(const PathResiduals& p, const std::vector<double>& x,
                    SourceLocation& past_count) {
  const std::size_t n = p.unknowns();
  std::vector<double> r(p.size()), jac(p.size() * std::max<std::size_t>(n, 1), 0.0);
  const bool have_jacobian =
      p.evaluate(x.data(), r.data()) && (n == 0 || p.jacobian(x.data(), r.data(), jac.data()));
  const std::vector<ConstraintResidual> blocks = p.evaluated_blocks();
  int equations = 0;
  std::size_t row = 0;
  for (const ConstraintResidual& block : blocks) {
    int moving = 0;
    for (std::size_t i = 0; i < block.values.size(); ++i, ++row) {
      double slope = 0.0;
      for (std::size_t j = 0; j < n; ++j) slope = std::max(slope, std::abs(jac[row * n + j]));
      // (Derivatives by differences carry noise of about 1e-8 where the true one is 0.)
      const bool held =
          have_jacobian && std::abs(block.values[i]) <= block.tolerance && slope < 1e-4;
      if (!held) ++moving;
    }
    equations += std::min(moving, block.dimension);
    if (equations > static_cast<int>(n) && past_count.file.empty()) past_count = block.where;
  }
  return equations;
}

// The constraint furthest off, relative to its tolerance.
std::string worst_constraint(const std::vector<ConstraintResidual>& blocks) {
  const ConstraintResidual* worst = nullptr;
  for (const ConstraintResidual& b : blocks) {
    if (!worst || b.error() / b.tolerance > worst->error() / worst->tolerance) worst = &b;
  }
  return worst ? worst->name : "";
}

// Stops the search once every constraint is met a hundred times over.
class StopWhenMet : public ceres::IterationCallback {
 public:
  StopWhenMet(const PathResiduals& residuals, const double* x) : residuals_(residuals), x_(x) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    std::vector<ConstraintResidual> blocks;
    try {
      blocks = residuals_.blocks(residuals_.with(x_));
    } catch (const InputError&) {
      return ceres::SOLVER_CONTINUE;
    }
    return how_met(blocks) == Met::well ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
                                        : ceres::SOLVER_CONTINUE;
  }

 private:
  const PathResiduals& residuals_;
  const double* x_;
};

using Jacobian = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The smallest step (pseudo-inverse) of Gauss-Newton that keeps the free values in their ranges:
// a value the step would carry past a bound goes to the bound and is held there, and the others
// solve for what is left (at most n rounds).
Eigen::VectorXd bounded_step(const PathResiduals& p, const Jacobian& jac, const Eigen::VectorXd& r,
                             const std::vector<double>& x) {
  const std::size_t n = x.size();
  std::vector<bool> held(n, false);
  Eigen::VectorXd step = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  for (std::size_t round = 0; round <= n; ++round) {
    Eigen::MatrixXd active = jac;
    Eigen::VectorXd rhs = -r;
    for (std::size_t j = 0; j < n; ++j) {
      const auto c = static_cast<Eigen::Index>(j);
      if (!held[j]) continue;
      rhs -= jac.col(c) * step[c];
      active.col(c).setZero();
    }
    // Directions the constraints do not see (e.g. a climb's angle against its straight's
    // length, where only the height gained counts) get no step: rank cut at 1e-8.
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod;
    cod.setThreshold(1e-8);
    const Eigen::VectorXd solved = cod.compute(active).solve(rhs);
    bool changed = false;
    for (std::size_t j = 0; j < n; ++j) {
      const auto c = static_cast<Eigen::Index>(j);
      if (held[j]) continue;
      step[c] = solved[c];
      const FreeRange& b = p.range(j);
      if (x[j] + step[c] < b.min || x[j] + step[c] > b.max) {
        step[c] = std::clamp(x[j] + step[c], b.min, b.max) - x[j];
        held[j] = changed = true;
      }
    }
    if (!changed) break;
  }
  return step;
}

// Gauss-Newton with bounded steps (bounded_step), halved until the residual decreases. The
// Jacobian is kept from one run to the next (the polish at the final step starts from the
// search's); it comes fresh from `jacobian_of` when there is none yet, every `renew` iterations
// (0: never) and when a step from a carried one fails, and in between is carried along by
// Broyden's secant update (no paths). A run stops when every constraint is met a hundred times
// over; when every one is met and a step no longer halves the residual, or fails (the sampling's
// noise floor: no step gets further there); or when a step from a fresh Jacobian fails.
class GaussNewton {
 public:
  // Runs at most `iterations` steps from x; returns how many it took.
  int run(const PathResiduals& residuals, const PathResiduals& jacobian_of, std::vector<double>& x,
          int iterations, int renew);
  // How far the last run's end met the constraints.
  Met met() const { return met_; }

 private:
  Met met_ = Met::no;
  Jacobian jac_;
  bool have_jacobian_ = false;
};

int GaussNewton::run(const PathResiduals& residuals, const PathResiduals& jacobian_of,
                     std::vector<double>& x, int iterations, int renew) {
  const std::size_t n = x.size(), m = residuals.size();
  Eigen::VectorXd r(m), r_next(m);
  std::vector<double> jr(m);
  Met& met = met_;
  met = Met::no;
  if (!residuals.evaluate(x.data(), r.data(), &met)) return 0;
  bool fresh = false, need_fresh = !have_jacobian_;
  int since_fresh = 0, iteration = 0;
  for (; iteration < iterations && met != Met::well; ++iteration) {
    if (need_fresh || (renew > 0 && since_fresh >= renew)) {
      jac_.resize(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(n));
      if (!jacobian_of.evaluate(x.data(), jr.data()) ||
          !jacobian_of.jacobian(x.data(), jr.data(), jac_.data())) {
        return iteration;
      }
      have_jacobian_ = fresh = true;
      need_fresh = false;
      since_fresh = 0;
    }
    const Eigen::VectorXd step = bounded_step(residuals, jac_, r, x);
    std::vector<double> next = x;
    bool improved = false;
    Met next_met = Met::no;
    // Once every constraint is met, only the whole step is tried (halving it would not pass
    // the noise floor either).
    const double least_fraction = met == Met::all ? 1.0 : 1e-3;
    for (double fraction = 1.0; fraction >= least_fraction && !improved; fraction *= 0.5) {
      for (std::size_t j = 0; j < n; ++j) {
        const FreeRange& b = residuals.range(j);
        next[j] = std::clamp(x[j] + fraction * step[static_cast<Eigen::Index>(j)], b.min, b.max);
      }
      improved =
          residuals.evaluate(next.data(), r_next.data(), &next_met) && r_next.norm() < r.norm();
    }
    if (!improved) {
      if (fresh || met == Met::all) return iteration;
      need_fresh = true;  // the secant Jacobian led nowhere: the step again from a fresh one
      continue;
    }
    // Broyden: the Jacobian that maps the step taken onto the change of the residuals.
    Eigen::VectorXd dx(static_cast<Eigen::Index>(n));
    for (std::size_t j = 0; j < n; ++j) dx[static_cast<Eigen::Index>(j)] = next[j] - x[j];
    if (dx.squaredNorm() > 0.0)
      jac_ += ((r_next - r) - jac_ * dx) * dx.transpose() / dx.squaredNorm();
    const bool stalled = next_met == Met::all && r_next.norm() > 0.5 * r.norm();
    x = next;
    r = r_next;
    met = next_met;
    fresh = false;
    ++since_fresh;
    if (stalled) return iteration + 1;
  }
  return iteration;
}

// The rank of the residuals' Jacobian at x (singular values above 1e-6 of the largest, the
// differences' noise being about 1e-9 of it); 0 where it cannot be evaluated.
int directions_at(const PathResiduals& p, const std::vector<double>& x) {
  const std::size_t n = x.size(), m = p.size();
  std::vector<double> r(m);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jac(m, n);
  if (!p.evaluate(x.data(), r.data()) || !p.jacobian(x.data(), r.data(), jac.data())) return 0;
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(jac).singularValues();
  int rank = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) rank += s[i] > 1e-6 * s[0] ? 1 : 0;
  return rank;
}

}  // namespace

SolveReport solve_path(const Script& script, const SolveOptions& options) {
  const PathResiduals final(script, options.generate, options.threads);
  const std::size_t n = final.unknowns();
  std::vector<double> x;
  for (std::size_t j = 0; j < n; ++j) {
    x.push_back(free_value(script.commands[final.command(j)], final.range(j).key));
  }
  SolveReport report;
  bool finish = true;  // polish the search's end and, unsolved, report the Jacobian's rank
  const double final_step = path_step_m(script, options.generate);
  GenerateOptions search_generate = options.generate;
  search_generate.step_m = std::max(final_step, options.search_step_m);
  search_generate.resolve_step_scale = options.search_resolve_step_scale;
  search_generate.substeps = false;  // the search's grid as coarse as it is; the polish is exact
  if (n > 0) {
    const PathResiduals search(script, search_generate, options.threads);
    // The count on paths sampled at the final step: at the search's step the sampling's error
    // in a constraint that holds whatever the values are (the direction of a lap of turns)
    // moves with them as the commands' ends slide along the grid, and would count as an
    // equation. The commands may be resolved as coarsely as in the search: that moves the
    // residuals by about 1e-12 rad per radian, far below the count's 1e-6.
    SourceLocation past_count;
    const PathResiduals counting(script, search_generate, options.threads, 1e-2);
    report.equations = count_equations(counting, x, past_count);
    if (report.equations > static_cast<int>(n)) {
      throw InputError(past_count,
                       fmt::format("the constraints ask for {} equations but the script has "
                                   "only {} free value{}; free more values or drop constraints",
                                   report.equations, n, n == 1 ? "" : "s"));
    }
    ceres::Problem problem;
    problem.AddResidualBlock(new SolveCost(search), nullptr, x.data());
    for (std::size_t j = 0; j < n; ++j) {
      problem.SetParameterLowerBound(x.data(), static_cast<int>(j), final.range(j).min);
      problem.SetParameterUpperBound(x.data(), static_cast<int>(j), final.range(j).max);
    }
    ceres::Solver::Options solver;
    solver.linear_solver_type = ceres::DENSE_QR;
    solver.function_tolerance = 1e-10;
    solver.gradient_tolerance = 1e-15;
    solver.parameter_tolerance = 1e-13;
    solver.logging_type = ceres::SILENT;
    solver.update_state_every_iteration = true;
    StopWhenMet stop(search, x.data());
    solver.callbacks.push_back(&stop);
    // Levenberg-Marquardt (Ceres) for `iterations` steps from x.
    const auto levenberg_marquardt = [&](int iterations) {
      solver.max_num_iterations = iterations;
      ceres::Solver::Summary summary;
      ceres::Solve(solver, &problem, &summary);
      report.iterations += static_cast<int>(summary.iterations.size());  // (0 is the start)
      report.brief_report += summary.BriefReport() + "\n";
    };
    levenberg_marquardt(options.max_iterations);
    // Levenberg-Marquardt under Ceres's bounds crawls once a value nears its bound (each step
    // is cut short at the box); Gauss-Newton with held bounds finishes in a few steps.
    GaussNewton gauss_newton;
    report.iterations += gauss_newton.run(search, search, x, options.gauss_newton_iterations, 0);
    // Where Gauss-Newton stops short (no step along its direction decreases the residuals, far
    // from a solution), Levenberg-Marquardt's damped steps go on from there, then Gauss-Newton
    // again: slower, and only where the fast way failed.
    if (unmet(gauss_newton.met()) && options.rescue_iterations > 0) {
      levenberg_marquardt(options.rescue_iterations);
      report.iterations += gauss_newton.run(search, search, x, options.gauss_newton_iterations, 0);
    }
    // The polish at the script's step and exact resolution: they move the residuals by about
    // 1e-6 m per km, which a few steps remove, with the search's Jacobian where that will do
    // (it differs by as little) and else the final path's own.
    finish = options.finish_unmet || gauss_newton.met() != Met::no;  // (near: finished)
    if (finish &&
        (search_generate.step_m != final_step || search_generate.resolve_step_scale != 1.0)) {
      report.iterations += gauss_newton.run(final, search, x, 3, 0);
      if (unmet(gauss_newton.met())) report.iterations += gauss_newton.run(final, final, x, 6, 3);
    }
    report.path_evaluations = search.evaluations() + counting.evaluations();
  }
  report.script = final.with(x.data());
  report.residuals = final.blocks_at(x);  // (the polish's last path, if it ended at x)
  for (std::size_t j = 0; j < n; ++j) {
    const FreeRange& range = final.range(j);
    const double start = free_value(script.commands[final.command(j)], range.key);
    const double slack = 1e-9 * std::max(1.0, std::abs(range.max - range.min));
    report.values.push_back({final.command(j), range, start, x[j],
                             x[j] <= range.min + slack || x[j] >= range.max - slack});
  }
  report.solved = std::all_of(report.residuals.begin(), report.residuals.end(),
                              [](const ConstraintResidual& r) { return r.met(); });
  report.worst = worst_constraint(report.residuals);
  if (!report.solved && n > 0 && finish) report.directions = directions_at(final, x);
  report.path_evaluations += final.evaluations();
  return report;
}

Script solved_script(const Script& script, const GenerateOptions& options) {
  if (!script.has_constraints() || script.free_count() == 0) return script;
  SolveOptions solve;
  solve.generate = options;
  // As pathc's design solves: on samples no coarser than kResolveStepMax_m (the same values at
  // every step the path is then sampled at).
  solve.generate.step_m = std::min(path_step_m(script, options), kResolveStepMax_m);
  SolveReport report = solve_path(script, solve);
  if (!report.solved) {
    const auto worst =
        std::find_if(report.residuals.begin(), report.residuals.end(),
                     [&](const ConstraintResidual& r) { return r.name == report.worst; });
    throw InputError(worst == report.residuals.end() ? SourceLocation{} : worst->where,
                     fmt::format("{}: its free values cannot meet its constraints ({}{}); expected "
                                 "constraints they can meet (pathc reports the solve and writes "
                                 "the path it gets to, which the tools take as it is: "
                                 "pathc FILE | pathcheck -)",
                                 script.name, report.worst,
                                 worst == report.residuals.end() ? "" : ", " + worst->text()));
  }
  return std::move(report.script);
}

std::string format_solve_report(const SolveReport& r) {
  std::string out;
  if (!r.values.empty()) {
    out += fmt::format("solve: {} free value{}, {} equation{}, {} iteration{}, {} paths: {}\n",
                       r.values.size(), r.values.size() == 1 ? "" : "s", r.equations,
                       r.equations == 1 ? "" : "s", r.iterations, r.iterations == 1 ? "" : "s",
                       r.path_evaluations, r.solved ? "SOLVED" : "NOT SOLVED");
  } else {
    out += fmt::format("constraints: {}\n", r.solved ? "all met" : "NOT met");
  }
  for (const FreeSolution& v : r.values) {
    const Command& c = r.script.commands[v.command];
    out += fmt::format("  command {} {} ({}): {} = {:.9g} (free in [{:g}, {:g}], from {:.6g}){}\n",
                       v.command, command_name(c.kind), v.range.where.str(), v.range.key, v.value,
                       v.range.min, v.range.max, v.start, v.at_bound ? " AT BOUND" : "");
  }
  for (const ConstraintResidual& c : r.residuals) {
    out += fmt::format("  {} ({}), l = {:.3f} m: {}\n", c.name, c.where.str(), c.l_m, c.text());
  }
  if (!r.solved) out += fmt::format("  furthest off: {}\n", r.worst);
  if (!r.solved && r.directions >= 0 && r.directions < r.equations) {
    const std::string moved = r.directions == 0
                                  ? "do not move the residuals there at all"
                                  : fmt::format(
                                        "move the residuals in only {} independent direction{} "
                                        "there",
                                        r.directions, r.directions == 1 ? "" : "s");
    out += fmt::format(
        "  the free values {}, for {} equations: where the solve stopped, the constraints ask "
        "for more than these values can give (start them elsewhere, free others, or move a "
        "gate)\n",
        moved, r.equations);
  }
  return out;
}

}  // namespace qpath
