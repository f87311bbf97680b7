# Google Benchmark programs: speed targets live here, never in timed unit tests.
find_package(benchmark REQUIRED)

function(qpath_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE qpath benchmark::benchmark)
endfunction()

qpath_benchmark(bench_path bench_path.cpp)
qpath_benchmark(bench_memory bench_memory.cpp)
target_compile_definitions(bench_memory PRIVATE QPATH_BINARY_DIR_BENCH="${PROJECT_BINARY_DIR}")
qpath_benchmark(bench_solver bench_solver.cpp)
target_compile_definitions(bench_solver PRIVATE QPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

include(${CMAKE_CURRENT_SOURCE_DIR}/feasibility.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/mcap.cmake OPTIONAL)
