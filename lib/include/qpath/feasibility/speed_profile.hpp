#pragma once
// Beyond the paper: the largest speed along the path, as a function of arclength, that keeps
// every limit (with a margin) and changes with a bounded tangential acceleration, so that the
// profile is flyable: a time-optimal path parameterization (TOPP) along the fixed path by a
// forward and a backward pass. The pointwise limit at each sample is the top of the lowest
// feasible constant-speed interval there (eq 5, 8, 12-15); the passes bound l_ddot by
// accel_max_mps2 and, in closed form, by the maximum thrust with the acceleration included.
// With jerk_max_mps3 the profile is also third order (bounded jerk, jerk_limit.hpp): the limits
// are first eroded by the distance the averaging window spans, the passes run under them, and
// the motion is averaged in time; a profile from hover then starts moving, with its planned
// acceleration and jerk, which pathsim's reference follows. Without it, where the acceleration
// switches, l_dddot is large (pathsim's reference model, eq 18, smooths the schedule).

#include <optional>
#include <string>
#include <vector>

#include "qpath/feasibility/feasibility.hpp"
#include "qpath/path/path.hpp"
#include "qpath/vehicle.hpp"

namespace qpath {

//! The ranges of SpeedProfileOptions (validate_speed_profile_options; pathcheck's flags take the
//! same): acceleration limit [m/s^2], jerk limit [m/s^3], speed cap [m/s] (up to kMaxSpeedMps).
inline constexpr double kMinProfileAccelMps2 = 1e-6, kMaxProfileAccelMps2 = 1e3;
inline constexpr double kMinJerkMps3 = 1e-3, kMaxJerkMps3 = 1e6;
inline constexpr double kMinSpeedCapMps = 1e-3;
//! Longest averaging window 2 accel_max / jerk_max of a jerk-limited profile [s]: the plan
//! averages over laps of the path as far as the window reaches (1.2 s for the race track at
//! 100 s; 15 s and 390 MB at 4000 s, and 2e6 s does not end), and a window of minutes already
//! flattens any course to its slowest speed. So jerk_max >= accel_max / 50 s.
inline constexpr double kMaxJerkWindowS = 100.0;

//! Options of speed_profile.
struct SpeedProfileOptions {
  //! Tangential acceleration limit |l_ddot|, in [kMinProfileAccelMps2, kMaxProfileAccelMps2]
  //! [m/s^2].
  double accel_max_mps2 = 2.0;
  double margin = 0.0;  //!< required relative margin on every limit, [0, kMaxMargin] [-]
  //! Cap on the speed, in [kMinSpeedCapMps, kMaxSpeedMps] [m/s].
  double speed_max_mps = 40.0;
  //! Speed at l = 0 (e.g. 0 to start from hover), in [0, kMaxSpeedMps], met exactly or an
  //! InputError; unset: free (periodic for closed paths).
  std::optional<double> start_speed_mps;
  //! Speed at the end, in [0, kMaxSpeedMps], met exactly or an InputError; unset: free
  //! (periodic for closed paths).
  std::optional<double> end_speed_mps;
  double scan_step_mps = 0.25;  //!< step of the pointwise search before bisection, > 0 [m/s]
  //! Jerk limit |l_dddot| in [kMinJerkMps3, kMaxJerkMps3], its window 2 accel_max / jerk_max at
  //! most kMaxJerkWindowS [m/s^3]; unset: none (the acceleration switches at once).
  std::optional<double> jerk_max_mps3;
};

//! Throws InputError (naming the option, its range and the value) unless every option is finite
//! and within its range above; speed_profile calls it first.
void validate_speed_profile_options(const SpeedProfileOptions& options);

//! A speed schedule: speed as a function of arclength at its points; a planned motion
//! (jerk-limited) also gives its acceleration and jerk there. An unplanned profile is flown
//! (checked, timed, sampled in time) with v^2 linear in l between its points: constant
//! acceleration, flown_speed_at and interval_accel_mps2.
struct SpeedProfile {
  std::vector<double> l_m;         //!< increasing [m]
  std::vector<double> speed_mps;   //!< >= 0 [m/s]
  std::vector<double> accel_mps2;  //!< l_ddot at l_m, or empty [m/s^2]
  //! l_dddot leaving each l_m (at the last, arriving there), or empty [m/s^3]
  std::vector<double> jerk_mps3;
  //! The speed column at l (linear interpolation, clamped to the ends) [m/s]: a planned
  //! profile's commanded speed (pathsim's schedule); an unplanned profile is flown, and
  //! commanded, at flown_speed_at.
  double speed_at(double l_m) const;
  //! Speed of the motion flown at l: v^2 linear in l between the points (constant acceleration
  //! interval_accel_mps2), the points' own speeds at them, clamped to the ends [m/s].
  double flown_speed_at(double l_m) const;
  //! The constant acceleration from point i to point i + 1 of that motion,
  //! (v1^2 - v0^2) / (2 (l1 - l0)) [m/s^2].
  double interval_accel_mps2(std::size_t i) const;
  //! Whether the profile plans acceleration and jerk (accel_mps2, jerk_mps3 given).
  bool planned() const { return !accel_mps2.empty() && accel_mps2.size() == l_m.size(); }
  //! Planned acceleration and jerk at l (linear interpolation; 0 when not planned, and beyond
  //! the ends, where the speed holds: the motion a trajectory flies there, profile_over_path).
  double accel_at(double l_m) const;
  double jerk_at(double l_m) const;
  //! Whether l lies beyond the first or last point by more than 1e-6 of the span (at least
  //! 1e-6 m: the rounding of a profile's ends, written to 10 digits, stays inside).
  bool beyond_ends(double l_m) const;
};

//! What a user should know when the profile's arclengths are not the path's: it leaves part of
//! the path uncovered (it starts after l = 0 or ends before the path's end by more than a sample
//! step), where its end speeds hold (speed_at clamps), or it runs past the path's end by more
//! than 1 % of the path, which is not used; empty when it spans the path.
std::string profile_coverage_note(const SpeedProfile& profile, const Path& path);

//! The result of speed_profile: the profile and the pointwise limits it stays under.
struct SpeedProfileResult {
  SpeedProfile profile;                 //!< at every path sample
  std::vector<double> limit_speed_mps;  //!< pointwise constant-speed limit per sample [m/s]
  std::vector<Limit> limit;             //!< which limit sets it (kThrustMax if only the cap)
  double lap_time_s = 0.0;              //!< time to fly the profile [s] (inf if it stops)
  double constant_speed_time_s = 0.0;   //!< at its largest constant speed (inf if none) [s]
  double min_speed_mps = 0.0;           //!< [m/s]
  //! A jerk-limited profile's check, of the motion it plans (its own acceleration and jerk) at
  //! the margin asked for; unset without a jerk limit (whose switches the check would see as
  //! jumps). Not feasible: lowering its speeds and accelerations near the places short of the
  //! margin did not make it feasible, and the profile is the one with the best worst margin.
  std::optional<CheckReport> check;
  int repair_rounds = 0;  //!< rounds of that lowering the profile took (0: none needed) [-]
};

//! Maximum speed vs arclength under the vehicle limits and an acceleration limit. Throws
//! InputError for options out of their ranges (validate_speed_profile_options) and when a given
//! start or end speed cannot be met (beyond the limits there, or kept lower by braking for the
//! path nearby).
SpeedProfileResult speed_profile(const Path& path, const Vehicle& vehicle,
                                 const SpeedProfileOptions& options = {});

//! The motion along a path flown with a profile, at each sample. A planned profile is flown
//! with its own speed, acceleration and jerk (speed_at, accel_at, jerk_at: its columns at its
//! points), as the trajectory and pathsim follow it. An unplanned one: l_dot = flown_speed_at(l)
//! (v^2 linear between its points), l_ddot = v dv/dl and l_dddot = v d(l_ddot)/dl (central
//! differences on the path's grid: the jerk of its acceleration's steps over a sample).
std::vector<Progression> progression_along(const Path& path, const SpeedProfile& profile);

}  // namespace qpath
