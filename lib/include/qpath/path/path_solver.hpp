#pragma once
// Solving a path: the free values of a script (`{free: [MIN, MAX]}`) chosen so that its
// constraints hold (closure, gates in order, end pose; path_constraints.hpp). A bounded
// nonlinear least-squares problem solved with Ceres (Levenberg-Marquardt) over the exact path
// generator: the residuals are those of the generated path, their derivatives forward
// differences of it (with the commands before a changed value remembered, not solved again, and
// the Newton of each command after it started where the base path's ended), at
// a coarser step during the search and polished at the script's step. Ceres's
// Levenberg-Marquardt starts, Gauss-Newton with the smallest steps finishes.

#include <string>
#include <vector>

#include "qpath/path/path_constraints.hpp"
#include "qpath/path/path_generator.hpp"
#include "qpath/path/script.hpp"

namespace qpath {

//! Options of solve_path.
struct SolveOptions {
  GenerateOptions generate;  //!< the step and sample limit of the path the result must hold on
  //! Sample spacing while searching; 0: the final step. The residuals change by about 1e-6 m
  //! per km from it (RK4, 4th order), which the polish at the final step removes [m].
  double search_step_m = 0.1;
  //! Steps of the integrations that resolve the commands while searching, relative to the
  //! exact ones (GenerateOptions::resolve_step_scale): RK4's error, about 1e-12 rad per radian
  //! at 1, grows as the 4th power, and the polish at 1 removes it.
  double search_resolve_step_scale = 5.0;
  //! Levenberg-Marquardt iterations (Ceres, bounded): the global part of the search, its
  //! damped first steps. Few: under bounds each costs several Jacobians (Ceres's projected
  //! line search), and Gauss-Newton with Broyden's update does the rest for a path or two a step.
  int max_iterations = 2;
  //! Then Gauss-Newton iterations with held bounds and Broyden's secant Jacobian: the local
  //! part (LM under bounds crawls once a value nears its bound).
  int gauss_newton_iterations = 30;
  //! Where Gauss-Newton stops with the constraints not met: Levenberg-Marquardt iterations from
  //! there, then Gauss-Newton again (0: none).
  int rescue_iterations = 50;
  //! Where the search ends far from meeting the constraints (some more than a thousand
  //! tolerances off): polish it at the final step all the same and report the rank of its
  //! Jacobian there (false: return the search's end as it is, for a caller that then goes on
  //! another way; the polish and the rank cost paths at the final step, which a search that far
  //! from a solution does not need). A search that ends nearer is finished either way.
  bool finish_unmet = true;
  //! Threads for the Jacobian's probes (one path per free value, independent): 0 means every
  //! core. The result does not depend on it.
  unsigned threads = 0;
};

//! The solution of one free value.
struct FreeSolution {
  std::size_t command = 0;  //!< index in the script
  FreeRange range;
  double start = 0.0;     //!< the value the solve started from
  double value = 0.0;     //!< the solution
  bool at_bound = false;  //!< the solution is MIN or MAX (within 1e-9 of the range)
};

//! What solve_path found.
struct SolveReport {
  Script script;  //!< the script with the solved values (free ranges kept)
  std::vector<FreeSolution> values;
  std::vector<ConstraintResidual> residuals;  //!< on the path of `script`, at the final step
  int equations = 0;                          //!< independent equations the constraints stand for
  bool solved = false;                        //!< every constraint is met
  //! When not solved: in how many independent directions the free values move the residuals
  //! there (the rank of their Jacobian); fewer than `equations` says the constraints ask for
  //! more than these free values can give, wherever they are. -1: not computed (solved, or a
  //! search left far off with SolveOptions::finish_unmet false).
  int directions = -1;
  std::string worst;         //!< the constraint furthest off (relative to its tolerance)
  int iterations = 0;        //!< solver iterations
  int path_evaluations = 0;  //!< paths generated
  std::string brief_report;  //!< Ceres's
};

//! Solves the script's free values for its constraints. With no free values the constraints
//! are only evaluated. Throws InputError, at the constraint past the count, when the
//! constraints stand for more equations than there are free values (those already met whatever
//! the free values, e.g. the height of a level lap, do not count).
SolveReport solve_path(const Script& script, const SolveOptions& options = {});

//! The script whose path pathc compiles, and pathcheck and pathsim check and fly: its free
//! values solved for its constraints (solve_path with these generate options, at no coarser a
//! step than kResolveStepMax_m); the script
//! itself without free values (its gates or end are then only checked, by pathc). Throws
//! InputError, naming the constraint furthest off, when the free values cannot meet them.
Script solved_script(const Script& script, const GenerateOptions& options = {});

//! The report as text: each free value's solution (and which hit a bound), each constraint's
//! residual, and whether all are met.
std::string format_solve_report(const SolveReport& report);

}  // namespace qpath
