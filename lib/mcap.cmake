# MCAP output (issue 5): the streaming writer, JSON messages, Foxglove types, the path and the
# pathsim log as MCAP, and the trajectory as a ROS 2 bag (CDR).
# zlib (crc32), libzstd and liblz4 are linked privately by lib/CMakeLists.txt.
target_sources(qpath PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/src/io/mcap/mcap_writer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/mcap/json_message.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/mcap/foxglove.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/mcap/ros2msg.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/mcap/foxglove_cdr.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/mcap/log_channels.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/mcap/path_mcap.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/mcap/sim_log_mcap.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/mcap/sim_log_cdr.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/mcap/flown_track.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/io/mcap/trajectory_ros2.cpp
)
# McapOptions::background_compression compresses chunks on a second thread (std::async).
find_package(Threads REQUIRED)
target_link_libraries(qpath PRIVATE Threads::Threads)
