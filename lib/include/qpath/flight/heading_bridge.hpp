#pragma once
// Beyond the paper: yaw align's heading where it is undefined. Align keeps body x along the path
// tangent projected across the thrust axis (x_B = P T / |P T|, P = I - z_B z_B^T); where the
// tangent is (nearly) along the thrust axis, |P T| -> 0 and the projection's direction, and its
// rate ~ 1 / |P T|, are undefined (on the vertical loop it turns by pi in one sample); near it
// the rate exceeds any yaw rate. There (|P T| short, or near the axis its rate beyond the yaw
// rate limit) the
// heading is bridged: a cubic in time from the heading and rate at the last sample before to the
// first after, widened until its rate stays within the limit, so yaw and its rate are
// continuous.

#include <vector>

namespace qpath {

//! Headings of a trajectory, as angles about z_B from a frame carried without yaw rate.
struct HeadingTrack {
  std::vector<double> t_s;         //!< sample times, increasing [s]
  std::vector<double> angle_rad;   //!< heading where defined (unwrapped on output) [rad]
  std::vector<double> rate_radps;  //!< its rate where defined [rad/s]
  std::vector<bool> defined;       //!< whether the projected tangent is long enough there
};

//! Where the tangent is closer to the thrust axis than this, |P T| < it, align is bridged [-]
//! (5.7 deg, where pathsim's yaw law stops steering too).
inline constexpr double kAlignMinAcross = 0.1;

//! Where |P T| < this, the tangent within 60 deg of the thrust axis, a heading rate beyond the
//! yaw rate limit is the singularity's (~ 1 / |P T|) and bridged too; further from the axis a
//! fast turn is the path's own (a tight circle), and align follows it exactly [-].
inline constexpr double kAlignNearAxis = 0.5;

//! Unwraps the defined headings (each within pi of the last defined one, across a gap too) and
//! fills every run of undefined samples with a cubic Hermite between its neighbours' headings and
//! rates (a run at either end: from or to that neighbour's heading at rest), widened onto defined
//! samples until |rate| <= max(rate_max_radps, the ends' rates) or it covers the track. Returns
//! which samples were bridged; a track with no defined sample is held at 0 with rate 0.
std::vector<bool> bridge_headings(HeadingTrack& track, double rate_max_radps);

}  // namespace qpath
