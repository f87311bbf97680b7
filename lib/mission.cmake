# Waypoint missions (pathcheck --trajectory FILE.plan / FILE.waypoints): the waypoints along the
# path, and QGroundControl's files with WGS-84 positions from GeographicLib (Debian
# libgeographiclib-dev; it ships no CMake package, so it is found by its header and library).
find_path(GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/LocalCartesian.hpp REQUIRED)
find_library(GEOGRAPHICLIB_LIBRARY GeographicLib REQUIRED)
target_sources(qpath PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/src/flight/mission.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/mission_qgc.cpp
)
target_include_directories(qpath PRIVATE ${GEOGRAPHICLIB_INCLUDE_DIR})
target_link_libraries(qpath PRIVATE ${GEOGRAPHICLIB_LIBRARY})
