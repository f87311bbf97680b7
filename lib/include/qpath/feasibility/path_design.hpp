#pragma once
// From a script to the script pathc compiles: its free values solved for its constraints
// (path_solver.hpp) and, given a vehicle and a speed, its curvature limits fitted
// (curvature_fit.hpp). With free values the fit comes first (on the path of their starts, a
// little above the asked margin), then the solve; fit and solve alternate until the solved path
// keeps the margin (one round, usually). The path that results is checked at the fit's speed.

#include <optional>
#include <string>

#include "qpath/feasibility/curvature_fit.hpp"
#include "qpath/path/path_solver.hpp"
#include "qpath/path/script.hpp"
#include "qpath/vehicle.hpp"

namespace qpath {

//! A fit to do: the vehicle and the fit's options (target speed, margin).
struct FitTarget {
  Vehicle vehicle;
  FitOptions options;
};

//! The designed path checked at the fit's speed and margin (after the last solve).
struct DesignCheck {
  bool feasible = false;      //!< every limit keeps the margin everywhere
  double worst_margin = 0.0;  //!< smallest margin on the path [-]
};

//! What design_path did.
struct DesignResult {
  Script script;                     //!< to compile: solved and fitted
  std::optional<SolveReport> solve;  //!< when the script has constraints (the last solve)
  std::optional<FitReport> fit;      //!< when a fit was asked for (the last fit)
  std::optional<DesignCheck> check;  //!< when a fit was asked for: of the path of `script`
  int rounds = 0;                    //!< fit-and-solve rounds
  double path_step_m = 0.0;  //!< the sample spacing asked for (the options', or the script's) [m]
  //! The spacing the design ran at: path_step_m, or kResolveStepMax_m where that is coarser (the
  //! script then compiles at path_step_m to the same path, sampled further apart) [m]
  double design_step_m = 0.0;
  double fit_slack = 0.0;  //!< how far above the asked margin the fit aimed (free values) [-]
  //! Where the fitted script's solve from its free values failed and continuation solved it
  //! (the script's own curvature settings to the fitted ones, in steps) in the last round: its
  //! solves and the paths they generated in all; 0 where it was not needed or did not help.
  int continuation_steps = 0;
  int continuation_paths = 0;
  //! Why the design stopped short: the fitted values made the solve ill-posed (`script` is then
  //! the fitted one, its free values unsolved).
  std::string failure;
  //! The constraints are met (if any) and the designed path keeps the margin (if asked for).
  bool ok() const {
    return failure.empty() && (!solve || solve->solved) && (!check || check->feasible);
  }
};

//! Solves and fits the script, at the path's step or kResolveStepMax_m where that is coarser.
//! Throws InputError for an ill-posed set of constraints.
DesignResult design_path(const Script& script, const SolveOptions& solve,
                         const std::optional<FitTarget>& fit = std::nullopt);

//! The reports of a design: the fit's, the solve's, the rounds and the check of the designed
//! path (lines end in '\n').
std::string format_design_report(const DesignResult& result);

}  // namespace qpath
