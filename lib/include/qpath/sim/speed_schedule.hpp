#pragma once
// The commanded path speed l_dot_des of the reference model (eq 18): constant, steps in time ("the
// pilot turns the knob") or a speed-versus-arclength profile (CSV with columns l_m, speed_mps,
// such as pathcheck's).

#include <string>
#include <variant>
#include <vector>

namespace qpath::sim {

//! The same speed all the time.
struct ConstantSpeed {
  double speed_mps = 5.0;  //!< [m/s], >= 0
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

//! One point of a speed profile.
struct ProfilePoint {
  double l_m = 0.0;        //!< arclength on the path [m]
  double speed_mps = 0.0;  //!< [m/s], >= 0
};

//! Speed over arclength, linear between points (l_m increasing) and held beyond the ends.
struct SpeedProfile {
  std::vector<ProfilePoint> points;
};

using SpeedSchedule = std::variant<ConstantSpeed, SpeedSteps, SpeedProfile>;

//! l_dot_des for eq 18 at time t and (wrapped) arclength l [m/s].
double commanded_speed(const SpeedSchedule& schedule, double t_s, double l_m);

//! Parses "t:v,t:v,..." (times increasing, speeds >= 0). Throws InputError naming the bad entry.
SpeedSteps parse_speed_steps(const std::string& text);

//! Parses a profile CSV: a header naming l_m and speed_mps (other columns are ignored), then rows
//! with l_m increasing. Throws InputError with file:line:column.
SpeedProfile parse_speed_profile_csv(const std::string& csv_text, const std::string& file_name);

}  // namespace qpath::sim
