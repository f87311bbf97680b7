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
