#pragma once
// What each script command becomes: the desired-curvature segments that make its geometry exact
// once the curvature filter (eq 11) is taken into account (share/doc/path-generation.md, "Exact
// geometry"). A turn turns its direction by its angle, a climb reaches its climb angle and a helix
// settles on the cylinder and cone it asks for, whatever omega_n, ramps, kmax and neighbours.

#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "qpath/path/frame_integration.hpp"
#include "qpath/path/script.hpp"

namespace qpath {

//! Where a turn's or climb's Newton ended (command_geometry.cpp, resolve_planar): the area's
//! correction to the angle and the exit kick it found, and the secant Jacobian there. A search
//! that changes a value before the command starts the same command's Newton of a neighbouring
//! path here (CommandStart::hint).
struct ResolveHint {
  Eigen::Vector2d solution = Eigen::Vector2d::Zero();  //!< (area - angle [rad], kick [-])
  Eigen::Matrix2d jacobian = Eigen::Matrix2d::Zero();  //!< of the residual [rad per unit]
};

//! A command resolved into desired-curvature segments.
struct ResolvedCommand {
  std::vector<Segment> segments;
  double kmax_1pm = 0.0;     //!< held curvature (a helix: its settled curvature) [1/m]
  double omega_n_1pm = 0.0;  //!< the filter's natural frequency on this command [1/m]
  double turn_rad = 0.0;     //!< a turn's or climb's angle in its plane (its area) [rad]
  //! For the first command of a script with start.settled: the filter state to start in.
  std::optional<CurvatureState> settled_state;
  //! Where its Newton ended, if it needed one (a turn or climb after an out-of-plane transient).
  std::optional<ResolveHint> hint;
  double length_m() const;  //!< [m]
};

//! How a command starts where the script has start.settled (its first command only).
enum class SettledStart {
  no,  //!< not settled: the filter's state is the path's so far
  //! Settled and followed by other commands on an open path: the filter starts in the command's
  //! steady state, and the command still ends, once settled after it, at the start direction
  //! turned by its angle (the curvature its steady state carries past its end is taken off it).
  exact_end,
  //! Settled where the path ends on the command or is closed: the command's steady turn runs
  //! from the start and turns by its angle within the command (a settled circle or helix is one
  //! from its first sample to its last). On a closed path the curvature its steady state carries
  //! past its end is what the lap's last command leaves short at the path's end, so a lap
  //! closes.
  steady,
};

//! Where a command starts.
struct CommandStart {
  FrameState state;                               //!< frame and filter state at the command's start
  double omega_before_1pm = 1;                    //!< the filter's frequency up to here [1/m]
  double l_m = 0.0;                               //!< arclength of the start, for messages [m]
  SettledStart settled_start = SettledStart::no;  //!< the first command of a settled script
  bool ends_path = false;  //!< the command is the script's last: the path ends with it
  //! Steps of the frame integrations that resolve the command, relative to the exact ones
  //! (integrate_frame); > 1 only for a search that polishes at 1 afterwards.
  double step_scale = 1.0;
  //! Start a turn's or climb's Newton from a neighbouring path's (the same command's, with a
  //! slightly different start): fewer iterations, and a result that differs from the cold
  //! start's in its last bits, within the Newton's tolerance. Only for searches; null: cold.
  const ResolveHint* hint = nullptr;
  //! The longest the command may be, what the sample limit leaves of it [m]: a helix's length
  //! is known only from the direction it starts in, and one far longer is refused before it is
  //! integrated (a climb of 89.9999 deg into a helix of 720 deg, 3.6e7 m, took minutes).
  double max_length_m = std::numeric_limits<double>::infinity();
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

//! A memo of resolve_command by its exact inputs, for callers that generate many paths which
//! differ in a few commands (the path solver): a command whose inputs are bit for bit those of
//! an earlier call gets that call's result without solving again. Holds at most `capacity`
//! results (then starts over).
class ResolveCache {
 public:
  explicit ResolveCache(std::size_t capacity = 4096) : capacity_(capacity) {}
  //! resolve_command, or the result of an earlier call with the same inputs.
  ResolvedCommand resolve(const Command& command, const Defaults& defaults,
                          const CommandStart& start);
  std::size_t hits() const { return hits_; }
  std::size_t misses() const { return misses_; }

 private:
  std::unordered_map<std::string, ResolvedCommand> entries_;
  std::size_t capacity_;
  std::size_t hits_ = 0, misses_ = 0;
};

}  // namespace qpath
