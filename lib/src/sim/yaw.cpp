#include "qpath/sim/yaw.hpp"

#include <algorithm>
#include <cmath>

namespace qpath::sim {

std::string_view yaw_mode_name(YawMode mode) {
  switch (mode) {
    case YawMode::kZeroRate:
      return "zero";
    case YawMode::kAlignWithPath:
      return "align";
  }
  return "?";
}

std::optional<YawMode> parse_yaw_mode(std::string_view name) {
  if (name == "zero") return YawMode::kZeroRate;
  if (name == "align") return YawMode::kAlignWithPath;
  return std::nullopt;
}

double yaw_rate_command(const YawConfig& config, const Eigen::Quaterniond& q_NB,
                        const Eigen::Vector3d& direction_N) {
  if (config.mode == YawMode::kZeroRate) return 0.0;
  const Eigen::Vector3d d_B = q_NB.conjugate() * direction_N;
  // Heading about z_B is undefined when the direction is (nearly) along z_B.
  if (std::hypot(d_B.x(), d_B.y()) < 0.1 * direction_N.norm() || direction_N.norm() == 0.0) {
    return 0.0;
  }
  const double error = std::atan2(d_B.y(), d_B.x());
  return std::clamp(config.gain_1ps * error, -config.rate_max_radps, config.rate_max_radps);
}

}  // namespace qpath::sim
