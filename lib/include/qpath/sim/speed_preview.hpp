#pragma once
// Beyond the paper: a reference that looks ahead. Hedging (eq 19 and hedging.hpp) reacts to a
// limit once it binds, and can only slow the reference then. Over the top of a tight loop flown
// too fast that is too late: the thrust is at its minimum, gravity pulls the vehicle along the
// path, and what binds is the tilt rate, whose deficit is normal to the path. The speed must
// come down before the loop. The preview caps the commanded speed, at every arclength, by the
// path's flyable speed there: the jerk-limited maximum-speed profile of the vehicle's limits
// (speed_profile.hpp, the same as pathcheck --profile-out --jerk-max). Where the cap is lower,
// the reference follows the profile's planned motion (its speed, acceleration and jerk as
// feed-forward of eq 18), so it has slowed by the time it gets there; elsewhere it flies the
// command, hedged as before.

#include "qpath/feasibility/speed_profile.hpp"
#include "qpath/path/path.hpp"
#include "qpath/sim/speed_schedule.hpp"
#include "qpath/vehicle.hpp"

namespace qpath::sim {

//! How the preview's speed limit is planned (speed_profile's options).
struct PreviewConfig {
  double accel_max_mps2 = 2.0;  //!< tangential acceleration limit of the planned slowing [m/s^2]
  double jerk_max_mps3 = 4.0;   //!< its jerk limit [m/s^3]
  double margin = 0.0;          //!< relative margin kept on every limit, [0, kMaxMargin] [-]
};

//! The speed limit ahead: the jerk-limited maximum-speed profile of path under vehicle's
//! limits, no faster than speed_cap_mps (the fastest speed the flight commands), periodic on a
//! closed path (zero everywhere for a cap of 0). Throws InputError if the path cannot be flown
//! at any speed.
SpeedProfile preview_speed_limit(const Path& path, const Vehicle& vehicle,
                                 const PreviewConfig& config, double speed_cap_mps);

//! The command at arclength l capped by the limit: the command where it is the slower, else the
//! limit's planned motion (speed, acceleration and jerk) there.
SpeedCommand capped_command(const SpeedCommand& command, const SpeedProfile& limit, double l_m);

//! The fastest speed a schedule ever commands [m/s].
double fastest_commanded_speed(const SpeedSchedule& schedule);

}  // namespace qpath::sim
