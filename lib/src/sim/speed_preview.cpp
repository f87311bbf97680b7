#include "qpath/sim/speed_preview.hpp"

#include <algorithm>
#include <variant>

#include <fmt/format.h>

#include "qpath/source_location.hpp"

namespace qpath::sim {

SpeedProfile preview_speed_limit(const Path& path, const Vehicle& vehicle,
                                 const PreviewConfig& config, double speed_cap_mps) {
  // A flight commanded to hover needs no limit: a profile of zeros caps nothing.
  if (!(speed_cap_mps > 0.0)) {
    const double end = path.length_m();
    return SpeedProfile{{0.0, end}, {0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}};
  }
  SpeedProfileOptions options;
  options.accel_max_mps2 = config.accel_max_mps2;
  options.jerk_max_mps3 = config.jerk_max_mps3;
  options.margin = config.margin;
  options.speed_max_mps = speed_cap_mps;
  SpeedProfile limit = speed_profile(path, vehicle, options).profile;
  const auto slowest = std::min_element(limit.speed_mps.begin(), limit.speed_mps.end());
  if (!limit.planned() || slowest == limit.speed_mps.end() || *slowest <= 0.0) {
    const double l = slowest == limit.speed_mps.end()
                         ? 0.0
                         : limit.l_m[static_cast<std::size_t>(slowest - limit.speed_mps.begin())];
    throw InputError(fmt::format(
        "preview: the path cannot be flown at any speed at l = {:.2f} m (pathcheck --vmax says "
        "which limit)",
        l));
  }
  return limit;
}

SpeedCommand capped_command(const SpeedCommand& command, const SpeedProfile& limit, double l_m) {
  const double cap = limit.speed_at(l_m);
  if (command.speed_mps <= cap) return command;
  return SpeedCommand{cap, limit.accel_at(l_m), limit.jerk_at(l_m), command.ends_at_rest};
}

double fastest_commanded_speed(const SpeedSchedule& schedule) {
  if (const auto* c = std::get_if<ConstantSpeed>(&schedule)) return c->speed_mps;
  if (const auto* s = std::get_if<SpeedSteps>(&schedule)) {
    double fastest = 0.0;
    for (const SpeedStep& step : s->steps) fastest = std::max(fastest, step.speed_mps);
    return fastest;
  }
  const SpeedProfile& p = std::get<SpeedProfile>(schedule);
  return p.speed_mps.empty() ? 0.0 : *std::max_element(p.speed_mps.begin(), p.speed_mps.end());
}

}  // namespace qpath::sim
