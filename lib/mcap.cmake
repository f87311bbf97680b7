# MCAP output (issue 5): the streaming writer, JSON messages, Foxglove types, the path and the
# pathsim log as MCAP, and the trajectory as a ROS 2 bag (CDR).
# zlib (crc32), libzstd and liblz4 are linked privately by lib/CMakeLists.txt.
target_sources(qpath PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/src/io/mcap_writer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/json_message.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/foxglove.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/ros2msg.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/foxglove_cdr.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/log_channels.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/path_mcap.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/sim_log_mcap.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/sim_log_cdr.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/flown_track.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/trajectory_ros2.cpp
)
# McapOptions::background_compression compresses chunks on a second thread (std::async).
find_package(Threads REQUIRED)
target_link_libraries(qpath PRIVATE Threads::Threads)
