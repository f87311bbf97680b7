# Benchmarks of the feasibility module (issue 3).
qpath_benchmark(bench_feasibility ${CMAKE_CURRENT_LIST_DIR}/bench_feasibility.cpp)
target_compile_definitions(bench_feasibility PRIVATE QPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
