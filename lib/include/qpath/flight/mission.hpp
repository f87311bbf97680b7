#pragma once
// Beyond the paper: a designed path as a waypoint mission, for autopilots that fly waypoints
// (PX4 and ArduPilot missions through QGroundControl). The waypoints are path samples chosen so
// that the straight legs between them stay within a chord tolerance of the path and no longer
// than a spacing; each leg gets the speed that flies it in the profile's time.

#include <vector>

#include <Eigen/Core>

#include "qpath/feasibility/speed_profile.hpp"
#include "qpath/path/path.hpp"

namespace qpath {

//! Acceptance radius of each waypoint [m]; a leg shorter than it is reached before it is flown.
inline constexpr double kMissionAcceptanceRadius_m = 1.0;

//! Options of mission_waypoints.
struct MissionOptions {
  double spacing_m = 10.0;         //!< longest leg, > 0 [m]
  double chord_tolerance_m = 0.1;  //!< largest distance of the path from a leg, > 0 [m]
};

//! One waypoint, and the leg that ends at it.
struct Waypoint {
  Eigen::Vector3d r_N = Eigen::Vector3d::Zero();  //!< NED position [m]
  double l_m = 0.0;                               //!< arclength of the path there [m]
  //! Speed of the leg that ends here: its length over the time the trajectory takes for it (a
  //! planned profile's own motion, else v^2 linear between the profile's points; 0 for the
  //! first waypoint) [m/s].
  double leg_speed_mps = 0.0;
};

//! The waypoints along the path: its start, then each time the farthest sample that keeps the
//! leg within options (every sample between within chord_tolerance_m of the leg and the path
//! running along it, the leg at most spacing_m), and its end. Where the last leg would be
//! shorter than the acceptance radius (the end just past a full leg), the last two share their
//! way, at the sample halfway along it, where both legs hold.
std::vector<Waypoint> mission_waypoints(const Path& path, const SpeedProfile& profile,
                                        const MissionOptions& options = {});

}  // namespace qpath
