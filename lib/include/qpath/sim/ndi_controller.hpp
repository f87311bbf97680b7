#pragma once
// The nonlinear dynamic inversion trajectory controller (paper, section 3.1): the thrust is
// dynamically extended (its state is the commanded delta_T), the acceleration rate (eq 13) is
// inverted for the roll and pitch rates and the thrust rate (eq 14), the drag's rate is cancelled
// with the model of eq 16 (with v_A = v - w_hat, the wind estimator's air velocity, or v_A = v as
// in the paper without one), and a linear error feedback (eq 17) with gains from pole placement
// closes the loop.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "qpath/sim/reference_model.hpp"
#include "qpath/vehicle.hpp"

namespace qpath::sim {

//! Gains of eq 17 from (s + p_r)(s^2 + 2 zeta w s + w^2) = s^3 + c2 s^2 + c1 s + c0.
struct ErrorGains {
  double c0 = 0.0;  //!< p_r w^2 [1/s^3]
  double c1 = 0.0;  //!< w^2 + 2 zeta w p_r [1/s^2]
  double c2 = 0.0;  //!< p_r + 2 zeta w [1/s]
};

//! The gains that place the error dynamics at the given poles (eq 17).
ErrorGains error_gains(const ErrorPoles& poles);

//! What the controller measures (full state feedback; a is the true inertial acceleration, as an
//! accelerometer plus gravity would give it).
struct Measurement {
  Eigen::Vector3d r_N = Eigen::Vector3d::Zero();  //!< [m]
  Eigen::Vector3d v_N = Eigen::Vector3d::Zero();  //!< [m/s]
  Eigen::Vector3d a_N = Eigen::Vector3d::Zero();  //!< [m/s^2]
  Eigen::Quaterniond q_NB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d wind_N = Eigen::Vector3d::Zero();      //!< estimated air velocity [m/s]
  Eigen::Vector3d wind_dot_N = Eigen::Vector3d::Zero();  //!< its rate [m/s^2]
};

//! The dynamically extended thrust and its saturation: the state is the commanded delta_T,
//! integrated from the commanded rate and held within [delta_T_min, delta_T_max] (and, if set,
//! the rate within +-thrust_rate_max). Next to it, a model of the motors: the first-order lag of
//! the vehicle's motor time constant driven by the commanded thrust's ramp, solved exactly.
struct ThrustStep {
  double delta_T_start = 0.0;          //!< commanded thrust at the start of the step [-]
  double delta_T_end = 0.0;            //!< commanded thrust at the end of the step [-]
  double delta_T_dot_est_1ps = 0.0;    //!< what the thrust model delivers: (end - start) / dt [1/s]
  double delta_T_dot_motor_1ps = 0.0;  //!< what the modelled motors deliver over the step [1/s]
  bool saturated = false;              //!< the requested rate was cut
};

class ThrustModel {
 public:
  //! limit_rate: also limit |delta_T_dot| to vehicle.thrust_rate_max_1ps.
  ThrustModel(const Vehicle& vehicle, double delta_T_initial, bool limit_rate);
  //! Integrates delta_T_dot_cmd over dt within the limits and reports what was delivered.
  ThrustStep step(double delta_T_dot_cmd_1ps, double dt_s);
  //! The extension's state: the commanded thrust [-].
  double delta_T() const { return delta_T_; }
  //! The modelled motors' thrust (the commanded thrust behind the motor lag) [-].
  double motor_delta_T() const { return motor_delta_T_; }

 private:
  double min_, max_, rate_max_, tau_;
  bool limit_rate_;
  double delta_T_, motor_delta_T_;
};

//! One control step's output.
struct NdiOutput {
  Eigen::Vector3d nu_N = Eigen::Vector3d::Zero();              //!< pseudo-control (eq 17) [m/s^3]
  double p_cmd_radps = 0.0;                                    //!< eq 14 [rad/s]
  double q_cmd_radps = 0.0;                                    //!< eq 14 [rad/s]
  double delta_T_dot_cmd_1ps = 0.0;                            //!< eq 14 [1/s]
  ThrustStep thrust;                                           //!< the extension's step
  Eigen::Vector3d position_error_N = Eigen::Vector3d::Zero();  //!< e = r_R - r [m]
};

class NdiController {
 public:
  NdiController(const Vehicle& vehicle, double delta_T_initial, bool limit_thrust_rate);
  //! eq 17 (error feedback), eq 16 (drag rate, with the measurement's wind estimate), eq 14
  //! (inversion); then advances the thrust extension by dt.
  NdiOutput step(const TrajectoryPoint& reference, const Measurement& measured, double dt_s);
  //! The extension's commanded thrust [-].
  double delta_T() const { return thrust_.delta_T(); }
  //! The modelled motors' thrust [-].
  double motor_delta_T() const { return thrust_.motor_delta_T(); }
  //! The eq 17 gains in use.
  const ErrorGains& gains() const { return gains_; }

 private:
  double a_z_, c_d_, g_;
  ErrorGains gains_;
  ThrustModel thrust_;
};

}  // namespace qpath::sim
