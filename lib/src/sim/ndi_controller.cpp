#include "qpath/sim/ndi_controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace qpath::sim {

ErrorGains error_gains(const ErrorPoles& poles) {
  const double w = poles.omega_radps, z = poles.zeta, p = poles.real_radps;
  return {p * w * w, w * w + 2.0 * z * w * p, p + 2.0 * z * w};
}

ThrustModel::ThrustModel(const Vehicle& vehicle, double delta_T_initial, bool limit_rate)
    : min_(vehicle.delta_T_min),
      max_(vehicle.delta_T_max),
      rate_max_(vehicle.thrust_rate_max_1ps),
      tau_(vehicle.motor_time_constant_s),
      limit_rate_(limit_rate),
      delta_T_(std::clamp(delta_T_initial, vehicle.delta_T_min, vehicle.delta_T_max)),
      motor_delta_T_(delta_T_) {}

ThrustStep ThrustModel::step(double delta_T_dot_cmd_1ps, double dt_s) {
  ThrustStep s;
  s.delta_T_start = delta_T_;
  double rate = delta_T_dot_cmd_1ps;
  if (limit_rate_) rate = std::clamp(rate, -rate_max_, rate_max_);
  const double end = delta_T_ + rate * dt_s;
  if (end > max_ || end < min_) {
    s.delta_T_end = std::clamp(end, min_, max_);
    s.delta_T_dot_est_1ps = (s.delta_T_end - s.delta_T_start) / dt_s;
  } else {
    // Exactly the commanded rate when nothing limits it, so that the hedging is exactly zero.
    s.delta_T_end = end;
    s.delta_T_dot_est_1ps = rate;
  }
  s.saturated = s.delta_T_dot_est_1ps != delta_T_dot_cmd_1ps;
  delta_T_ = s.delta_T_end;
  // x' = (u0 + r t - x) / tau from x0: x(t) = u0 + r (t - tau) + (x0 - u0 + r tau) e^(-t/tau).
  const double u0 = s.delta_T_start, r = s.delta_T_dot_est_1ps;
  const double motor_end =
      u0 + r * (dt_s - tau_) + (motor_delta_T_ - u0 + r * tau_) * std::exp(-dt_s / tau_);
  s.delta_T_dot_motor_1ps = (motor_end - motor_delta_T_) / dt_s;
  motor_delta_T_ = motor_end;
  return s;
}

NdiController::NdiController(const Vehicle& vehicle, double delta_T_initial, bool limit_thrust_rate)
    : a_z_(vehicle.a_z_mps2),
      c_d_(vehicle.c_d_1ps),
      g_(vehicle.gravity_mps2),
      gains_(error_gains(vehicle.poles)),
      thrust_(vehicle, delta_T_initial, limit_thrust_rate) {}

// Flattened (ThrustModel::step inlined): out of line, its result went through the stack and the
// controller stalled reading it back.
[[gnu::flatten]] NdiOutput NdiController::step(const TrajectoryPoint& ref, const Measurement& m,
                                               double dt_s) {
  NdiOutput out;
  // eq 17: nu = nu_R + C2 e_ddot + C1 e_dot + C0 e with e = xi_R - xi.
  out.position_error_N = ref.r_N - m.r_N;
  out.nu_N = ref.j_N + gains_.c2 * (ref.a_N - m.a_N) + gains_.c1 * (ref.v_N - m.v_N) +
             gains_.c0 * out.position_error_N;
  // eq 16 with the controller's thrust and v_A = v - w_hat:
  // d/dt f = -c_d (R_NB (0,0,dT a_z) - c_d (v - w_hat) + g - w_hat').
  const double delta_T = thrust_.delta_T();
  const Eigen::Vector3d thrust_N = m.q_NB * Eigen::Vector3d(0.0, 0.0, delta_T * a_z_);
  const Eigen::Vector3d f_dot =
      -c_d_ * (thrust_N - c_d_ * (m.v_N - m.wind_N) + Eigen::Vector3d(0.0, 0.0, g_) - m.wind_dot_N);
  // eq 14: (p, q, dT_dot) = 1/(dT a_z) [0 -1 0; 1 0 0; 0 0 dT] R_BN (nu - f_dot).
  const Eigen::Vector3d w_B = m.q_NB.conjugate() * (out.nu_N - f_dot);
  out.p_cmd_radps = -w_B.y() / (delta_T * a_z_);
  out.q_cmd_radps = w_B.x() / (delta_T * a_z_);
  out.delta_T_dot_cmd_1ps = w_B.z() / a_z_;
  out.thrust = thrust_.step(out.delta_T_dot_cmd_1ps, dt_s);
  return out;
}

}  // namespace qpath::sim
