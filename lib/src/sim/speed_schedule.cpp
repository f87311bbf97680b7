#include "qpath/sim/speed_schedule.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string_view>

#include <fmt/format.h>

#include "qpath/source_location.hpp"

namespace qpath::sim {

namespace {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
// (clang 14 still needs the deduction guide that C++20 makes implicit)
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

bool parse_number(std::string_view text, double& value) {
  text = trim(text);
  if (text.empty()) return false;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size() && std::isfinite(value);
}

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(separator, start);
    parts.push_back(
        text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return parts;
}

// A planned profile commands its own columns; an unplanned one the speed it is checked and timed
// at (v^2 linear between its points, as pathcheck and the trajectory fly it; linear speed was up
// to 10 % off between sparse points). A plan to rest is read as at rest at its last row: the
// jerk there is the one arriving (the trajectory flies it exactly), but the reference lags the
// plan, and interpolated toward it over the last interval it took the final ramp's kick early
// (a helix's end 0.003 -> 0.040 m cross-track, audit): toward 0 instead, as once arrived.
SpeedCommand profile_command(const SpeedProfile& p, double l_m) {
  if (!p.planned()) return SpeedCommand{p.flown_speed_at(l_m)};
  SpeedCommand c{p.speed_at(l_m), p.accel_at(l_m), p.jerk_at(l_m)};
  c.ends_at_rest = p.speed_mps.back() == 0.0;
  const std::size_t n = p.l_m.size();
  if (c.ends_at_rest && n >= 2 && l_m > p.l_m[n - 2]) {
    const double s = std::min(1.0, (l_m - p.l_m[n - 2]) / (p.l_m[n - 1] - p.l_m[n - 2]));
    c.jerk_mps3 = (1.0 - s) * p.jerk_mps3[n - 2];
  }
  c.starts_at_speed = p.speed_mps.front() > 0.0;
  return c;
}

}  // namespace

SpeedCommand commanded_motion(const SpeedSchedule& schedule, double t_s, double l_m) {
  return std::visit(Overloaded{[](const ConstantSpeed& c) { return SpeedCommand{c.speed_mps}; },
                               [t_s](const SpeedSteps& s) {
                                 double speed = 0.0;
                                 for (const SpeedStep& step : s.steps) {
                                   if (step.t_s > t_s) break;
                                   speed = step.speed_mps;
                                 }
                                 return SpeedCommand{speed};
                               },
                               [l_m](const SpeedProfile& p) { return profile_command(p, l_m); }},
                    schedule);
}

double commanded_speed(const SpeedSchedule& schedule, double t_s, double l_m) {
  return commanded_motion(schedule, t_s, l_m).speed_mps;
}

std::string profile_end_note(const SpeedProfile& profile, double omega_v_radps) {
  if (profile.speed_mps.empty()) return {};
  const double v = profile.speed_mps.back();
  // (Only a planned stop is followed: commanded_motion's ends_at_rest.)
  if (profile.planned() && v == 0.0) return {};
  const std::string plan_it =
      "plan the stop: pathcheck --profile-out --jerk-max J --end-speed 0, whose plan pathsim "
      "follows to rest";
  if (v == 0.0) {
    return fmt::format(
        "the profile ends at rest but is not planned (no accel_mps2, jerk_mps3): the reference "
        "brakes by pathsim's stop rule (eq 18 toward zero) from about 2 v / omega_v before the "
        "end, not along the profile ({})",
        plan_it);
  }
  return fmt::format(
      "the profile ends at {:.3f} m/s, not at rest: the reference brakes (eq 18 toward zero) from "
      "about {:.1f} m before the end, a motion the profile does not plan and no check has seen "
      "({})",
      v, 2.0 * v / omega_v_radps, plan_it);
}

SpeedSteps parse_speed_steps(const std::string& text) {
  SpeedSteps out;
  if (trim(text).empty()) throw InputError("--speed-steps: expected \"t:v,t:v,...\", got nothing");
  for (std::string_view entry : split(text, ',')) {
    const std::vector<std::string_view> tv = split(entry, ':');
    SpeedStep step;
    if (tv.size() != 2 || !parse_number(tv[0], step.t_s) || !parse_number(tv[1], step.speed_mps)) {
      throw InputError(fmt::format("--speed-steps: expected 't:v' (time [s]:speed [m/s]), got '{}'",
                                   trim(entry)));
    }
    if (!(step.speed_mps >= 0.0 && step.speed_mps <= kMaxSpeedMps)) {
      throw InputError(fmt::format("--speed-steps: speed must be within [0, {:g}] m/s, got '{}'",
                                   kMaxSpeedMps, trim(entry)));
    }
    if (!out.steps.empty() && step.t_s <= out.steps.back().t_s) {
      throw InputError(fmt::format("--speed-steps: times must increase, got '{}' after {} s",
                                   trim(entry), out.steps.back().t_s));
    }
    out.steps.push_back(step);
  }
  return out;
}

}  // namespace qpath::sim
