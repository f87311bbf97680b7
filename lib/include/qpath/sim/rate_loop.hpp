#pragma once
// The inner body-rate loop (paper, section 3.5): a PI error controller on the input-output
// linearized rate dynamics omega_dot = u, so the closed loop is s^2 + 2 zeta w s + w^2 with
// w = 40 rad/s by default. The commanded rates are limited first (tilt rate sqrt(p^2 + q^2) to
// the vehicle's body-rate limit, yaw rate separately).

#include <Eigen/Core>

#include "qpath/vehicle.hpp"

namespace qpath::sim {

//! Integrator state of the PI loop.
struct RateLoopState {
  Eigen::Vector3d integral = Eigen::Vector3d::Zero();  //!< integral of the rate error [rad]
};

class RateLoop {
 public:
  //! Gains from vehicle.rate_loop_omega_radps and rate_loop_zeta; tilt-rate limit from
  //! vehicle.body_rate_max_radps; yaw_rate_max_radps limits |r|.
  RateLoop(const Vehicle& vehicle, double yaw_rate_max_radps);

  //! The command after the limits: (p, q) scaled to |(p, q)| <= body_rate_max, |r| <= yaw limit.
  Eigen::Vector3d limit(const Eigen::Vector3d& omega_cmd_B) const;
  //! Whether limit() changed the command.
  bool limited(const Eigen::Vector3d& omega_cmd_B) const;
  //! PI law u = Kp (omega_cmd - omega) + Ki integral [rad/s^2] (section 3.5).
  Eigen::Vector3d angular_acceleration(const RateLoopState& x, const Eigen::Vector3d& omega_cmd_B,
                                       const Eigen::Vector3d& omega_B) const;
  //! d/dt integral = omega_cmd - omega.
  static RateLoopState derivative(const Eigen::Vector3d& omega_cmd_B,
                                  const Eigen::Vector3d& omega_B);
  //! x + h dx.
  static RateLoopState add(const RateLoopState& x, const RateLoopState& dx, double h);

  //! Proportional gain 2 zeta w [1/s].
  double kp_1ps() const { return kp_; }
  //! Integral gain w^2 [1/s^2].
  double ki_1ps2() const { return ki_; }

 private:
  double kp_, ki_, tilt_rate_max_, yaw_rate_max_;
};

// Evaluated at every RK4 stage: inline, so that the states stay in registers.

inline Eigen::Vector3d RateLoop::angular_acceleration(const RateLoopState& x,
                                                      const Eigen::Vector3d& omega_cmd_B,
                                                      const Eigen::Vector3d& omega_B) const {
  return kp_ * (omega_cmd_B - omega_B) + ki_ * x.integral;
}

inline RateLoopState RateLoop::derivative(const Eigen::Vector3d& omega_cmd_B,
                                          const Eigen::Vector3d& omega_B) {
  return {omega_cmd_B - omega_B};
}

inline RateLoopState RateLoop::add(const RateLoopState& x, const RateLoopState& dx, double h) {
  return {x.integral + h * dx.integral};
}

}  // namespace qpath::sim
