# libFuzzer targets (clang only: configure with CMAKE_CXX_COMPILER=clang++ and
# -DQPATH_BUILD_FUZZERS=ON; the library's parsers are then instrumented with
# -fsanitize=fuzzer-no-link, lib/CMakeLists.txt).
# Short runs: share/setup/fuzz.sh; long runs: build-fuzz/tests/fuzz/fuzz_script -max_total_time=3600
# build-san/fuzz/corpus_script (see share/doc/testing.md).
foreach(target script vehicle path_csv speed_profile repl flag_values)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE qpath)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
