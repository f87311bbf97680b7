#include "qpath/sim/plant.hpp"

#include <algorithm>
#include <cmath>

namespace qpath::sim {

Plant::Plant(const Vehicle& vehicle)
    : a_z_(vehicle.a_z_mps2),
      c_d_(vehicle.c_d_1ps),
      g_(vehicle.gravity_mps2),
      delta_min_(vehicle.delta_T_min),
      delta_max_(vehicle.delta_T_max),
      tau_(vehicle.motor_time_constant_s),
      rpm_max_(vehicle.rpm_max) {}

double Plant::clamp_thrust(double delta_T) const {
  return std::clamp(delta_T, delta_min_, delta_max_);
}

Eigen::Vector3d Plant::acceleration(const PlantState& x, const Eigen::Vector3d& wind_N) const {
  const Eigen::Vector3d thrust_N = x.q_NB * Eigen::Vector3d(0.0, 0.0, x.delta_T * a_z_);
  return thrust_N - c_d_ * (x.v_N - wind_N) + Eigen::Vector3d(0.0, 0.0, g_);
}

PlantDerivative Plant::derivative(const PlantState& x, const PlantInput& u) const {
  PlantDerivative d;
  d.r_dot = x.v_N;
  d.v_dot = acceleration(x, u.wind_N);
  const Eigen::Quaterniond w(0.0, x.omega_B.x(), x.omega_B.y(), x.omega_B.z());
  d.q_dot = 0.5 * (x.q_NB * w).coeffs();
  d.omega_dot = u.omega_dot_B;
  d.delta_T_dot = (clamp_thrust(u.delta_T_cmd) - x.delta_T) / tau_;
  return d;
}

PlantState Plant::add(const PlantState& x, const PlantDerivative& dx, double h, bool normalize) {
  PlantState y;
  y.r_N = x.r_N + h * dx.r_dot;
  y.v_N = x.v_N + h * dx.v_dot;
  y.q_NB.coeffs() = x.q_NB.coeffs() + h * dx.q_dot;
  if (normalize) y.q_NB.normalize();
  y.omega_B = x.omega_B + h * dx.omega_dot;
  y.delta_T = x.delta_T + h * dx.delta_T_dot;
  return y;
}

double Plant::rpm(double delta_T) const {
  return rpm_max_ * std::sqrt(std::max(delta_T, 0.0));
}

PlantState Plant::hover(const Eigen::Vector3d& r_N, double heading_rad) const {
  PlantState x;
  x.r_N = r_N;
  x.q_NB = Eigen::Quaterniond(Eigen::AngleAxisd(heading_rad, Eigen::Vector3d::UnitZ()));
  x.delta_T = clamp_thrust(g_ / std::abs(a_z_));
  return x;
}

}  // namespace qpath::sim
