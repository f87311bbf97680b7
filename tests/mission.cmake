# Waypoint missions (pathcheck --trajectory FILE.plan / FILE.waypoints).
qpath_test(test_mission ${CMAKE_CURRENT_LIST_DIR}/test_mission.cpp)
# The independent check: pathcheck writes the race track's mission both ways and its trajectory
# CSV; Node's own JSON parser reads them (check_plan.mjs). Missing node fails the test.
set(QPATH_MISSION_DIR ${CMAKE_CURRENT_BINARY_DIR}/mission_check)
add_test(NAME mission_files_write
         COMMAND sh -c "mkdir -p '${QPATH_MISSION_DIR}' && \
$<TARGET_FILE:pathcheck> ${PROJECT_SOURCE_DIR}/paths/race_track.yaml --speed 8 -q --trajectory '${QPATH_MISSION_DIR}/lap.plan' --origin 47.3977,8.5456,488 && \
$<TARGET_FILE:pathcheck> ${PROJECT_SOURCE_DIR}/paths/race_track.yaml --speed 8 -q --trajectory '${QPATH_MISSION_DIR}/lap.waypoints' --origin 47.3977,8.5456,488 && \
$<TARGET_FILE:pathcheck> ${PROJECT_SOURCE_DIR}/paths/race_track.yaml --speed 8 -q --trajectory '${QPATH_MISSION_DIR}/lap.csv'")
set_tests_properties(mission_files_write PROPERTIES FIXTURES_SETUP qpath_mission_files)
find_program(QPATH_NODE node)
if(QPATH_NODE)
  add_test(NAME mission_node_check
           COMMAND ${QPATH_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/mission_check/check_plan.mjs
                   ${QPATH_MISSION_DIR}/lap.plan ${QPATH_MISSION_DIR}/lap.waypoints
                   ${QPATH_MISSION_DIR}/lap.csv 47.3977 8.5456 488)
else()
  add_test(NAME mission_node_check
           COMMAND sh -c "echo 'mission_node_check: node not found; run share/setup/install-node-deps.sh' >&2; exit 1")
endif()
set_tests_properties(mission_node_check PROPERTIES FIXTURES_REQUIRED qpath_mission_files)
