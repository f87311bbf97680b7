#pragma once
// The trajectory in time as CSV (pathcheck --trajectory FILE.csv): one row per sample, NED and
// SI units in the column names, for PX4/ROS bridges, gnuplot and pandas.

#include <array>
#include <string>
#include <vector>

#include "qpath/flight/trajectory.hpp"
#include "qpath/io/output_file.hpp"

namespace qpath {

//! Number of columns of a trajectory CSV.
inline constexpr std::size_t kTrajectoryColumnCount = 25;

//! The column names in order: t_s, l_m, l_dot_mps, x_m, y_m, z_m, vx_mps, vy_mps, vz_mps,
//! ax_mps2, ay_mps2, az_mps2, jx_mps3, jy_mps3, jz_mps3, yaw_deg, qw, qx, qy, qz (B -> N, FRD
//! body), delta_T, delta_T_dot_1ps, p_radps, q_radps, r_radps.
const std::array<const char*, kTrajectoryColumnCount>& trajectory_columns();

//! One sample's values in column order (the yaw in degrees).
std::array<double, kTrajectoryColumnCount> trajectory_row(const TrajectorySample& sample);

//! The header row (trajectory_columns, without the line end).
std::string trajectory_csv_header();

//! Writes the header and one row per sample, numbers in their shortest exact form.
void write_trajectory_csv(const std::vector<TrajectorySample>& samples, OutputFile& out);

}  // namespace qpath
