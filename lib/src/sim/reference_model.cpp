#include "qpath/sim/reference_model.hpp"

#include <algorithm>
#include <cmath>

#include "qpath/quaternion_arithmetic.hpp"

namespace qpath::sim {

PathReferenceModel::PathReferenceModel(const ReferenceModelConfig& config, double end_m)
    : config_(config), end_m_(end_m) {}

SpeedCommand braking_at_own_speed(const SpeedCommand& command, double l_dot_mps) {
  if (!(command.accel_mps2 < 0.0) || !(command.speed_mps > 0.0) ||
      !(l_dot_mps < command.speed_mps)) {
    return command;
  }
  const double r = std::max(l_dot_mps, 0.0) / command.speed_mps;  // in [0, 1)
  SpeedCommand out = command;
  out.accel_mps2 = command.accel_mps2 * r;
  out.jerk_mps3 = command.jerk_mps3 * r * r;
  return out;
}

SpeedCommand PathReferenceModel::command_taken(const SpeedCommand& given) const {
  SpeedCommand command = given;
  if (command.starts_at_speed && !state_.on_plan &&
      state_.l_dot_mps < kOnPlanShare * command.speed_mps) {
    command.accel_mps2 = command.jerk_mps3 = 0.0;  // (not on the plan yet: eq 18 alone)
  }
  command = braking_at_own_speed(command, state_.l_dot_mps);
  // (At the end of a plan to rest, at rest: its last row's jerk is the one arriving there.)
  if (command.ends_at_rest && state_.l_m >= end_m_) return {};
  // (Come to rest short of a plan's end: its speed, by eq 18 alone; the speed falls to 0 at the
  // end, so the reference arrives at once, where the stop rule's glide took seconds.)
  if (command.ends_at_rest && state_.gliding) return {command.speed_mps, 0.0, 0.0, true};
  const SpeedCommand glide{0.25 * config_.omega_v_radps * (end_m_ - state_.l_m)};
  if (!state_.stopping || command.ends_at_rest) return command;
  // Braking: zero; once nearly at rest, glide onto the end (the braking started up to one step
  // late or early, so a few centimetres may be left).
  if (std::abs(state_.l_dot_mps) > 0.2) return {};
  return glide;
}

double PathReferenceModel::applied_hedge(const SpeedCommand& command, double p_h_mps3) const {
  const double w = config_.omega_v_radps;
  const SpeedCommand u = command_taken(command);
  const ReferenceState& x = state_;
  if (config_.hedge_bounds == HedgeBounds::none) return p_h_mps3;
  if (p_h_mps3 > 0.0) {
    // Never backwards: inside n = l_ddot + w l_dot >= 0 the speed stays >= 0, and on its edge
    // d/dt n = j_des + w^2 v_des + 2 w a_des - p_h.
    const double edge = u.jerk_mps3 + w * w * u.speed_mps + 2.0 * w * u.accel_mps2;
    const double n = x.l_ddot_mps2 + w * x.l_dot_mps;
    return std::min(p_h_mps3, std::max(edge, 0.0) + 2.0 * w * std::max(n, 0.0));
  }
  if (config_.hedge_bounds == HedgeBounds::forward) return p_h_mps3;
  // Never past the command: inside m >= 0 eq 18 cannot pass v_des, and on its edge d/dt m = p_h.
  const double m = w * (u.speed_mps - x.l_dot_mps) - (x.l_ddot_mps2 - u.accel_mps2);
  return std::max(p_h_mps3, -2.0 * w * std::max(m, 0.0));
}

Eq18Input PathReferenceModel::taken(const SpeedCommand& command, double p_h_mps3) const {
  return {command_taken(command), applied_hedge(command, p_h_mps3)};
}

double PathReferenceModel::jerk(const SpeedCommand& command, double p_h_mps3) const {
  return jerk(taken(command, p_h_mps3));
}

double PathReferenceModel::jerk(const Eq18Input& in) const {
  const double w = config_.omega_v_radps;
  const SpeedCommand& u = in.command;
  return u.jerk_mps3 + w * w * (u.speed_mps - state_.l_dot_mps) +
         2.0 * w * (u.accel_mps2 - state_.l_ddot_mps2) - in.p_h_mps3;
}

void PathReferenceModel::step(const SpeedCommand& command, double p_h_input_mps3, double dt_s) {
  step(taken(command, p_h_input_mps3), dt_s);
}

void PathReferenceModel::step(const Eq18Input& in, double dt_s) {
  const double w = config_.omega_v_radps;
  const SpeedCommand& u = in.command;
  const double p_h_mps3 = in.p_h_mps3;
  // (l, l_dot, l_ddot) with l_dddot from eq 18: linear, so RK4 with held inputs.
  const auto f = [&](const Eigen::Vector3d& x) {
    return Eigen::Vector3d(
        x[1], x[2],
        u.jerk_mps3 + w * w * (u.speed_mps - x[1]) + 2.0 * w * (u.accel_mps2 - x[2]) - p_h_mps3);
  };
  const Eigen::Vector3d x(state_.l_m, state_.l_dot_mps, state_.l_ddot_mps2);
  const Eigen::Vector3d k1 = f(x);
  const Eigen::Vector3d k2 = f(x + 0.5 * dt_s * k1);
  const Eigen::Vector3d k3 = f(x + 0.5 * dt_s * k2);
  const Eigen::Vector3d k4 = f(x + dt_s * k3);
  const Eigen::Vector3d y = x + dt_s / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  state_.l_m = y[0];
  state_.l_dot_mps = y[1];
  state_.l_ddot_mps2 = y[2];
  if (state_.l_m >= end_m_) {  // at the end, at rest
    state_.l_m = end_m_;
    state_.l_dot_mps = 0.0;
    state_.l_ddot_mps2 = 0.0;
    state_.stopping = true;
  }
  // Stopping never reverses the reference: eq 18 braking from speed, or gliding onto the end
  // (a third-order loop that rings), may overshoot through zero speed; it holds at rest instead,
  // where the glide's command (toward the end) starts it again.
  if (state_.stopping && state_.l_dot_mps <= 0.0) {
    state_.l_m = std::max(state_.l_m, x[0]);  // (a step that ended going back moved l back)
    state_.l_dot_mps = 0.0;
    state_.l_ddot_mps2 = std::max(state_.l_ddot_mps2, 0.0);
    if (state_.l_m < end_m_) state_.gliding = true;
  }
  if (!state_.on_plan && state_.l_dot_mps >= kOnPlanShare * u.speed_mps) state_.on_plan = true;
  if (!state_.stopping && state_.l_dot_mps > 0.0) {
    const double stop_distance = 2.0 * state_.l_dot_mps / w + state_.l_ddot_mps2 / (w * w);
    if (end_m_ - state_.l_m <= stop_distance) state_.stopping = true;
  }
  if (state_.stopping && end_m_ - state_.l_m < 0.01 && std::abs(state_.l_dot_mps) < 0.05) {
    state_.arrived = true;
  }
}

double wrap_arclength(const Path& path, double progression_m) {
  const double length = path.length_m();
  if (!path.closed || length <= 0.0) return std::clamp(progression_m, 0.0, length);
  double l = std::fmod(progression_m, length);
  if (l < 0.0) l += length;
  return l;
}

TrajectoryPoint path_reference(const Path& path, double l_m, double l_dot, double l_ddot,
                               double l_dddot) {
  const PathSample s = path.at(l_m);
  const RotationColumns F = rotation_columns(s.q_NF);  // T, N1, N2
  const double l_dot2 = l_dot * l_dot, l_dot3 = l_dot2 * l_dot;
  // R_NF (a, b, c) = a T + b N1 + c N2 in scalars, summed in the order of Eigen's product (its
  // first two rows in a packet, its third alone, by a tree of sums): Eigen's vector arithmetic
  // on F read F back from the stack in pairs (stalls).
  const auto in_N = [&F](double a, double b, double c) -> Eigen::Vector3d {
    return {(F.x[0] * a + F.y[0] * b) + F.z[0] * c, (F.x[1] * a + F.y[1] * b) + F.z[1] * c,
            F.x[2] * a + (F.y[2] * b + F.z[2] * c)};
  };
  TrajectoryPoint p;
  p.r_N = s.r_N;
  p.T_N = F.x;
  p.v_N = {F.x[0] * l_dot, F.x[1] * l_dot, F.x[2] * l_dot};     // eq 3
  p.a_N = in_N(l_ddot, s.k1 * l_dot2, s.k2 * l_dot2);           // eq 5
  p.j_N = in_N(l_dddot - l_dot3 * (s.k1 * s.k1 + s.k2 * s.k2),  // eq 8
               s.dk1 * l_dot3 + 3.0 * s.k1 * l_dot * l_ddot,
               s.dk2 * l_dot3 + 3.0 * s.k2 * l_dot * l_ddot);
  return p;
}

double hedging_signal(const Eigen::Vector3d& T_N, const Eigen::Quaterniond& q_NB,
                      double delta_T_dot_cmd_1ps, double delta_T_dot_est_1ps, double a_z_mps2) {
  const Eigen::Vector3d z_B_N = q_NB * Eigen::Vector3d::UnitZ();
  return T_N.dot(z_B_N) * (delta_T_dot_cmd_1ps - delta_T_dot_est_1ps) * a_z_mps2;
}

}  // namespace qpath::sim
