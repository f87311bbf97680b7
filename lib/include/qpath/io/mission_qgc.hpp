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

//! The waypoints converted from NED about the origin (WGS-84 ellipsoid).
std::vector<GeodeticWaypoint> to_geodetic(const std::vector<Waypoint>& waypoints,
                                          const GeodeticOrigin& origin);

//! Writes a QGroundControl .plan: takeoff to the first waypoint's height, then for each leg a
//! speed change (MAV_CMD_DO_CHANGE_SPEED) where its speed differs from the one before by at
//! least speed_step_mps, and the waypoint (MAV_CMD_NAV_WAYPOINT).
void write_qgc_plan(const std::vector<GeodeticWaypoint>& waypoints, const GeodeticOrigin& origin,
                    double speed_step_mps, OutputFile& out);

//! The same mission as QGC WPL 110 text (item 0 the home position).
void write_qgc_waypoints(const std::vector<GeodeticWaypoint>& waypoints,
                         const GeodeticOrigin& origin, double speed_step_mps, OutputFile& out);

}  // namespace qpath
