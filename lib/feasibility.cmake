# Feasibility module (issue 3): vehicle files, pathcheck's checks, design velocity, speed
# profile, the curvature fit, and the design pipeline (solve and fit).
target_sources(qpath PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/src/io/yaml_fields.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/vehicle_yaml.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/feasibility.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/design_velocity.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/speed_profile.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/jerk_limit.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/curvature_fit.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/path_design.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/feasibility_csv.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/feasibility_mcap.cpp
)
