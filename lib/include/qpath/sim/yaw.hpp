#pragma once
// Yaw is a free degree of freedom (paper, section 3.4): either a zero yaw rate, or body x kept in
// the best alignment with the path velocity by a proportional law on the heading error measured
// about z_B.

#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace qpath::sim {

enum class YawMode { kZeroRate, kAlignWithPath };

//! Names for the command line and logs: "zero", "align".
std::string_view yaw_mode_name(YawMode mode);
//! The mode for a name, or nothing.
std::optional<YawMode> parse_yaw_mode(std::string_view name);

struct YawConfig {
  YawMode mode = YawMode::kZeroRate;
  double gain_1ps = 2.0;        //!< heading error -> yaw rate [1/s]
  double rate_max_radps = 1.5;  //!< limit on |r| [rad/s]
};

//! Yaw-rate command r [rad/s]: 0, or gain * atan2(d_B.y, d_B.x) with d_B the path direction in B
//! (zero while the direction is within ~6 deg of z_B, where heading is undefined).
double yaw_rate_command(const YawConfig& config, const Eigen::Quaterniond& q_NB,
                        const Eigen::Vector3d& direction_N);

}  // namespace qpath::sim
