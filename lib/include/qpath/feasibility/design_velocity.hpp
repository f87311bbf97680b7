#pragma once
// The paper's "derive" mode: the maximum design velocity of a path for a vehicle, for
// the whole path and for each command, with the limit that binds, at constant speed. With drag,
// feasibility need not be monotone in speed (a vertical loop: flyable slowly and fast, but not in
// between where the thrust would fall below its minimum), so the result is the set of feasible
// speeds as intervals. Each interval end is a root of "smallest margin over the samples at speed
// V = required margin", bracketed by a scan over speed and solved with Ceres (one bounded
// parameter per interval end, residual with its exact derivative from margins_at_speed).

#include <optional>
#include <string>
#include <vector>

#include "qpath/feasibility/feasibility.hpp"
#include "qpath/path/path.hpp"
#include "qpath/vehicle.hpp"

namespace qpath {

//! Options of design_velocity.
struct DesignVelocityOptions {
  double margin = 0.0;          //!< required relative margin on every limit, [0, kMaxMargin] [-]
  double speed_max_mps = 40.0;  //!< upper end of the speeds searched [m/s]
  //! Speed step of the bracketing scan [m/s]; infeasible (or feasible) bands narrower than this
  //! may be missed.
  double scan_step_mps = 0.25;
  //! Spacing of the samples used in the bracketing scan [m] (the solve uses every sample).
  double scan_spacing_m = 0.25;
  int max_iterations = 50;  //!< Ceres iteration limit [-]
};

//! What ends a feasible speed interval: the limit reached there and where.
struct SpeedBound {
  double speed_mps = 0.0;  //!< [m/s]
  WorstPlace place;        //!< the sample and limit that bind (margin = required margin)
};

//! One interval [lo, hi] of feasible constant speeds.
struct SpeedInterval {
  double lo_mps = 0.0;                 //!< [m/s]
  double hi_mps = 0.0;                 //!< [m/s]
  std::optional<SpeedBound> lo_bound;  //!< unset: starts at hover (0 m/s)
  std::optional<SpeedBound> hi_bound;  //!< unset: reaches speed_max_mps, the search's end
};

//! Feasible speeds of one command (its own samples only).
struct CommandVelocity {
  int command = 0;
  std::string name;
  std::vector<SpeedInterval> intervals;  //!< sorted, disjoint
  //! Largest feasible speed, the top of the last interval (0 if none) [m/s].
  double v_max_mps = 0.0;
};

//! Solver statistics of a run, as in ceres::Solver::Summary.
struct SolverReport {
  int problems = 0;          //!< number of ceres::Solve calls
  int parameters = 0;        //!< parameter blocks solved (interval ends)
  int iterations = 0;        //!< total iterations
  bool usable = true;        //!< every summary IsSolutionUsable()
  int fallbacks = 0;         //!< ends where Ceres did not reach the root and bisection did
  std::string brief_report;  //!< the BriefReport() of every Solve, one per line
};

//! Result of design_velocity.
struct DesignVelocityReport {
  std::vector<SpeedInterval> intervals;  //!< feasible speeds of the whole path
  double v_max_mps = 0.0;                //!< largest feasible speed of the whole path [m/s]
  std::vector<CommandVelocity> commands;
  double margin = 0.0;
  double speed_max_mps = 0.0;
  double scan_step_mps = 0.0;  //!< the bracketing scan's step: narrower bands can be missed [m/s]
  SolverReport solver;
};

//! Feasible constant speeds of a path (the paper's derive mode; eq 5, 8, 12-15).
DesignVelocityReport design_velocity(const Path& path, const Vehicle& vehicle,
                                     const DesignVelocityOptions& options = {});

//! "[0, 9.85] u [12.1, 14] m/s" style text of intervals, or "none".
std::string format_intervals(const std::vector<SpeedInterval>& intervals);

//! A human-readable report (whole path and per command, binding limits), lines end in '\n'.
std::string format_design_velocity(const DesignVelocityReport& report, const Path& path);

}  // namespace qpath
