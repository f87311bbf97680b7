#include "qpath/path_design.hpp"

#include <algorithm>
#include <cmath>

namespace qpath {

namespace {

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

}  // namespace

DesignResult design_path(const Script& script, const SolveOptions& solve,
                         const std::optional<FitTarget>& fit) {
  DesignResult result;
  result.script = script;
  if (script.has_constraints()) {
    result.solve = solve_path(script, solve);
    result.script = result.solve->script;
  }
  if (!fit) return result;
  FitOptions options = fit->options;
  options.step_m = solve.generate.step_m;
  options.max_samples = solve.generate.max_samples;
  // The fit moves where the turns end, so the free values are solved again, and the fit redone
  // on the re-solved path, until the free values stop moving (two or three rounds).
  constexpr int kMaxRounds = 5;
  for (result.rounds = 1; result.rounds <= kMaxRounds; ++result.rounds) {
    result.fit = fit_curvature(result.script, fit->vehicle, options);
    result.script = result.fit->script;
    if (!result.solve || script.free_count() == 0) break;
    result.solve = solve_path(result.script, solve);
    const double change = free_value_change(result.script, result.solve->script);
    result.script = result.solve->script;
    if (change < 1e-9) break;
  }
  result.rounds = std::min(result.rounds, kMaxRounds);
  return result;
}

}  // namespace qpath
