#include "qpath/sim/rate_loop.hpp"

#include <algorithm>
#include <cmath>

namespace qpath::sim {

RateLoop::RateLoop(const Vehicle& vehicle, double yaw_rate_max_radps)
    : kp_(2.0 * vehicle.rate_loop_zeta * vehicle.rate_loop_omega_radps),
      ki_(vehicle.rate_loop_omega_radps * vehicle.rate_loop_omega_radps),
      tilt_rate_max_(vehicle.body_rate_max_radps),
      yaw_rate_max_(yaw_rate_max_radps) {}

Eigen::Vector3d RateLoop::limit(const Eigen::Vector3d& omega_cmd_B) const {
  Eigen::Vector3d out = omega_cmd_B;
  const double tilt = std::sqrt(out.x() * out.x() + out.y() * out.y());
  if (tilt > tilt_rate_max_) {
    out.x() *= tilt_rate_max_ / tilt;
    out.y() *= tilt_rate_max_ / tilt;
  }
  out.z() = std::clamp(out.z(), -yaw_rate_max_, yaw_rate_max_);
  return out;
}

bool RateLoop::limited(const Eigen::Vector3d& omega_cmd_B) const {
  return omega_cmd_B.x() * omega_cmd_B.x() + omega_cmd_B.y() * omega_cmd_B.y() >
             tilt_rate_max_ * tilt_rate_max_ ||
         std::abs(omega_cmd_B.z()) > yaw_rate_max_;
}

}  // namespace qpath::sim
