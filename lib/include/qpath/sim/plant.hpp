#pragma once
// The simulated multirotor (paper, section 3): translational dynamics with wind-relative
// linear drag (eq 12, 15), attitude quaternion driven by the body rates, the body rates driven by
// the angular acceleration the inner rate loop asks for (the linearized rate dynamics), and the
// normalized thrust behind a first-order motor lag with saturation.
//
// Like Drake's plants, Plant holds parameters only: it evaluates derivatives of a given state for
// a given input; the simulator integrates them.

#include <algorithm>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "qpath/quaternion_arithmetic.hpp"
#include "qpath/vehicle.hpp"

namespace qpath::sim {

//! Continuous state of the vehicle.
struct PlantState {
  Eigen::Vector3d r_N = Eigen::Vector3d::Zero();             //!< position of R in N (NED) [m]
  Eigen::Vector3d v_N = Eigen::Vector3d::Zero();             //!< velocity relative to N, in N [m/s]
  Eigen::Quaterniond q_NB = Eigen::Quaterniond::Identity();  //!< attitude, B -> N, unit
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();         //!< body rates (p, q, r) [rad/s]
  double delta_T = 0.0;  //!< normalized thrust actually produced [-]
};

//! Time derivative of PlantState; q_dot is in Eigen's coeffs() order (x, y, z, w).
struct PlantDerivative {
  Eigen::Vector3d r_dot = Eigen::Vector3d::Zero();      //!< [m/s]
  Eigen::Vector3d v_dot = Eigen::Vector3d::Zero();      //!< [m/s^2]
  Eigen::Vector4d q_dot = Eigen::Vector4d::Zero();      //!< [1/s]
  Eigen::Vector3d omega_dot = Eigen::Vector3d::Zero();  //!< [rad/s^2]
  double delta_T_dot = 0.0;                             //!< [1/s]
};

//! Inputs of the plant at one instant.
struct PlantInput {
  Eigen::Vector3d omega_dot_B = Eigen::Vector3d::Zero();  //!< from the rate loop [rad/s^2]
  double delta_T_cmd = 0.0;  //!< thrust command into the motor lag; clamped to the limits [-]
  Eigen::Vector3d wind_N = Eigen::Vector3d::Zero();  //!< air velocity relative to N, in N [m/s]
};

class Plant {
 public:
  //! Takes a_z, c_d, g, the thrust limits, the motor time constant and rpm_max from vehicle.
  explicit Plant(const Vehicle& vehicle);

  //! Inertial acceleration, eq 12 with drag eq 15: R_NB (0,0,delta_T a_z) - c_d (v - w) + g.
  Eigen::Vector3d acceleration(const PlantState& x, const Eigen::Vector3d& wind_N) const;
  //! All state derivatives: eq 12/15, q_dot = 1/2 q o (0, omega), omega_dot = input, and
  //! delta_T_dot = (clamp(cmd) - delta_T) / tau (first-order motor lag with saturation).
  PlantDerivative derivative(const PlantState& x, const PlantInput& u) const;
  //! The same where acceleration(x, u.wind_N) is known already (a_N).
  PlantDerivative derivative(const PlantState& x, const PlantInput& u,
                             const Eigen::Vector3d& a_N) const;
  //! x + h dx; the quaternion is renormalized if normalize (RK4: at the end of the step only).
  static PlantState add(const PlantState& x, const PlantDerivative& dx, double h,
                        bool normalize = true);
  //! Rotor speed shown for a thrust: rpm_max sqrt(delta_T) [rpm].
  double rpm(double delta_T) const;
  //! Hovering at r_N with body x along heading_rad (from north) and delta_T = g / |a_z|.
  PlantState hover(const Eigen::Vector3d& r_N, double heading_rad) const;
  //! delta_T clamped to [delta_T_min, delta_T_max].
  double clamp_thrust(double delta_T) const;

 private:
  double a_z_, c_d_, g_, delta_min_, delta_max_, tau_, rpm_max_;
};

// Evaluated at every RK4 stage: inline, so that the states stay in registers.

//! The body's z axis in N, along which the thrust acts: the third column of R(q_NB) (the same
//! polynomial as q_NB * e_z, in a third of its operations).
inline Eigen::Vector3d body_z_N(const Eigen::Quaterniond& q_NB) {
  const double x = q_NB.x(), y = q_NB.y(), z = q_NB.z(), w = q_NB.w();
  return {2.0 * (w * y + x * z), 2.0 * (y * z - w * x), 1.0 - 2.0 * (x * x + y * y)};
}

inline double Plant::clamp_thrust(double delta_T) const {
  return std::clamp(delta_T, delta_min_, delta_max_);
}

inline Eigen::Vector3d Plant::acceleration(const PlantState& x,
                                           const Eigen::Vector3d& wind_N) const {
  const Eigen::Vector3d thrust_N = (x.delta_T * a_z_) * body_z_N(x.q_NB);
  return thrust_N - c_d_ * (x.v_N - wind_N) + Eigen::Vector3d(0.0, 0.0, g_);
}

//! q o (0, w) for a pure quaternion (0, w), in coeffs() order. Built by Eigen, the (w_z, 0) half
//! of (0, w) went through the stack and stalled the load that read it back.
inline Eigen::Vector4d times_pure(const Eigen::Quaterniond& q, const Eigen::Vector3d& w) {
  return quaternion_product(q, w.x(), w.y(), w.z(), 0.0);
}

inline PlantDerivative Plant::derivative(const PlantState& x, const PlantInput& u) const {
  return derivative(x, u, acceleration(x, u.wind_N));
}

inline PlantDerivative Plant::derivative(const PlantState& x, const PlantInput& u,
                                         const Eigen::Vector3d& a_N) const {
  PlantDerivative d;
  d.r_dot = x.v_N;
  d.v_dot = a_N;
  d.q_dot = 0.5 * times_pure(x.q_NB, x.omega_B);  // dq/dt = 1/2 q o (0, omega)
  d.omega_dot = u.omega_dot_B;
  d.delta_T_dot = (clamp_thrust(u.delta_T_cmd) - x.delta_T) / tau_;
  return d;
}

inline PlantState Plant::add(const PlantState& x, const PlantDerivative& dx, double h,
                             bool normalize) {
  PlantState y;
  y.r_N = x.r_N + h * dx.r_dot;
  y.v_N = x.v_N + h * dx.v_dot;
  y.q_NB.coeffs() = x.q_NB.coeffs() + h * dx.q_dot;
  if (normalize) y.q_NB.normalize();
  y.omega_B = x.omega_B + h * dx.omega_dot;
  y.delta_T = x.delta_T + h * dx.delta_T_dot;
  return y;
}

}  // namespace qpath::sim
