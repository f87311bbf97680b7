# The qpath library: all of the logic. Pure computation (path, feasibility, dynamics) and I/O
# (YAML, CSV, MCAP) live in separate files; the apps are thin mains over this.
add_library(qpath
  src/source_location.cpp
  src/script.cpp
  src/curvature_filter.cpp
  src/path.cpp
  src/frame_integration.cpp
  src/command_geometry.cpp
  src/path_generator.cpp
  src/path_closure.cpp
  src/path_constraints.cpp
  src/path_solver.cpp
  src/path_summary.cpp
  src/design_session.cpp
  src/io/script_yaml.cpp
  src/io/output_file.cpp
  src/io/path_csv.cpp
  src/io/path_input.cpp
)
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/qpath/version.hpp @ONLY)
target_include_directories(qpath PUBLIC include ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(qpath
  PUBLIC Eigen3::Eigen fmt::fmt
  PRIVATE yaml-cpp Ceres::ceres ZLIB::ZLIB PkgConfig::ZSTD PkgConfig::LZ4)

# Each module lists its own sources (one file per module, so that work on modules stays apart).
include(${CMAKE_CURRENT_SOURCE_DIR}/feasibility.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/mcap.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/mission.cmake)
