#include "qpath/io/mission_qgc.hpp"

#include <charconv>
#include <cmath>
#include <iterator>

#include <fmt/format.h>
#include <GeographicLib/LocalCartesian.hpp>

#include "qpath/source_location.hpp"

namespace qpath {

namespace {

// MAVLink commands and frames of the mission.
constexpr int kNavWaypoint = 16;
constexpr int kNavTakeoff = 22;
constexpr int kDoChangeSpeed = 178;
constexpr int kFrameGlobal = 0;             // MAV_FRAME_GLOBAL (the home item of WPL)
constexpr int kFrameMission = 2;            // MAV_FRAME_MISSION: a command, no coordinates
constexpr int kFrameGlobalRelativeAlt = 3;  // MAV_FRAME_GLOBAL_RELATIVE_ALT

// One mission item: command, frame and the seven MAVLink parameters (NaN: unset).
struct Item {
  int command = kNavWaypoint;
  int frame = kFrameGlobalRelativeAlt;
  double params[7] = {0.0, 0.0, 0.0, NAN, 0.0, 0.0, 0.0};
};

// Speed changes: for each leg (index i: the leg that ends at waypoint i), whether one is written
// (the leg's speed differs from the last set by at least the step; none set at first) and the
// speed set then (-1 while none is: the .plan's cruise speed, the first leg's).
struct SpeedChanges {
  std::vector<bool> written;
  std::vector<double> set;
};
SpeedChanges speed_changes(const std::vector<double>& leg_speeds, double speed_step) {
  SpeedChanges c{std::vector<bool>(leg_speeds.size(), false),
                 std::vector<double>(leg_speeds.size(), -1.0)};
  double speed = -1.0;
  for (std::size_t i = 1; i < leg_speeds.size(); ++i) {
    if (std::abs(leg_speeds[i] - speed) >= speed_step) {
      speed = leg_speeds[i];
      c.written[i] = true;
    }
    c.set[i] = speed;
  }
  return c;
}

// The speeds of the legs, for speed_changes.
template <class W>
std::vector<double> leg_speeds(const std::vector<W>& waypoints) {
  std::vector<double> out;
  for (const W& w : waypoints) out.push_back(w.leg_speed_mps);
  return out;
}

// The speed each leg is flown at: the last set, or the cruise speed (the first leg's) before.
std::vector<double> flown_speeds(const std::vector<double>& legs, double speed_step) {
  std::vector<double> out = speed_changes(legs, speed_step).set;
  for (double& v : out) {
    if (v < 0.0) v = legs.size() > 1 ? legs[1] : 0.0;
  }
  if (!out.empty()) out[0] = 0.0;
  return out;
}

// The mission: takeoff, then speed changes and waypoints.
std::vector<Item> mission_items(const std::vector<GeodeticWaypoint>& w, double speed_step) {
  std::vector<Item> items;
  if (w.empty()) return items;
  items.push_back({kNavTakeoff,
                   kFrameGlobalRelativeAlt,
                   {0.0, 0.0, 0.0, NAN, w[0].lat_deg, w[0].lon_deg, w[0].height_m}});
  const SpeedChanges speeds = speed_changes(leg_speeds(w), speed_step);
  for (std::size_t i = 1; i < w.size(); ++i) {
    if (speeds.written[i]) {
      // param1 1: ground speed; param3 -1: throttle unchanged.
      items.push_back(
          {kDoChangeSpeed, kFrameMission, {1.0, speeds.set[i], -1.0, 0.0, 0.0, 0.0, 0.0}});
    }
    items.push_back(
        {kNavWaypoint,
         kFrameGlobalRelativeAlt,
         {0.0, kMissionAcceptanceRadius_m, 0.0, NAN, w[i].lat_deg, w[i].lon_deg, w[i].height_m}});
  }
  return items;
}

// A number for JSON: shortest exact form, NaN as null.
std::string json_number(double v) {
  return std::isfinite(v) ? fmt::format("{}", v) : "null";
}

bool parse_number(std::string_view text, double& value) {
  while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
  while (!text.empty() && text.back() == ' ') text.remove_suffix(1);
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return !text.empty() && error == std::errc() && end == text.data() + text.size() &&
         std::isfinite(value);
}

}  // namespace

GeodeticOrigin parse_geodetic_origin(const std::string& text) {
  double v[3];
  std::size_t start = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t comma = text.find(',', start);
    const bool last = k == 2;
    if ((comma == std::string::npos) != last ||
        !parse_number(
            std::string_view(text).substr(start, last ? std::string::npos : comma - start), v[k])) {
      throw InputError(
          fmt::format("--origin: expected LAT,LON,ALT (deg, deg, m), e.g. 47.3977,8.5456,488; "
                      "got '{}'",
                      text));
    }
    start = comma + 1;
  }
  if (std::abs(v[0]) > 90.0 || std::abs(v[1]) > 180.0 || std::abs(v[2]) > 1e5) {
    throw InputError(
        fmt::format("--origin: expected a latitude within [-90, 90], a longitude "
                    "within [-180, 180] deg and an altitude within 1e5 m; got '{}'",
                    text));
  }
  return {v[0], v[1], v[2]};
}

MissionProjection parse_mission_projection(const std::string& text) {
  if (text == "wgs84") return MissionProjection::kEllipsoid;
  if (text == "px4") return MissionProjection::kPx4Sphere;
  throw InputError(fmt::format("--mission-projection: expected wgs84 or px4, got '{}'", text));
}

std::vector<GeodeticWaypoint> to_geodetic(const std::vector<Waypoint>& waypoints,
                                          const GeodeticOrigin& origin,
                                          MissionProjection projection) {
  // GeographicLib's local frame is east-north-up at the origin.
  const GeographicLib::LocalCartesian local(origin.lat_deg, origin.lon_deg, origin.alt_m);
  constexpr double kDeg = M_PI / 180.0;
  const double sin0 = std::sin(origin.lat_deg * kDeg), cos0 = std::cos(origin.lat_deg * kDeg);
  std::vector<GeodeticWaypoint> out;
  for (const Waypoint& w : waypoints) {
    GeodeticWaypoint g;
    if (projection == MissionProjection::kEllipsoid) {
      double h = 0.0;
      local.Reverse(w.r_N.y(), w.r_N.x(), -w.r_N.z(), g.lat_deg, g.lon_deg, h);
      g.height_m = h - origin.alt_m;
    } else {
      // PX4's MapProjection::reproject: c the angle from the origin on the sphere.
      const double x = w.r_N.x() / kPx4EarthRadius_m, y = w.r_N.y() / kPx4EarthRadius_m;
      const double c = std::hypot(x, y);
      g.lat_deg = origin.lat_deg;
      g.lon_deg = origin.lon_deg;
      if (c > 0.0) {
        const double sin_c = std::sin(c), cos_c = std::cos(c);
        g.lat_deg = std::asin(cos_c * sin0 + x * sin_c * cos0 / c) / kDeg;
        // (within [-180, 180]: east of an origin near 180 deg is near -180, as GeographicLib's)
        g.lon_deg = std::remainder(
            origin.lon_deg + std::atan2(y * sin_c, c * cos0 * cos_c - x * sin0 * sin_c) / kDeg,
            360.0);
      }
      g.height_m = -w.r_N.z();
    }
    g.leg_speed_mps = w.leg_speed_mps;
    out.push_back(g);
  }
  return out;
}

std::vector<std::size_t> check_heights_above_home(const std::vector<GeodeticWaypoint>& waypoints) {
  constexpr double kHomeTolerance_m = 1e-3;
  std::vector<std::size_t> below;
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    if (!(waypoints[i].height_m >= -kHomeTolerance_m)) below.push_back(i);
  }
  const double takeoff_m = waypoints.empty() ? kMissionAcceptanceRadius_m : waypoints[0].height_m;
  if (!(takeoff_m >= kMissionAcceptanceRadius_m - kHomeTolerance_m)) {
    throw InputError(fmt::format(
        "the mission would take off to {:.3f} m, {} (z > 0 in NED is down): a takeoff climbs, "
        "and one to less than the {:g} m acceptance radius is reached on the ground (PX4 climbs "
        "to MIS_TAKEOFF_ALT first and then flies the waypoints as low as written); expected a path "
        "that starts at least {:g} m above home, the origin (start: position_m with z <= -{:g})",
        takeoff_m,
        takeoff_m < -kHomeTolerance_m
            ? fmt::format("below home (the path starts {:.3f} m under the origin)", -takeoff_m)
            : std::string("at home's height"),
        kMissionAcceptanceRadius_m, kMissionAcceptanceRadius_m, kMissionAcceptanceRadius_m));
  }
  return below;
}

double mission_time_s(const std::vector<Waypoint>& waypoints, double speed_step_mps) {
  const std::vector<double> speeds = flown_speeds(leg_speeds(waypoints), speed_step_mps);
  double t = 0.0;
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    const double length = (waypoints[i].r_N - waypoints[i - 1].r_N).norm();
    t += speeds[i] > 0.0 ? length / speeds[i] : INFINITY;
  }
  return t;
}

void write_qgc_plan(const std::vector<GeodeticWaypoint>& waypoints, const GeodeticOrigin& origin,
                    double speed_step_mps, OutputFile& out) {
  fmt::memory_buffer b;
  const auto to = std::back_inserter(b);
  fmt::format_to(
      to,
      "{{\n  \"fileType\": \"Plan\",\n  \"groundStation\": \"QGroundControl\",\n  \"version\": "
      "1,\n");
  fmt::format_to(to, "  \"geoFence\": {{\"circles\": [], \"polygons\": [], \"version\": 2}},\n");
  fmt::format_to(to, "  \"rallyPoints\": {{\"points\": [], \"version\": 2}},\n");
  fmt::format_to(
      to,
      "  \"mission\": {{\n    \"version\": 2,\n    \"firmwareType\": 12,\n    \"vehicleType\": "
      "2,\n");
  const double cruise = waypoints.size() > 1 ? waypoints[1].leg_speed_mps : 5.0;
  fmt::format_to(to, "    \"cruiseSpeed\": {},\n    \"hoverSpeed\": {},\n", json_number(cruise),
                 json_number(cruise));
  fmt::format_to(to, "    \"plannedHomePosition\": [{}, {}, {}],\n", json_number(origin.lat_deg),
                 json_number(origin.lon_deg), json_number(origin.alt_m));
  fmt::format_to(to, "    \"items\": [");
  const std::vector<Item> items = mission_items(waypoints, speed_step_mps);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const Item& it = items[i];
    fmt::format_to(
        to,
        "{}\n      {{\"type\": \"SimpleItem\", \"doJumpId\": {}, \"autoContinue\": true, "
        "\"command\": {}, \"frame\": {}, \"params\": [{}, {}, {}, {}, {}, {}, {}]}}",
        i == 0 ? "" : ",", i + 1, it.command, it.frame, json_number(it.params[0]),
        json_number(it.params[1]), json_number(it.params[2]), json_number(it.params[3]),
        json_number(it.params[4]), json_number(it.params[5]), json_number(it.params[6]));
  }
  fmt::format_to(to, "\n    ]\n  }}\n}}\n");
  out.write({b.data(), b.size()});
}

void write_qgc_waypoints(const std::vector<GeodeticWaypoint>& waypoints,
                         const GeodeticOrigin& origin, double speed_step_mps, OutputFile& out) {
  fmt::memory_buffer b;
  // WPL has no null: an unset parameter is NaN (as MAVLink defines it; QGC, pymavlink and
  // Mission Planner parse "NaN"), where a 0 yaw would be north.
  const auto row = [&b](std::size_t index, bool current, int frame, int command,
                        const double* params) {
    fmt::format_to(std::back_inserter(b), "{}\t{}\t{}\t{}", index, current ? 1 : 0, frame, command);
    for (int k = 0; k < 7; ++k) {
      if (std::isfinite(params[k])) {
        fmt::format_to(std::back_inserter(b), "\t{}", params[k]);
      } else {
        fmt::format_to(std::back_inserter(b), "\tNaN");
      }
    }
    fmt::format_to(std::back_inserter(b), "\t1\n");
  };
  fmt::format_to(std::back_inserter(b), "QGC WPL 110\n");
  const double home[7] = {0.0, 0.0, 0.0, 0.0, origin.lat_deg, origin.lon_deg, origin.alt_m};
  row(0, true, kFrameGlobal, kNavWaypoint, home);
  const std::vector<Item> items = mission_items(waypoints, speed_step_mps);
  for (std::size_t i = 0; i < items.size(); ++i) {
    row(i + 1, false, items[i].frame, items[i].command, items[i].params);
  }
  out.write({b.data(), b.size()});
}

}  // namespace qpath
