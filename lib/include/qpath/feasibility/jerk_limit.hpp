#pragma once
// Beyond the paper: a speed profile made third-order (bounded jerk, as Ruckig and TOPP-RA with
// jerk limits plan) by averaging its motion in time. The profile's motion l(t), whose
// acceleration is piecewise constant (v^2 is linear between its points), is averaged over a
// moving window of tau seconds: the average's speed and acceleration are the window's means of
// the original's, so |l_ddot| stays within the original's bound a, and its jerk is the difference
// of two accelerations over tau, so |l_dddot| <= 2 a / tau. A profile that starts from hover
// starts with jerk a / tau and no acceleration, and so has a motion in time that a reference can
// follow from rest (speed_profile.hpp keeps it below the limits by eroding them first).

#include "qpath/feasibility/speed_profile.hpp"

namespace qpath {

//! The profile's motion averaged over window_s: speed, acceleration and jerk at the same l_m.
struct AveragedMotion {
  //! At the input's l_m, with accel_mps2 and jerk_mps3 filled in: the jerk leaving each point
  //! (where it switches there, the jerk after it) and at the last the jerk arriving there.
  SpeedProfile profile;
  double duration_s = 0.0;  //!< time from its first l_m to its last [s]
};

//! Averages the motion of `profile` (speeds > 0 except possibly at its ends) over a window of
//! window_s > 0 seconds. Beyond its ends the motion goes on at the end speed (at rest for 0);
//! with periodic (a closed path's lap profile, first speed = last) it repeats lap after lap.
//! Throws InputError where the profile stops inside (a zero speed between its ends).
AveragedMotion average_in_time(const SpeedProfile& profile, double window_s, bool periodic);

}  // namespace qpath
