# The qpath library: all of the logic. Pure computation (path, feasibility, dynamics) and I/O
# (YAML, CSV, MCAP) live in separate files; the apps are thin mains over this.
include(GNUInstallDirs)
add_library(qpath
  src/source_location.cpp
  src/large_buffer.cpp
  src/path/script.cpp
  src/path/curvature_filter.cpp
  src/path/path.cpp
  src/path/frame_integration.cpp
  src/path/command_geometry.cpp
  src/path/path_generator.cpp
  src/path/path_closure.cpp
  src/path/path_constraints.cpp
  src/path/path_solver.cpp
  src/path/path_summary.cpp
  src/path/design_session.cpp
  src/io/yaml/script_yaml.cpp
  src/io/output_file.cpp
  src/io/csv/path_csv.cpp
  src/io/path_input.cpp
)
add_library(qpath::qpath ALIAS qpath)
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/qpath/version.hpp @ONLY)
target_include_directories(qpath
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)  # the library's private headers, e.g. io/yaml_fields.hpp
# The public headers need Eigen and fmt only; the rest is the library's own business.
target_link_libraries(qpath
  PUBLIC Eigen3::Eigen fmt::fmt
  PRIVATE yaml-cpp Ceres::ceres ZLIB::ZLIB PkgConfig::ZSTD PkgConfig::LZ4)
# libqpath.so.0 -> libqpath.so.0.1.0; calls inside the library bind inside it (no PLT, no
# interposition), as fast as the static library's.
set_target_properties(qpath PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                                       EXPORT_NAME qpath)
if(BUILD_SHARED_LIBS)
  target_compile_options(qpath PRIVATE -fno-semantic-interposition)
  target_link_options(qpath PRIVATE -Wl,-Bsymbolic-functions)
endif()

# Each module lists its own sources (one file per module, so that work on modules stays apart).
include(${CMAKE_CURRENT_SOURCE_DIR}/feasibility.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/mcap.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/mission.cmake)
# cmake --install: the library, its headers, the CMake package and qpath.pc.
include(${CMAKE_CURRENT_SOURCE_DIR}/install.cmake)
# The Python bindings.
include(${CMAKE_CURRENT_SOURCE_DIR}/python.cmake)

if(QPATH_BUILD_FUZZERS)
  # libFuzzer's coverage (edges and comparisons) in the parsers the fuzzers feed (tests/fuzz, whose
  # own mains have it too). Not in the rest: path generation, the solver, the simulation, where it
  # doubled the time of the sanitizer tests that run them (and the fuzzers still run that code,
  # under ASan and UBSan, only without its coverage guiding them).
  set_source_files_properties(
    src/io/yaml/script_yaml.cpp src/io/yaml/vehicle_yaml.cpp src/io/yaml/yaml_fields.cpp
    src/io/csv/path_csv.cpp src/io/csv/feasibility_csv.cpp src/io/mission_qgc.cpp
    src/path/script.cpp src/path/design_session.cpp
    src/sim/hedging.cpp src/sim/speed_schedule.cpp src/sim/sweep.cpp src/sim/wind_spec.cpp
    src/sim/yaw.cpp
    PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
endif()
