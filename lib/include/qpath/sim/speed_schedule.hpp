#pragma once
// The commanded path speed l_dot_des of the reference model (eq 18): constant, steps in time ("the
// pilot turns the knob") or a speed-versus-arclength profile (CSV with columns l_m, speed_mps,
// such as pathcheck's, qpath::SpeedProfile, read by qpath::parse_speed_profile_csv).

#include <string>
#include <variant>
#include <vector>

#include "qpath/feasibility/speed_profile.hpp"

namespace qpath::sim {

//! The same speed all the time.
struct ConstantSpeed {
  double speed_mps = 5.0;  //!< [m/s], in [0, kMaxSpeedMps]
};

//! One knob setting: from time t_s on, fly speed_mps.
struct SpeedStep {
  double t_s = 0.0;        //!< [s]
  double speed_mps = 0.0;  //!< [m/s], >= 0
};

//! Steps in time, sorted by t_s; before the first step the speed is zero (hover).
struct SpeedSteps {
  std::vector<SpeedStep> steps;
};

using SpeedSchedule = std::variant<ConstantSpeed, SpeedSteps, SpeedProfile>;

//! What the schedule asks of the progression: the speed, and for a planned profile
//! (jerk-limited, SpeedProfile::planned) the acceleration and jerk that go with it.
struct SpeedCommand {
  double speed_mps = 0.0;   //!< l_dot_des [m/s]
  double accel_mps2 = 0.0;  //!< planned l_ddot, 0 unless planned [m/s^2]
  double jerk_mps3 = 0.0;   //!< planned l_dddot, 0 unless planned [m/s^3]
  //! The plan itself comes to rest at the end (a planned profile ending at 0 m/s): the
  //! reference model's stop rule then leaves it to the plan.
  bool ends_at_rest = false;
  //! A plan that starts at speed (a flight's own planned profile with a free start, flown from
  //! rest): its acceleration and jerk are feed-forward only once the reference has reached its
  //! speed (ReferenceState::on_plan). False for a plan from hover and for the preview's limit,
  //! whose braking caps the command at once.
  bool starts_at_speed = false;
};

//! The command for eq 18 at time t and (wrapped) arclength l.
SpeedCommand commanded_motion(const SpeedSchedule& schedule, double t_s, double l_m);

//! l_dot_des for eq 18 at time t and (wrapped) arclength l [m/s].
double commanded_speed(const SpeedSchedule& schedule, double t_s, double l_m);

//! What a user should know when a profile's stop is not followed: one that does not end at rest,
//! or is not planned, is braked by the reference's stop rule (eq 18 toward zero) over about
//! 2 v / omega_v before the end, a motion the profile neither plans nor was checked for; as one
//! sentence, empty for a planned profile ending at rest.
std::string profile_end_note(const SpeedProfile& profile, double omega_v_radps);

//! Parses "t:v,t:v,..." (times increasing, speeds >= 0). Throws InputError naming the bad entry.
SpeedSteps parse_speed_steps(const std::string& text);

}  // namespace qpath::sim
