# Real-time factor of pathsim: one race-track lap at 1 kHz, with and without the CSV log.
qpath_benchmark(bench_sim ${CMAKE_CURRENT_LIST_DIR}/bench_sim.cpp)
target_compile_definitions(bench_sim PRIVATE QPATH_SOURCE_DIR_BENCH="${PROJECT_SOURCE_DIR}")
# Sweeps: 16 race-track flights in one process on 1 and 2 threads, against 16 pathsim processes.
qpath_benchmark(bench_sweep ${CMAKE_CURRENT_LIST_DIR}/bench_sweep.cpp)
target_compile_definitions(bench_sweep PRIVATE QPATH_SOURCE_DIR_BENCH="${PROJECT_SOURCE_DIR}"
                                               QPATH_BINARY_DIR_BENCH="${PROJECT_BINARY_DIR}")
