# Real-time factor of pathsim: one race-track lap at 1 kHz, with and without the CSV log.
qpath_benchmark(bench_sim ${CMAKE_CURRENT_LIST_DIR}/bench_sim.cpp)
target_compile_definitions(bench_sim PRIVATE QPATH_SOURCE_DIR_BENCH="${PROJECT_SOURCE_DIR}")
