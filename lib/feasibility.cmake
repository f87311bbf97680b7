# Feasibility module (issue 3): vehicle files, pathcheck's checks, design velocity, speed
# profile, the curvature fit, and the design pipeline (solve and fit).
target_sources(qpath PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/src/io/yaml/yaml_fields.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/yaml/vehicle_yaml.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/feasibility/feasibility.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/feasibility/streamed_check.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/feasibility/design_velocity.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/feasibility/speed_profile.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/feasibility/jerk_limit.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/feasibility/curvature_fit.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/feasibility/path_design.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/csv/feasibility_csv.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/mcap/feasibility_mcap.cpp
)
