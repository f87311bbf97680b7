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

// Faster than anything that flies; beyond it the checks' numbers overflow [m/s].
constexpr double kMaxSpeedMps = 1000.0;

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

}  // namespace

double commanded_speed(const SpeedSchedule& schedule, double t_s, double l_m) {
  return std::visit(Overloaded{[](const ConstantSpeed& c) { return c.speed_mps; },
                               [t_s](const SpeedSteps& s) {
                                 double speed = 0.0;
                                 for (const SpeedStep& step : s.steps) {
                                   if (step.t_s > t_s) break;
                                   speed = step.speed_mps;
                                 }
                                 return speed;
                               },
                               [l_m](const SpeedProfile& p) {
                                 const auto& pts = p.points;
                                 if (pts.empty()) return 0.0;
                                 if (l_m <= pts.front().l_m) return pts.front().speed_mps;
                                 if (l_m >= pts.back().l_m) return pts.back().speed_mps;
                                 const auto it = std::upper_bound(
                                     pts.begin(), pts.end(), l_m,
                                     [](double l, const ProfilePoint& q) { return l < q.l_m; });
                                 const ProfilePoint& b = *it;
                                 const ProfilePoint& a = *(it - 1);
                                 const double u = (l_m - a.l_m) / (b.l_m - a.l_m);
                                 return a.speed_mps + u * (b.speed_mps - a.speed_mps);
                               }},
                    schedule);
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

SpeedProfile parse_speed_profile_csv(const std::string& csv_text, const std::string& file_name) {
  std::vector<std::string_view> lines = split(csv_text, '\n');
  while (!lines.empty() && trim(lines.back()).empty()) lines.pop_back();
  if (lines.empty())
    throw InputError({file_name, 1, 1}, "empty file; expected a speed profile CSV");
  const std::vector<std::string_view> header = split(trim(lines[0]), ',');
  int l_col = -1, v_col = -1;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (trim(header[i]) == "l_m") l_col = static_cast<int>(i);
    if (trim(header[i]) == "speed_mps") v_col = static_cast<int>(i);
  }
  if (l_col < 0 || v_col < 0) {
    throw InputError({file_name, 1, 1},
                     "expected a header with columns 'l_m' and 'speed_mps' (speed profile CSV)");
  }
  SpeedProfile profile;
  for (std::size_t row = 1; row < lines.size(); ++row) {
    const int line = static_cast<int>(row) + 1;
    if (trim(lines[row]).empty()) continue;
    const std::vector<std::string_view> fields = split(trim(lines[row]), ',');
    const auto need = static_cast<std::size_t>(std::max(l_col, v_col));
    if (fields.size() <= need) {
      throw InputError({file_name, line, 1},
                       fmt::format("expected {} fields, got {}", header.size(), fields.size()));
    }
    ProfilePoint p;
    if (!parse_number(fields[l_col], p.l_m)) {
      throw InputError({file_name, line, 1}, "expected a finite number in column l_m");
    }
    if (!parse_number(fields[v_col], p.speed_mps) || p.speed_mps < 0.0 ||
        p.speed_mps > kMaxSpeedMps) {
      throw InputError(
          {file_name, line, 1},
          fmt::format("expected a number in [0, {:g}] in column speed_mps", kMaxSpeedMps));
    }
    if (!profile.points.empty() && p.l_m <= profile.points.back().l_m) {
      throw InputError({file_name, line, 1}, "expected l_m to increase from row to row");
    }
    profile.points.push_back(p);
  }
  if (profile.points.empty()) throw InputError({file_name, 2, 1}, "expected at least one row");
  return profile;
}

}  // namespace qpath::sim
