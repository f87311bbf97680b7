#pragma once
// Waypoint missions for QGroundControl: the `.plan` JSON file (QGC's own, for PX4 or ArduPilot)
// and the `.waypoints` text file (QGC WPL 110, as ArduPilot's Mission Planner reads). Local NED
// goes to WGS-84 through a geodetic origin with GeographicLib's local Cartesian projection (an
// exact ellipsoidal conversion, not a flat earth). Altitudes are relative to the home position,
// which is the origin (MAV_FRAME_GLOBAL_RELATIVE_ALT): the origin's altitude is written as the
// planned home's, the waypoints' as their height above it.

#include <string>
#include <vector>

#include "qpath/flight/mission.hpp"
#include "qpath/io/output_file.hpp"

namespace qpath {

//! Where local NED (0, 0, 0) is on the earth.
struct GeodeticOrigin {
  double lat_deg = 0.0;  //!< WGS-84 latitude, [-90, 90] [deg]
  double lon_deg = 0.0;  //!< WGS-84 longitude, [-180, 180] [deg]
  double alt_m = 0.0;    //!< altitude of the home position [m]
};

//! Reads "LAT,LON,ALT" [deg, deg, m]; throws InputError naming what is wrong.
GeodeticOrigin parse_geodetic_origin(const std::string& text);

//! A waypoint on the earth.
struct GeodeticWaypoint {
  double lat_deg = 0.0, lon_deg = 0.0;
  double height_m = 0.0;  //!< above the origin (up) [m]
  double leg_speed_mps = 0.0;
};

//! How local NED becomes latitude and longitude.
enum class MissionProjection {
  //! GeographicLib's LocalCartesian: exact on the WGS-84 ellipsoid, NED the tangent plane.
  kEllipsoid,
  //! PX4's own (src/lib/geo MapProjection): azimuthal equidistant on a sphere of 6371 km about
  //! the origin, heights -z; PX4 maps the mission back onto the local NED of its offboard
  //! setpoints exactly (the ellipsoid's mission lands ~2.1 m off at 1 km).
  kPx4Sphere,
};

//! PX4's sphere radius, CONSTANTS_RADIUS_OF_EARTH [m].
inline constexpr double kPx4EarthRadius_m = 6371000.0;

//! Reads "wgs84" or "px4"; throws InputError otherwise.
MissionProjection parse_mission_projection(const std::string& text);

//! The waypoints converted from NED about the origin.
std::vector<GeodeticWaypoint> to_geodetic(
    const std::vector<Waypoint>& waypoints, const GeodeticOrigin& origin,
    MissionProjection projection = MissionProjection::kEllipsoid);

//! Throws InputError where the mission's takeoff would not climb: the first waypoint's height
//! less than the acceptance radius above home (a takeoff reached on the ground; 1 mm short of it
//! passes); returns the indices of the later waypoints below home (under 0, within 1 mm).
std::vector<std::size_t> check_heights_above_home(const std::vector<GeodeticWaypoint>& waypoints);

//! The time the mission's legs take at the speeds it sets (each chord, in NED, at the last speed
//! change's speed at or before it; before any, the .plan's cruise speed, the first leg's) [s].
double mission_time_s(const std::vector<Waypoint>& waypoints, double speed_step_mps);

//! Writes a QGroundControl .plan: takeoff to the first waypoint's height, then for each leg a
//! speed change (MAV_CMD_DO_CHANGE_SPEED) where its speed differs from the one before by at
//! least speed_step_mps, and the waypoint (MAV_CMD_NAV_WAYPOINT).
void write_qgc_plan(const std::vector<GeodeticWaypoint>& waypoints, const GeodeticOrigin& origin,
                    double speed_step_mps, OutputFile& out);

//! The same mission as QGC WPL 110 text (item 0 the home position); an unset parameter (yaw)
//! is NaN, as MAVLink defines it and the .plan's null (PX4 reads a 0 yaw as north).
void write_qgc_waypoints(const std::vector<GeodeticWaypoint>& waypoints,
                         const GeodeticOrigin& origin, double speed_step_mps, OutputFile& out);

}  // namespace qpath
