#pragma once
// The paper's "fit" mode: for a target speed and a vehicle, each turn's curvature
// limit kmax (and its filter frequency omega_n where the script leaves it free) is set to the
// largest value for which every limit holds with a margin along the path flown at that speed
// (eq 5, 8, 11, 12-15). Turns and climbs are fitted; straights and helices (whose curvature is
// their geometry) are not.
//
// The rule, lexicographic: kmax first, as large as possible with omega_n at its floor (a slower
// filter never needs more jerk); then omega_n as large as possible at that kmax. Each value is
// the root of "smallest margin over the command's samples (and those of the straights after it,
// which carry its exit transient) = required margin", bracketed and then solved by Ceres (one
// bounded parameter, residual by a secant over the path regenerated from the command's
// checkpoint, the whole path's samples there). Commands are fitted one after another, and the
// whole pass is repeated while the fitted path still falls short (the transients couple
// neighbours). Where a command's exit transient runs into the next fitted command and leaves it
// no kmax at all, the command is fitted again leaving that one room; where that does not help,
// both keep the values they had (share/doc/solving-and-fitting.md, "Two fitted commands that
// meet").
// Where no kmax in range keeps the margin (feasibility need not be monotone in kmax: the
// descending side of a slow loop needs more curvature, not less), the script's values stay and
// the report says so. A closed path that closed before the fit is closed again afterwards by the
// smallest changes of its straights (and, at 1e-5 or so, of the fitted values; path_closure.hpp).

#include <optional>
#include <string>
#include <vector>

#include "qpath/feasibility/design_velocity.hpp"
#include "qpath/feasibility/feasibility.hpp"
#include "qpath/path/path_closure.hpp"
#include "qpath/path/script.hpp"
#include "qpath/vehicle.hpp"

namespace qpath {

//! Options of fit_curvature.
struct FitOptions {
  double speed_mps = 0.0;        //!< target speed, > 0 [m/s]
  double margin = 0.0;           //!< required relative margin on every limit, [0, kMaxMargin] [-]
  double kmax_min_1pm = 1e-3;    //!< smallest curvature limit considered (radius 1 km) [1/m]
  double kmax_max_1pm = 1.0;     //!< largest curvature limit considered (radius 1 m) [1/m]
  double omega_n_min_1pm = 0.5;  //!< floor of a fitted omega_n [1/m]
  double omega_n_max_1pm = 5.0;  //!< ceiling of a fitted omega_n [1/m]
  std::optional<double> step_m;  //!< sample spacing; unset: the script's step_m [m]
  //! Refuse paths with more samples than this, as pathc --max-samples.
  std::size_t max_samples = GenerateOptions{}.max_samples;
  //! Fit only the commands from this one on; those before keep their values (pathc -i's
  //! `fit last`) [-].
  int first_command = 0;
  int max_passes = 3;       //!< passes over the commands [-]
  int max_iterations = 50;  //!< Ceres iterations per solve [-]
};

//! The fit of one command.
struct CommandFit {
  int command = 0;
  std::string name;               //!< "turn", "straight", ...
  SourceLocation where;           //!< in the script
  bool kmax_fitted = false;       //!< kmax was fitted
  bool omega_fitted = false;      //!< omega_n was fitted (the script left it free)
  double kmax_before_1pm = 0.0;   //!< as the script had it (0 for straights) [1/m]
  double kmax_1pm = 0.0;          //!< fitted (or unchanged) [1/m]
  double omega_before_1pm = 0.0;  //!< [1/m]
  double omega_n_1pm = 0.0;       //!< [1/m]
  //! Smallest margin over the command's samples in the fitted path, its limit and place.
  double worst_margin = INFINITY;
  Limit binding = Limit::kThrustMax;
  double binding_l_m = 0.0;  //!< [m]
  std::string note;          //!< e.g. "at the kmax ceiling", "infeasible even at kmax_min"
  //! The fitted command this one leaves room for (its exit transient runs into it), or -1.
  int room_for = -1;
};

//! Result of fit_curvature, as ceres::Solver::Summary: a value to inspect and print.
struct FitReport {
  double speed_mps = 0.0;
  double margin = 0.0;
  std::string vehicle;
  bool feasible = false;      //!< the fitted path, checked at speed_mps, keeps the margin
  double worst_margin = 0.0;  //!< smallest margin of the fitted path [-]
  int passes = 0;             //!< passes made over the commands
  std::vector<CommandFit> commands;
  //! Where the script's path ends, and where the fitted one does: the fit changes radii and
  //! omega_n, never a command's angle, so the directions agree and the positions do not.
  Eigen::Vector3d script_end_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d end_m = Eigen::Vector3d::Zero();
  double end_heading_deg = 0.0, end_climb_deg = 0.0;
  //! A closed script whose path closed is closed again after the fit (path_closure.hpp).
  bool closure_kept = false;
  ClosureAdjustment closure;
  Script script;        //!< the fitted script (write it with format_script)
  SolverReport solver;  //!< all Ceres solves of the fit
};

//! Fits curvature limits (and free omega_n) of a script for a target speed (the paper's fit mode).
//! Throws InputError for bad options (speed <= 0, bounds out of order).
FitReport fit_curvature(const Script& script, const Vehicle& vehicle, const FitOptions& options);

//! The per-command report of a fit (lines end in '\n').
std::string format_fit_report(const FitReport& report);

}  // namespace qpath
