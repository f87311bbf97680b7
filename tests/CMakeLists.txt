# Catch2 v2 tests, registered with ctest one test case at a time.
include(Catch)

add_library(qpath_catch_main OBJECT catch_main.cpp)
target_link_libraries(qpath_catch_main PUBLIC Catch2::Catch2)
# (Catch2's runner, the longest compile of the tests, needs no -O3: -O1 took half the time.)
target_compile_options(qpath_catch_main PRIVATE -O1)

# The test programs' compile definitions: where the checkout and the build are.
set(QPATH_TEST_DEFINITIONS
    QPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" QPATH_BINARY_DIR="${PROJECT_BINARY_DIR}")

# One precompiled header for every test program: Catch2, the standard library and the library's
# most used headers (with Eigen and fmt) parsed once, not once a test (that was a third of a
# test's compile time with g++, less with clang's sanitizers). Built with the tests' own flags and definitions, as reuse needs; the
# tests' own #includes stay complete without it.
add_library(qpath_test_pch OBJECT test_pch.cpp)
target_link_libraries(qpath_test_pch PRIVATE qpath Catch2::Catch2)
target_compile_definitions(qpath_test_pch PRIVATE ${QPATH_TEST_DEFINITIONS})
target_compile_options(qpath_test_pch PRIVATE ${QPATH_TEST_COMPILE_OPTIONS})
target_precompile_headers(qpath_test_pch PRIVATE
  <catch2/catch.hpp> <algorithm> <cmath> <filesystem> <random> <string> <vector>
  <fmt/format.h> <qpath/io/yaml/script_yaml.hpp> <qpath/path/path_generator.hpp>)

# qpath_test(NAME SOURCES...): a test program linked against the library.
function(qpath_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE qpath qpath_catch_main Catch2::Catch2)
  target_compile_definitions(${name} PRIVATE ${QPATH_TEST_DEFINITIONS})
  target_compile_options(${name} PRIVATE ${QPATH_TEST_COMPILE_OPTIONS})
  target_precompile_headers(${name} REUSE_FROM qpath_test_pch)
  catch_discover_tests(${name} TEST_PREFIX "${name}: ")
endfunction()

qpath_test(test_curvature_filter test_curvature_filter.cpp)
qpath_test(test_path_generator test_path_generator.cpp)
qpath_test(test_large_buffer test_large_buffer.cpp)
qpath_test(test_exact_geometry test_exact_geometry.cpp)
qpath_test(test_quaternion_arithmetic test_quaternion_arithmetic.cpp)
qpath_test(test_rounding test_rounding.cpp)
qpath_test(test_script_yaml test_script_yaml.cpp)
qpath_test(test_path_csv test_path_csv.cpp)
qpath_test(test_pathc_cli test_pathc_cli.cpp)
qpath_test(test_output_file test_output_file.cpp)
qpath_test(test_design_session test_design_session.cpp)
qpath_test(test_pathc_interactive test_pathc_interactive.cpp)
qpath_test(test_progress test_progress.cpp)
qpath_test(test_cli_conventions test_cli_conventions.cpp)
qpath_test(test_path_solver test_path_solver.cpp)

# Each module's own tests (one file per module, so that work on modules stays apart).
include(${CMAKE_CURRENT_SOURCE_DIR}/feasibility.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/mcap.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/mission.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/docs.cmake OPTIONAL)

if(QPATH_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# cmake --install into a temporary, then moved, prefix; a find_package and a pkg-config consumer
# built against it; the installed tools run from it (tests/install/check_install.sh).
add_test(NAME install_and_consume
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})

# share/cluster/sweep.sbatch as an array job on a single-node Slurm the test starts on its own
# (skipped, exit 77, without Slurm or root: share/setup/install-deps.sh --test installs it).
add_test(NAME slurm_array_check
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster/check_slurm.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_array_check PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The Python module (lib/python.cmake): pytest of tests/python, and the notebook-style example
# share/python/fly_race_track.py drawing its figure (matplotlib, Agg).
if(TARGET qpath_python)
  set(QPATH_PYTHON_ENV "PYTHONPATH=${PROJECT_BINARY_DIR}/lib/python"
                       "QPATH_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "MPLBACKEND=Agg"
                       "QPATH_PATHCHECK=$<TARGET_FILE:pathcheck>" "QPATH_PATHC=$<TARGET_FILE:pathc>"
                       "QPATH_PATHSIM=$<TARGET_FILE:pathsim>")
  add_test(NAME python_bindings
           COMMAND ${QPATH_PYTHON} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
  add_test(NAME python_example
           COMMAND sh -c "d=$(mktemp -d) && '${QPATH_PYTHON}' '${PROJECT_SOURCE_DIR}/share/python/fly_race_track.py' \"$d\" && test -s \"$d/race_track_python.png\"; rc=$?; rm -rf \"$d\"; exit $rc")
  set_tests_properties(python_bindings python_example PROPERTIES ENVIRONMENT "${QPATH_PYTHON_ENV}")
endif()

# The three longest tests (60, 28 and 15 s) start first, so that ctest -j does not end on one
# of them alone (without timings of an earlier run, ctest starts tests by this cost).
foreach(test python_bindings install_and_consume slurm_array_check)
  if(TEST ${test})
    set_tests_properties(${test} PROPERTIES COST 1000)
  endif()
endforeach()
