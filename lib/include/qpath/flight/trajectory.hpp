#pragma once
// Beyond the paper: the path as a function of time, for the stacks that fly it. The path flown
// with a speed profile (or a constant speed) is sampled at a fixed rate: position, velocity,
// acceleration and jerk in NED (eq 3, 5, 8 with the progression l(t)), and the differential
// flatness feed-forward that the NDI controller inverts (eq 12-14): the specific thrust
// t = a - g + c_d v sets the body z axis (z_B = -t/|t|, a_z < 0) and delta_T = |t| / |a_z|,
// the yaw mode sets body x, and the attitude's rate gives the body rates.

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "qpath/feasibility/speed_profile.hpp"
#include "qpath/path/path.hpp"
#include "qpath/sim/yaw.hpp"
#include "qpath/vehicle.hpp"

namespace qpath {

//! The sample rates time_parameterize takes [Hz].
inline constexpr double kMinTrajectoryRateHz = 1e-3, kMaxTrajectoryRateHz = 1e6;

//! Options of time_parameterize.
struct TrajectoryOptions {
  double rate_hz = 100.0;  //!< samples per second, in [kMin.., kMaxTrajectoryRateHz] [Hz]
  //! Yaw: zero yaw rate from body x along the start's direction, or body x kept along the path.
  sim::YawMode yaw = sim::YawMode::kZeroRate;
};

//! The trajectory at one instant.
struct TrajectorySample {
  double t_s = 0.0;
  double l_m = 0.0;                                          //!< arclength reached [m]
  double l_dot_mps = 0.0;                                    //!< path speed [m/s]
  double l_ddot_mps2 = 0.0;                                  //!< its rate [m/s^2]
  double l_dddot_mps3 = 0.0;                                 //!< and jerk [m/s^3]
  Eigen::Vector3d r_N = Eigen::Vector3d::Zero();             //!< position [m]
  Eigen::Vector3d v_N = Eigen::Vector3d::Zero();             //!< velocity [m/s]
  Eigen::Vector3d a_N = Eigen::Vector3d::Zero();             //!< acceleration [m/s^2]
  Eigen::Vector3d j_N = Eigen::Vector3d::Zero();             //!< jerk [m/s^3]
  Eigen::Quaterniond q_NB = Eigen::Quaterniond::Identity();  //!< attitude, B -> N (FRD body)
  double yaw_rad = 0.0;                                      //!< heading of body x (ZYX yaw) [rad]
  double delta_T = 0.0;                                      //!< normalized thrust [-]
  double delta_T_dot_1ps = 0.0;                              //!< its rate [1/s]
  Eigen::Vector3d omega_B_radps = Eigen::Vector3d::Zero();   //!< body rates p, q, r [rad/s]
  //! Yaw align only, not written to the outputs: whether the heading is bridged here
  //! (heading_bridge.hpp), and body x's heading less align's own (P T's) there: NaN where align
  //! is undefined (|P T| below kAlignMinAcross), 0 where it is not bridged [rad].
  bool align_bridged = false;
  double align_error_rad = 0.0;
};

//! The path flown with the profile from l = 0 (t = 0) to the path's end (the profile over the
//! path, profile_over_path), sampled at options.rate_hz (and at the end). The progression runs at
//! constant acceleration between the profile's points (v^2 linear in l); a planned profile's
//! acceleration and jerk are its own, an unplanned one's jerk is the central difference of the
//! acceleration over a sample. Throws InputError where the profile stops before the end (zero speed
//! between its ends), would take over 1e7 samples, or the rate is outside [kMinTrajectoryRateHz,
//! kMaxTrajectoryRateHz].
std::vector<TrajectorySample> time_parameterize(const Path& path, const Vehicle& vehicle,
                                                const SpeedProfile& profile,
                                                const TrajectoryOptions& options = {});

//! A report's note where yaw align's heading is bridged (near the thrust axis, or turning faster
//! than the yaw rate limit there): for how long, between which times, and how far body x is off
//! align's heading at most; empty where nothing is bridged. Lines end in '\n'.
std::string format_align_note(const std::vector<TrajectorySample>& trajectory);

//! A row of a planned profile against the motion from the row before (its speed, acceleration
//! and jerk, switching to the row's jerk once), as time_parameterize flies it.
struct PlanMismatch {
  std::size_t row = 0;             //!< index of the row (from 0; 1 is the first after l = 0)
  double l_m = 0.0;                //!< its arclength [m]
  double reached_speed_mps = 0.0;  //!< the motion's speed there (NaN: it stops before) [m/s]
  double row_speed_mps = 0.0;      //!< the row's [m/s]
};

//! How far the motion may miss a planned row's speed: 1 mm/s, or 0.1 % above 1 m/s [m/s]
//! (pathcheck's own plans at jerk <= 100 m/s^3 keep within 5e-6 m/s).
inline double plan_speed_tolerance_mps(double speed_mps) {
  return 1e-3 * std::max(1.0, speed_mps);
}

//! The row of a planned profile whose speed the motion from the row before misses most, beyond
//! plan_speed_tolerance_mps (the first where it stops short); nothing where every row follows
//! or the profile is unplanned.
std::optional<PlanMismatch> planned_profile_mismatch(const SpeedProfile& profile);

//! What a user should know where planned_profile_mismatch finds a row (the check of the rows
//! and the motion flown differ there), as one sentence; empty where it finds none.
std::string plan_mismatch_note(const SpeedProfile& profile);

//! The time the profile takes from its first point to its last, as time_parameterize flies it
//! [s]. Throws InputError where it stops before the end.
double profile_duration_s(const SpeedProfile& profile);

//! The profile over the whole path, from l = 0 to the path's end, as it is flown: its rows
//! within the path; where it starts after 0 or ends before the path's end, its end speed held
//! there with no acceleration or jerk (a check reads the end rows' own acceleration and jerk
//! there; a profile at rest at such an end stops there); where it runs past either end, a row
//! at the path's end with its state there. Ends within a sample step (or 1e-6 of the length) of
//! the path's are moved onto them. The profile itself where it runs from 0 to the length.
SpeedProfile profile_over_path(const SpeedProfile& profile, const Path& path);

//! The time the profile takes over the path (profile_over_path): time_parameterize's duration
//! [s]. Throws InputError where it stops before the end.
double flight_time_s(const SpeedProfile& profile, const Path& path);

//! The times at which time_parameterize's progression reaches each of the arclengths l_m
//! (increasing, within the profile), from 0 at the profile's first point [s]: the planned
//! profile's own motion (speed, acceleration, jerk) inside each interval, as flown. Throws
//! InputError where the profile stops before the end.
std::vector<double> profile_times_at(const SpeedProfile& profile, const std::vector<double>& l_m);

//! A profile of one constant speed over the whole path [m/s]. Throws InputError unless the speed
//! is in [0, kMaxSpeedMps] (NaN or a negative speed would be a profile that never moves).
SpeedProfile constant_speed_profile(const Path& path, double speed_mps);

}  // namespace qpath
