#pragma once
// The nonlinear path reference model (paper, section 3.2): the path progression l(t) follows the
// commanded speed through the second-order filter of eq 18, slowed by the hedging signal p_h
// (eq 19); the path state at l turns (l_dot, l_ddot, l_dddot) into the inertial reference
// trajectory xi_R = [r, v, a] and the pseudo-control nu_R = j (eq 3, 5, 8).
//
// The progression is counted over the whole flight (lap after lap on a closed path); the path is
// looked up at l modulo its length. At the end of the flight (the end of an open path, or of the
// last lap) the reference stops: once the remaining arclength is no more than the distance the
// filter needs to stop (2 l_dot / w_v + l_ddot / w_v^2), the commanded speed becomes zero; below
// 0.2 m/s it becomes w_v / 4 times the remaining arclength, which glides the last centimetres
// (the braking starts up to one control step early or late) onto the end. A planned profile that
// ends at rest brakes by itself and is followed to the end instead. l never passes the end.
// The reference counts as arrived within 1 cm of the end and below 5 cm/s.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "qpath/path/path.hpp"
#include "qpath/sim/speed_schedule.hpp"

namespace qpath::sim {

//! How far hedging may move the reference (applied_hedge).
enum class HedgeBounds {
  none,            //!< eq 18 takes p_h as it is (the paper's loop)
  forward,         //!< never backwards; speeding up past the command is allowed (two-sided)
  within_command,  //!< never backwards, never past the commanded speed (one-sided)
};

//! Settings of eq 18.
struct ReferenceModelConfig {
  double omega_v_radps = 1.0;  //!< w_v, bandwidth of the speed response (critically damped) [rad/s]
  HedgeBounds hedge_bounds = HedgeBounds::within_command;  //!< what hedging may do to l_dot
};

//! State of the progression.
struct ReferenceState {
  double l_m = 0.0;          //!< progression since the start (not wrapped) [m]
  double l_dot_mps = 0.0;    //!< [m/s]
  double l_ddot_mps2 = 0.0;  //!< [m/s^2]
  bool stopping = false;     //!< the commanded speed is overridden by zero to stop at the end
  bool arrived = false;      //!< the reference has reached the end (within 1 cm)
  //! The reference has reached a command's speed (within kOnPlanShare; at once from hover):
  //! from then on a plan that starts at speed has its acceleration and jerk as feed-forward.
  bool on_plan = false;
  //! Following a plan to rest, the reference came to rest short of the end (it braked harder
  //! than the plan over its last centimetres, whose braking feed-forward would then hold it
  //! there): from then on it follows the plan's speed by eq 18 alone, without its feed-forward.
  bool gliding = false;
};

//! The share of a planned command's speed the reference reaches before the plan's acceleration
//! and jerk are taken as feed-forward (ReferenceState::on_plan).
inline constexpr double kOnPlanShare = 0.99;

//! A planned command's braking for a reference slower than the plan where it is (held back by
//! the hedging): the plan's motion braking from the reference's own speed, r = l_dot / v_des,
//! brakes by a_des r with the jerk j_des r^2 (its acceleration and jerk along l at r times the
//! speed). At the plan's full rate from a fraction of its speed the reference ran backwards
//! (to -5.4 m/s) and never arrived (a racer's plan flown by the hummingbird). Unchanged
//! otherwise (speeding up, a planned speed of 0, at or above the planned speed).
SpeedCommand braking_at_own_speed(const SpeedCommand& command, double l_dot_mps);

//! What eq 18 takes at a step: the command after the stop rule and the hedge within the bounds.
struct Eq18Input {
  SpeedCommand command;
  double p_h_mps3 = 0.0;
};

class PathReferenceModel {
 public:
  //! end_m: total progression of the flight (path length times laps) [m].
  PathReferenceModel(const ReferenceModelConfig& config, double end_m);

  //! eq 18: l_dddot = w_v^2 (l_dot_des - l_dot) - 2 w_v l_ddot - p_h, with the stop rule applied.
  //! A planned command (acceleration a_des and jerk j_des) is followed with them as feed-forward,
  //! l_dddot = j_des + w_v^2 (l_dot_des - l_dot) + 2 w_v (a_des - l_ddot) - p_h: on the plan it is
  //! the plan, and off it the error decays as eq 18's; from rest it starts with the plan's jerk.
  //! A plan that starts at speed (SpeedCommand::starts_at_speed) is flown from rest by eq 18
  //! alone until the reference reaches its speed (ReferenceState::on_plan): the plan's
  //! acceleration there is that of its own motion, and its braking at the start drove a
  //! reference at rest backwards.
  double jerk(const SpeedCommand& command, double p_h_mps3) const;
  //! The hedging signal eq 18 takes [m/s^3], within the config's bounds. Never backwards: p_h > 0
  //! is taken up to P + 2 w_v n, with n = l_ddot + w_v l_dot (>= 0 where eq 18 keeps l_dot >= 0)
  //! and P = j_des + w_v^2 v_des + 2 w_v a_des (n's rate on its edge without hedging, if
  //! positive). Never past the command: p_h < 0 is taken down to -2 w_v m only, with
  //! m = w_v (v_des - l_dot) - (l_ddot - a_des) (>= 0 where eq 18 reaches v_des without
  //! overshoot). On each edge only hedges that keep the state inside are taken.
  double applied_hedge(const SpeedCommand& command, double p_h_mps3) const;
  //! The command eq 18 takes: the given one, or while the reference stops at the end (the stop
  //! rule) zero and then the glide onto the end; at the end of a plan to rest, zero (its last
  //! row's jerk is the one arriving there), and its speed alone where it came to rest short of
  //! it (ReferenceState::gliding).
  SpeedCommand command_taken(const SpeedCommand& command) const;
  //! Both, as eq 18 takes them now (command_taken, applied_hedge).
  Eq18Input taken(const SpeedCommand& command, double p_h_mps3) const;
  //! jerk and step for inputs taken already (the same numbers, without taking them again).
  double jerk(const Eq18Input& taken) const;
  void step(const Eq18Input& taken, double dt_s);
  //! Advances the state by dt (RK4, the command and p_h held), applying the stop rule.
  void step(const SpeedCommand& command, double p_h_mps3, double dt_s);
  //! Current progression (l, l_dot, l_ddot) and stop flags.
  const ReferenceState& state() const { return state_; }
  //! Total progression of the flight [m].
  double end_m() const { return end_m_; }

 private:
  ReferenceModelConfig config_;
  double end_m_;
  ReferenceState state_;
};

//! The reference at one instant.
struct TrajectoryPoint {
  Eigen::Vector3d r_N = Eigen::Vector3d::Zero();   //!< reference position r(l) [m]
  Eigen::Vector3d v_N = Eigen::Vector3d::Zero();   //!< eq 3 in N [m/s]
  Eigen::Vector3d a_N = Eigen::Vector3d::Zero();   //!< eq 5 in N [m/s^2]
  Eigen::Vector3d j_N = Eigen::Vector3d::Zero();   //!< eq 8 in N, = nu_R [m/s^3]
  Eigen::Vector3d T_N = Eigen::Vector3d::UnitX();  //!< path tangent at l [-]
};

//! Path kinematics at arclength l (in [0, length]) for the given progression derivatives:
//! v = R_NF (l_dot, 0, 0) (eq 3), a = R_NF (l_ddot, k1 l_dot^2, k2 l_dot^2) (eq 5),
//! j = R_NF (l_dddot - l_dot^3 |k|^2, k1' l_dot^3 + 3 k1 l_dot l_ddot, ...) (eq 8).
TrajectoryPoint path_reference(const Path& path, double l_m, double l_dot_mps, double l_ddot_mps2,
                               double l_dddot_mps3);

//! Arclength on the path for a progression: modulo the length on a closed path, clamped on an
//! open one [m].
double wrap_arclength(const Path& path, double progression_m);

//! Pseudo control hedging, eq 19: p_h = R_FB,13 (delta_T_dot_cmd - delta_T_dot_est) a_z, with
//! R_FB,13 = T . z_B (the thrust-rate deficit's effect along the path tangent) [m/s^3].
double hedging_signal(const Eigen::Vector3d& T_N, const Eigen::Quaterniond& q_NB,
                      double delta_T_dot_cmd_1ps, double delta_T_dot_est_1ps, double a_z_mps2);

}  // namespace qpath::sim
