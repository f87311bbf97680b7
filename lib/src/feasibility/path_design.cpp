#include "qpath/feasibility/path_design.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "qpath/feasibility/streamed_check.hpp"

namespace qpath {

namespace {

// The fit and the solve have settled when no free value moves by more than this (relative)
// from one round to the next.
constexpr double kSettledChange = 1e-9;
// Rounds of fit and solve at most (one or two suffice: the fit hardly depends on the free values).
constexpr int kMaxRounds = 4;
// With free values the fit aims this much (absolute) above the required margin: the solve after
// it moves the commands' ends by fractions of a step along the sample grid, and the sampled
// largest tilt rate, at a kink of the desired curvature, with them (by up to about 0.35 %).
constexpr double kDesignSlack = 5e-3;

// Largest relative change of a free value between two versions of a script.
double free_value_change(const Script& a, const Script& b) {
  double change = 0.0;
  for (std::size_t i = 0; i < a.commands.size(); ++i) {
    for (const FreeRange& f : a.commands[i].free) {
      const double x = free_value(a.commands[i], f.key), y = free_value(b.commands[i], f.key);
      change = std::max(change, std::abs(x - y) / std::max(std::abs(x), 1e-12));
    }
  }
  return change;
}

// The script as written, with the free values of `solved` (a version of it).
Script with_free_values_of(const Script& script, const Script& solved) {
  Script out = script;
  for (std::size_t i = 0; i < out.commands.size(); ++i) {
    for (const FreeRange& f : out.commands[i].free) {
      set_free_value(out.commands[i], f.key, free_value(solved.commands[i], f.key));
    }
  }
  return out;
}

// The continuation from the script's curvature settings to the fitted ones: its first step
// (a share of the way), and the smallest it halves a failed step to.
constexpr double kContinuationFirstStep = 1.0, kContinuationLeastStep = 1.0 / 64.0;

// The fitted script with its fitted commands' curvature settings a share s of the way from the
// script's own (s = 0) to the fitted ones (s = 1): the turn radius 1/kmax and omega_n linear in s.
Script curvature_between(const FitReport& fit, double s) {
  if (s >= 1.0) return fit.script;
  Script out = fit.script;
  for (const CommandFit& f : fit.commands) {
    if (!f.kmax_fitted) continue;
    CommandOverrides& o = out.commands[static_cast<std::size_t>(f.command)].overrides;
    o.kmax_1pm = 1.0 / ((1.0 - s) / f.kmax_before_1pm + s / f.kmax_1pm);
    if (f.omega_fitted) o.omega_n_1pm = (1.0 - s) * f.omega_before_1pm + s * f.omega_n_1pm;
  }
  return out;
}

// What a continuation did: its solves and the paths they generated.
struct Continuation {
  std::optional<SolveReport> solved;  // of the fitted script, where it got there
  int steps = 0, paths = 0;
};

// The fitted script solved by continuation, for where its solve from the free values of `start`
// failed (turn radii fitted from 15 m to 3.6 m leave the gates far from where the starts put
// them): solved first at the script's own curvature settings, then at settings closer to the
// fitted ones, each solve from the last one that converged; a step that fails is halved, one
// that converges is followed by one half as long again.
Continuation solve_by_continuation(const FitReport& fit, const Script& start,
                                   const SolveOptions& solve) {
  Continuation c;
  Script values = start;
  double at = 0.0;    // the share solved so far (none yet)
  double step = 0.0;  // the next step's length
  bool first = true;
  while (step >= kContinuationLeastStep || first) {
    const double s = first ? 0.0 : std::min(1.0, at + step);
    SolveReport r;
    bool ok = false;
    try {
      r = solve_path(with_free_values_of(curvature_between(fit, s), values), solve);
      ok = r.solved;
    } catch (const InputError&) {
      // (settings on the way can make the solve ill-posed: a step then fails)
    }
    ++c.steps;
    c.paths += r.path_evaluations;
    if (first && !ok) return c;  // not even the script's own settings
    if (ok) {
      values = r.script;
      if (s >= 1.0) {
        c.solved = std::move(r);
        return c;
      }
      step = first ? kContinuationFirstStep : 1.5 * step;
      at = s;
      first = false;
    } else {
      step *= 0.5;
    }
  }
  return c;
}

// The designed path checked at the fit's speed and margin (streamed: the path is not held).
DesignCheck check_design(const Script& script, const GenerateOptions& generate,
                         const FitTarget& fit) {
  constexpr std::size_t kChunk = 1024;  // samples held at a time (in memory used before)
  const CheckReport check = check_streamed(script, generate, fit.vehicle, fit.options.speed_mps,
                                           {fit.options.margin, false}, {}, kChunk)
                                .report;
  return {check.feasible, check.worst_margin};
}

}  // namespace

DesignResult design_path(const Script& script, const SolveOptions& asked,
                         const std::optional<FitTarget>& fit) {
  DesignResult result;
  result.script = script;
  // Coarser samples would miss a limit broken, or a gate missed, between them.
  SolveOptions solve = asked;
  result.path_step_m = path_step_m(script, asked.generate);
  result.design_step_m = std::min(result.path_step_m, kResolveStepMax_m);
  solve.generate.step_m = result.design_step_m;
  const bool free = script.has_constraints() && script.free_count() > 0;
  // Without a fit, or with nothing for the fit to move, one solve (or evaluation) is all.
  if (script.has_constraints() && (!fit || !free)) {
    result.solve = solve_path(script, solve);
    result.script = result.solve->script;
  }
  if (!fit) return result;
  FitOptions options = fit->options;
  options.step_m = solve.generate.step_m;
  options.max_samples = solve.generate.max_samples;
  result.fit_slack = free ? kDesignSlack : 0.0;
  options.margin += result.fit_slack;
  // The fit moves where the turns end, so the free values are solved after it, and the fit
  // redone on the solved path, until the solved path keeps the margin. The first fit is made on
  // the path of the free values' starts (the fit hardly depends on them). Every fit starts from
  // the script's own curvature settings (an omega_n the script leaves free stays free), with
  // the free values of the last solve.
  for (result.rounds = 1; result.rounds <= kMaxRounds; ++result.rounds) {
    result.fit = fit_curvature(with_free_values_of(script, result.script), fit->vehicle, options);
    result.fit->margin = fit->options.margin;  // as asked (the slack is reported apart)
    result.script = result.fit->script;
    if (!free) break;
    // The direct solve without the rescue first: where it stops short, continuation is the
    // faster way on (the rescue's damped steps from far away cost a second and more: the gate
    // course at 7 m/s, 1.9 s against 0.6 s), and the rescue comes last.
    SolveOptions direct = solve;
    direct.rescue_iterations = 0;
    // (Unless a solve that reports follows: the rescue's.)
    direct.finish_unmet = solve.finish_unmet && solve.rescue_iterations == 0;
    try {
      result.solve = solve_path(result.script, direct);
    } catch (const InputError& e) {
      // The fitted values can make the solve ill-posed (a slow filter that leaves the end
      // unsettled makes its direction one more equation): then the design fails, not the input.
      // (Whether the script itself is ill-posed: its own solve says so, and throws.)
      solve_path(with_free_values_of(script, result.script), solve);
      result.failure = fmt::format("the fitted script cannot be solved: {}", e.what());
      result.solve.reset();
      result.check.reset();  // (a round before checked another script)
      break;
    }
    result.continuation_steps = result.continuation_paths = 0;
    if (!result.solve->solved) {
      Continuation c = solve_by_continuation(*result.fit, result.script, solve);
      if (c.solved) {
        result.solve = std::move(c.solved);
        result.continuation_steps = c.steps;
        result.continuation_paths = c.paths;
      } else if (solve.rescue_iterations > 0) {
        result.solve = solve_path(result.script, solve);
      }
    }
    const double change = free_value_change(result.script, result.solve->script);
    result.script = result.solve->script;
    result.check = check_design(result.script, solve.generate, *fit);
    if (!result.solve->solved || result.check->feasible || change < kSettledChange) break;
  }
  result.rounds = std::min(result.rounds, kMaxRounds);
  if (!result.check) result.check = check_design(result.script, solve.generate, *fit);
  return result;
}

std::string format_design_report(const DesignResult& r) {
  std::string out;
  if (r.fit) out += format_fit_report(*r.fit);
  if (r.solve) out += format_solve_report(*r.solve);
  if (r.fit_slack > 0.0) {
    out += fmt::format(
        "  (the fit aimed {:.3g} % above the margin: the solve after it moves the "
        "turns' ends along the sample grid)\n",
        100.0 * r.fit_slack);
  }
  if (r.continuation_steps > 0) {
    out += fmt::format(
        "  (solved by continuation: from the script's own turn radii to the fitted ones in {} "
        "solves, {} paths in all; from the free values' starts the solve had not converged)\n",
        r.continuation_steps, r.continuation_paths);
  }
  if (r.rounds > 1) out += fmt::format("  (fit and solve alternated {} times)\n", r.rounds);
  if (!r.failure.empty()) out += fmt::format("  NOT DESIGNED: {}\n", r.failure);
  if ((r.fit || r.solve) && r.path_step_m > r.design_step_m) {
    out += fmt::format(
        "  (designed on samples every {:g} m, the path written every {:g} m: coarser samples "
        "would miss limits and gates between them)\n",
        r.design_step_m, r.path_step_m);
  }
  if (r.check && r.solve && !r.solve->values.empty()) {
    out +=
        fmt::format("designed path at {} m/s: {}worst margin {:.2f} %, {}\n", r.fit->speed_mps,
                    r.solve->solved ? "" : "its constraints NOT met (NOT SOLVED above); ",
                    100.0 * r.check->worst_margin, r.check->feasible ? "FEASIBLE" : "INFEASIBLE");
  }
  return out;
}

}  // namespace qpath
