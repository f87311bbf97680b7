cmake_minimum_required(VERSION 3.25)
project(qpath VERSION 0.1.0 LANGUAGES CXX)

# qpath: path generation, feasibility checks and closed-loop simulation for multirotors.
# All dependencies come from Debian 12 packages (see share/setup/install-deps.sh).

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(QPATH_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
# libqpath.so by default (other projects link it; the tools and tests too); OFF: libqpath.a.
option(BUILD_SHARED_LIBS "Build libqpath as a shared library" ON)
option(QPATH_BUILD_TESTS "Build the Catch2 tests" ON)
option(QPATH_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(QPATH_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
# Sanitizers for the whole tree, e.g. "address,undefined" (share/setup/sanitize.sh).
set(QPATH_SANITIZE "" CACHE STRING "Sanitizers to build everything with (-fsanitize=...)")
# E.g. "-O1;-g0" (sanitize.sh: the tests' own code needs neither -O3 nor line tables there).
set(QPATH_TEST_COMPILE_OPTIONS "" CACHE STRING "Compile options added to the test programs")

add_compile_options(-Wall -Wextra)
if(QPATH_SANITIZE)
  add_compile_options(-fsanitize=${QPATH_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${QPATH_SANITIZE})
endif()
if(QPATH_WARNINGS_AS_ERRORS)
  add_compile_options(-Werror)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(Ceres REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)

include(GNUInstallDirs)
# Installed tools find libqpath relative to themselves (a moved prefix keeps working).
file(RELATIVE_PATH QPATH_BIN_TO_LIB ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set(CMAKE_INSTALL_RPATH "$ORIGIN/${QPATH_BIN_TO_LIB}")

add_subdirectory(lib)
add_subdirectory(apps)

if(QPATH_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 2 REQUIRED)
  add_subdirectory(tests)
endif()
if(QPATH_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

# cpack -G DEB in the build folder: a Debian package of the tools, library and share/qpath.
include(${PROJECT_SOURCE_DIR}/apps/package.cmake)
