# Tests of the MCAP writer (issue 5).
qpath_test(test_mcap_writer test_mcap_writer.cpp)
# The test's own reader decompresses and checks CRCs itself.
target_link_libraries(test_mcap_writer PRIVATE ZLIB::ZLIB PkgConfig::ZSTD PkgConfig::LZ4)
# The pathsim log as MCAP against its CSV, and pathsim's --format (runs the built pathsim).
qpath_test(test_sim_mcap test_sim_mcap.cpp)
target_link_libraries(test_sim_mcap PRIVATE ZLIB::ZLIB PkgConfig::ZSTD PkgConfig::LZ4)
add_dependencies(test_sim_mcap pathsim)

# The independent check: mcap_fixtures writes MCAP files (three compressions, empty logs, the
# race track path) with an .expect.json each; check_mcap.mjs reads them with the official
# TypeScript reader (@mcap/core) under Node.js. Missing node or npm packages fail the test: run
# share/setup/install-node-deps.sh.
add_executable(mcap_fixtures mcap_fixtures.cpp)
target_link_libraries(mcap_fixtures PRIVATE qpath)
target_compile_definitions(mcap_fixtures PRIVATE QPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set(QPATH_MCAP_CHECK_DIR ${CMAKE_CURRENT_BINARY_DIR}/mcap_check)
add_test(NAME mcap_fixtures_write COMMAND mcap_fixtures ${QPATH_MCAP_CHECK_DIR})
set_tests_properties(mcap_fixtures_write PROPERTIES FIXTURES_SETUP qpath_mcap_files)

find_program(QPATH_NODE node)
if(QPATH_NODE)
  add_test(NAME mcap_node_check
           COMMAND ${QPATH_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/mcap_check/check_mcap.mjs
                   ${QPATH_MCAP_CHECK_DIR})
else()
  add_test(NAME mcap_node_check
           COMMAND sh -c "echo 'mcap_node_check: node not found; run share/setup/install-node-deps.sh' >&2; exit 1")
endif()
set_tests_properties(mcap_node_check PROPERTIES FIXTURES_REQUIRED qpath_mcap_files)

# The trajectory as a ROS 2 bag (pathcheck --trajectory FILE.mcap): check_ros2_bag.mjs decodes
# every message type with Foxglove's ros2msg parser and CDR reader and compares it, field by
# field, with the trajectory CSV of the same flight (constant speed with yaw aligned at an odd
# rate, 128.8 Hz, where t = 1932 / 128.8 falls just below 15 s and lost its second before, a
# jerk-limited profile from hover to hover, and mixed_3d at 7 m/s, whose body x passes near
# vertical, where PX4's yaw is NaN; it is infeasible there, exit 1, and written all the same).
set(QPATH_ROS2_DIR ${CMAKE_CURRENT_BINARY_DIR}/ros2_check)
add_test(NAME ros2_bag_write
         COMMAND sh -c "mkdir -p '${QPATH_ROS2_DIR}' && \
for f in mcap csv; do \
$<TARGET_FILE:pathcheck> ${PROJECT_SOURCE_DIR}/paths/race_track.yaml -q --speed 8 --yaw align --rate 128.8 --trajectory '${QPATH_ROS2_DIR}/lap.'$f || exit 1; \
$<TARGET_FILE:pathcheck> ${PROJECT_SOURCE_DIR}/paths/helix.yaml -q --profile-out '${QPATH_ROS2_DIR}/hover.profile.csv' --start-speed 0 --end-speed 0 --jerk-max 4 --trajectory '${QPATH_ROS2_DIR}/hover.'$f || exit 1; \
$<TARGET_FILE:pathcheck> ${PROJECT_SOURCE_DIR}/paths/mixed_3d.yaml -q --speed 7 --yaw align --write-infeasible --trajectory '${QPATH_ROS2_DIR}/nose_up.'$f; test $? -le 1 || exit 1; \
done")
set_tests_properties(ros2_bag_write PROPERTIES FIXTURES_SETUP qpath_ros2_files)
if(QPATH_NODE)
  add_test(NAME ros2_bag_node_check
           COMMAND sh -c "'${QPATH_NODE}' '${CMAKE_CURRENT_SOURCE_DIR}/mcap_check/check_ros2_bag.mjs' '${QPATH_ROS2_DIR}/lap.mcap' '${QPATH_ROS2_DIR}/lap.csv' && \
'${QPATH_NODE}' '${CMAKE_CURRENT_SOURCE_DIR}/mcap_check/check_ros2_bag.mjs' '${QPATH_ROS2_DIR}/hover.mcap' '${QPATH_ROS2_DIR}/hover.csv' && \
'${QPATH_NODE}' '${CMAKE_CURRENT_SOURCE_DIR}/mcap_check/check_ros2_bag.mjs' '${QPATH_ROS2_DIR}/nose_up.mcap' '${QPATH_ROS2_DIR}/nose_up.csv' --expect-nan")
else()
  add_test(NAME ros2_bag_node_check
           COMMAND sh -c "echo 'ros2_bag_node_check: node not found; run share/setup/install-node-deps.sh' >&2; exit 1")
endif()
set_tests_properties(ros2_bag_node_check PROPERTIES FIXTURES_REQUIRED qpath_ros2_files)

# JSON MCAP against its own jsonschema, checked by the Python jsonschema package: the
# requirements of a vehicle with delta_T_min 0 (its thrust margin is infinite, null in JSON) and
# a short sim log. Fails without the package (share/setup/install-deps.sh installs it).
find_program(QPATH_PYTHON3 python3)
set(QPATH_JSON_DIR ${CMAKE_CURRENT_BINARY_DIR}/json_schema_check)
if(QPATH_NODE AND QPATH_PYTHON3)
  add_test(NAME mcap_json_schema_check
           COMMAND sh -c "mkdir -p '${QPATH_JSON_DIR}' && \
sed 's/^delta_T_min: 0.2 /delta_T_min: 0   /' '${PROJECT_SOURCE_DIR}/share/vehicles/hummingbird.yaml' > '${QPATH_JSON_DIR}/v0.yaml' && \
$<TARGET_FILE:pathcheck> ${PROJECT_SOURCE_DIR}/paths/race_track.yaml -q --vehicle '${QPATH_JSON_DIR}/v0.yaml' --speed 5 -o '${QPATH_JSON_DIR}/req.mcap' --encoding json; \
test $? -le 1 || exit 1; \
'${QPATH_NODE}' '${CMAKE_CURRENT_SOURCE_DIR}/mcap_check/dump_json_channels.mjs' '${QPATH_JSON_DIR}/req.mcap' > '${QPATH_JSON_DIR}/req.jsonl' || exit 1; \
'${QPATH_PYTHON3}' '${CMAKE_CURRENT_SOURCE_DIR}/mcap_check/validate_json_schema.py' --expect-null < '${QPATH_JSON_DIR}/req.jsonl' || exit $?; \
$<TARGET_FILE:pathsim> ${PROJECT_SOURCE_DIR}/paths/race_track.yaml --speed 8 --duration 5 -o '${QPATH_JSON_DIR}/sim.mcap' --encoding json > /dev/null 2>&1; \
'${QPATH_NODE}' '${CMAKE_CURRENT_SOURCE_DIR}/mcap_check/dump_json_channels.mjs' '${QPATH_JSON_DIR}/sim.mcap' > '${QPATH_JSON_DIR}/sim.jsonl' || exit 1; \
'${QPATH_PYTHON3}' '${CMAKE_CURRENT_SOURCE_DIR}/mcap_check/validate_json_schema.py' < '${QPATH_JSON_DIR}/sim.jsonl'")
else()
  add_test(NAME mcap_json_schema_check
           COMMAND sh -c "echo 'mcap_json_schema_check: node or python3 not found' >&2; exit 1")
endif()
