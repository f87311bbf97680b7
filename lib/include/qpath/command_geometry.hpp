#pragma once
// What each script command becomes: the desired-curvature segments that make its geometry exact
// once the curvature filter (eq 11) is taken into account (share/doc/path-generation.md, "Exact
// geometry"). A turn turns its direction by its angle, a climb reaches its climb angle and a helix
// settles on the cylinder and cone it asks for, whatever omega_n, ramps, kmax and neighbours.

#include <optional>
#include <vector>

#include "qpath/frame_integration.hpp"
#include "qpath/script.hpp"

namespace qpath {

//! A command resolved into desired-curvature segments.
struct ResolvedCommand {
  std::vector<Segment> segments;
  double kmax_1pm = 0.0;     //!< held curvature (a helix: its settled curvature) [1/m]
  double omega_n_1pm = 0.0;  //!< the filter's natural frequency on this command [1/m]
  double turn_rad = 0.0;     //!< a turn's or climb's angle in its plane (its area) [rad]
  //! For the first command of a script with start.settled: the filter state to start in.
  std::optional<CurvatureState> settled_state;
  double length_m() const;  //!< [m]
};

//! Where a command starts.
struct CommandStart {
  FrameState state;             //!< frame and filter state at the command's start
  double omega_before_1pm = 1;  //!< the filter's frequency up to here [1/m]
  double l_m = 0.0;             //!< arclength of the start, for messages [m]
  bool settled_start = false;   //!< first command of a script with start.settled
};

//! The settings of one command after applying the script's defaults.
struct CommandSettings {
  double kmax_1pm, omega_n_1pm, ramp_m;
};
CommandSettings settings_for(const Command& command, const Defaults& defaults);

//! Resolves a command so that its geometry holds exactly once the filter has settled (closed
//! form where the transient it inherits lies in its plane, Newton on the frame otherwise).
//! Throws InputError at the command for geometry that cannot be built.
ResolvedCommand resolve_command(const Command& command, const Defaults& defaults,
                                const CommandStart& start);

}  // namespace qpath
