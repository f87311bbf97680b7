#pragma once
// A sampled, arclength-parameterized path: the path state x(l) = [r, q_NF, k1, k2, k1', k2']
// (paper, section 2.4) plus k1'', k2'', on a uniform grid in l.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "qpath/large_buffer.hpp"
#include "qpath/source_location.hpp"

namespace qpath {

//! The path state at one arclength.
struct PathSample {
  double l_m = 0.0;                                          //!< arclength [m]
  Eigen::Vector3d r_N = Eigen::Vector3d::Zero();             //!< position in N (NED) [m]
  Eigen::Quaterniond q_NF = Eigen::Quaterniond::Identity();  //!< frame F -> N, unit
  double k1 = 0.0, k2 = 0.0;                                 //!< curvature along N1, N2 [1/m]
  double dk1 = 0.0, dk2 = 0.0;                               //!< dk/dl [1/m^2]
  double ddk1 = 0.0, ddk2 = 0.0;                             //!< d2k/dl2 [1/m^3]
  int command = 0;  //!< index (from 0) of the script command this sample lies in

  Eigen::Vector3d T() const { return q_NF * Eigen::Vector3d::UnitX(); }   //!< tangent, eq 1
  Eigen::Vector3d N1() const { return q_NF * Eigen::Vector3d::UnitY(); }  //!< first normal
  Eigen::Vector3d N2() const { return q_NF * Eigen::Vector3d::UnitZ(); }  //!< second normal
  //! |k| = sqrt(k1^2 + k2^2) [1/m]
  double curvature() const;
};

//! A path's samples, in huge pages where they are large (large_buffer.hpp).
using PathSamples = std::vector<PathSample, LargeBufferAllocator<PathSample>>;

//! The stretch of the path made by one script command.
struct CommandSpan {
  std::string name;          //!< "straight", "turn", ...
  double l_start_m = 0.0;    //!< [m]
  double l_end_m = 0.0;      //!< [m]
  double kmax_1pm = 0.0;     //!< curvature limit the command used (0 for straights) [1/m]
  double omega_n_1pm = 0.0;  //!< filter natural frequency the command used [1/m]
  SourceLocation where;      //!< the command in the script (empty for a path read from CSV)
  //! What a turn or climb turns by: the area of its desired curvature (0 for others) [rad]
  double turn_rad = 0.0;
};

//! The coarsest sample spacing at which a check, a fit or a solve resolves a path: the default
//! step. Requirements and gate passages vary on the curvature filter's scale (1/omega_n), so
//! coarser samples can miss a limit broken, or a gate missed, between them [m].
inline constexpr double kResolveStepMax_m = 0.01;

//! A path sampled every step_m from l = 0 to its length; the last sample sits exactly at the end.
struct Path {
  std::string name;
  bool closed = false;
  double step_m = 0.01;
  PathSamples samples;
  std::vector<CommandSpan> commands;

  double length_m() const { return samples.empty() ? 0.0 : samples.back().l_m; }
  //! The path state at arclength l in [0, length], from the nearest sample by a Taylor
  //! expansion in l (position to third order, curvature to second).
  PathSample at(double l_m) const;
};

//! Heading of a direction in N: from north, clockwise seen from above, in [-180, 180] [deg].
double heading_deg(const Eigen::Vector3d& T_N);
//! Climb of a direction in N: above the horizontal, up positive [deg].
double climb_deg(const Eigen::Vector3d& T_N);

//! The angle between two directions, accurate at any size (atan2 of |a x b| and a . b) [rad].
double angle_between_rad(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

//! How far the end pose is from the start pose.
struct ClosureError {
  double position_m = 0.0;     //!< |r(L) - r(0)| [m]
  double direction_rad = 0.0;  //!< angle between T(L) and T(0) [rad]
};

//! Closure error of a path (meaningful for closed paths).
ClosureError closure_error(const Path& path);
//! Closure error between a path's first and last samples.
ClosureError closure_error(const PathSample& first, const PathSample& last);

//! Whether ends that far apart meet as a closed path's do (a path read from CSV is closed where
//! they do): the position to 1e-9 m per m (and 1e-9 m), the direction to 1e-6 rad, each widened
//! by what RK4 at a coarse step may leave, (step k_max)^4 per m and per rad of turning.
bool ends_meet(const ClosureError& closure, double length_m, double step_m,
               double max_curvature_1pm);
//! The same for a path's own ends, step and largest curvature.
bool ends_meet(const Path& path);

}  // namespace qpath
