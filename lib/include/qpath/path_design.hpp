#pragma once
// From a script to the script pathc compiles: its free values solved for its constraints
// (path_solver.hpp) and, given a vehicle and a speed, its curvature limits fitted
// (curvature_fit.hpp) with the free values solved again, alternately, until both hold together.

#include <optional>

#include "qpath/curvature_fit.hpp"
#include "qpath/path_solver.hpp"
#include "qpath/script.hpp"
#include "qpath/vehicle.hpp"

namespace qpath {

//! A fit to do: the vehicle and the fit's options (target speed, margin).
struct FitTarget {
  Vehicle vehicle;
  FitOptions options;
};

//! What design_path did.
struct DesignResult {
  Script script;                     //!< to compile: solved and fitted
  std::optional<SolveReport> solve;  //!< when the script has constraints (the last solve)
  std::optional<FitReport> fit;      //!< when a fit was asked for (the last fit)
  int rounds = 0;                    //!< fit-and-solve rounds
  //! The constraints are met (if any) and the fit keeps its margin (if asked for).
  bool ok() const { return (!solve || solve->solved) && (!fit || fit->feasible); }
};

//! Solves and fits the script. Throws InputError for an ill-posed set of constraints.
DesignResult design_path(const Script& script, const SolveOptions& solve,
                         const std::optional<FitTarget>& fit = std::nullopt);

}  // namespace qpath
