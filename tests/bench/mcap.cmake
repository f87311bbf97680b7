# MCAP writing speed per compression and size against CSV (issue 5).
qpath_benchmark(bench_mcap bench_mcap.cpp)
target_compile_definitions(bench_mcap PRIVATE QPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
