# Closed-loop simulation (pathsim): plant, rate loop, wind, NDI controller, reference model, PCH;
# and the trajectory in time with its flatness feed-forward (pathcheck --trajectory).
target_sources(qpath PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/src/sim/plant.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/sim/rate_loop.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/sim/wind.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/sim/dryden.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/sim/wind_spec.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/sim/speed_schedule.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/sim/speed_preview.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/sim/reference_model.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/sim/ndi_controller.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/sim/hedging.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/sim/wind_estimator.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/sim/yaw.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/sim/path_projection.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/sim/simulator.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/sim/sweep.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/sim/envelope.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/csv/sweep_csv.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/csv/sim_log_csv.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/flight/heading_bridge.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/flight/trajectory.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/csv/trajectory_csv.cpp
)
