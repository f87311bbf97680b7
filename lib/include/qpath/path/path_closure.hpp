#pragma once
// Keeping a closed path closed when something else changed it (e.g. the curvature fit, which
// changes turn radii and so where each turn ends): the straights' lengths, and if need be the
// turns' kmax and omega_n, are changed as little as possible so that the path ends where it
// starts again. The directions need nothing: every command turns by exactly its angle.

#include <string>
#include <vector>

#include "qpath/path/path_generator.hpp"
#include "qpath/path/script.hpp"

namespace qpath {

//! One value close_path changed.
struct ClosureChange {
  int command = 0;   //!< index in the script, from 0
  std::string what;  //!< e.g. "command 0 straight: length_m"
  double before = 0.0, after = 0.0;
  int round = 0;  //!< which of several closures in a row made it (chain_closures), from 0
};

//! What close_path changed.
struct ClosureAdjustment {
  double error_before_m = 0.0;       //!< |r(L) - r(0)| before [m]
  double error_after_m = 0.0;        //!< and after [m]
  double direction_after_rad = 0.0;  //!< angle between the end and start directions after [rad]
  bool closed = false;               //!< error_after_m within the tolerance
  std::vector<ClosureChange> changes;
};

//! "command 0 straight: length_m 30 -> 29.87".
std::string format_closure_change(const ClosureChange& change);

//! Two closures one after the other (with something else, e.g. a fit, changing the script in
//! between) as one: the first's error before and the second's after, and the first's changes,
//! then the second's with the next round number.
ClosureAdjustment chain_closures(const ClosureAdjustment& first, const ClosureAdjustment& second);

//! The position closure tolerance of a path of the given length: 1e-9 m per km (and at least
//! 1e-10 m) [m].
double closure_tolerance_m(double length_m);

//! Closes the script's path again: Gauss-Newton on the end position, with the smallest weighted
//! relative changes (pseudo-inverse) of every straight's length, of kmax of the kmax_commands
//! and of omega_n of the omega_commands (100 and 30 times costlier than a straight's length;
//! a value the script gives is in neither list), the Jacobian by finite
//! differences of the generated path (each probe generated from the command it changes on).
//! Straights stay at least 1 % of their length; kmax and omega_n only come down (the fit, which
//! asks for this, set them to the largest that keep its margin). Begins from `path`, the script's
//! path as generate_path(script, options) gives it with its checkpoints recorded in
//! `checkpoints`, and leaves there the script's path as it ends and its checkpoints (the steps'
//! paths reuse two buffers: fresh memory is slow to touch). options.checkpoints is not used.
ClosureAdjustment close_path(Script& script, const std::vector<int>& kmax_commands,
                             const std::vector<int>& omega_commands, const GenerateOptions& options,
                             Path& path, PathCheckpoints& checkpoints);

}  // namespace qpath
