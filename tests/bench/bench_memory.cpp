// Memory held per path sample by the tools (issue targets: <= 64 B for pathc, <= 96 B for
// pathcheck): their peak resident size on a 10 km course (1e6 samples) less that on a 100 m one,
// over the difference of samples. A program of its own: a child's peak resident size includes
// that of the process that starts it, so this one holds no paths while the tools run.
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/path/path_generator.hpp"

extern char** environ;

namespace {

// The peak resident size of a run of the command [KiB]; -1 if it failed (exit code above 1).
long peak_kib(std::vector<std::string> words) {
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  pid_t child = 0;
  if (::posix_spawn(&child, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  struct rusage usage {};
  if (::wait4(child, &status, 0, &usage) != child || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status) <= 1 ? usage.ru_maxrss : -1;
}

// A script file of bench_path's level course: 60 m straights and 90 deg turns of 15 m radius
// with 3 m ramps, at 1 cm, about length_m long.
std::string course_file(double length_m) {
  const std::string file = (std::filesystem::temp_directory_path() /
                            ("qpath_bench_course_" + std::to_string(::getpid()) + "_" +
                             std::to_string(static_cast<long>(length_m)) + ".yaml"))
                               .string();
  std::FILE* f = std::fopen(file.c_str(), "w");
  std::fputs("name: course\ndefaults: {radius_m: 15, ramp_m: 3}\ncommands:\n", f);
  const double turn_m = (M_PI / 2.0) * 15.0;
  for (double l = 0.0; l < length_m; l += 60.0 + turn_m) {
    std::fputs("  - straight: {length_m: 60}\n  - turn: {angle_deg: 90}\n", f);
  }
  std::fclose(f);
  return file;
}

void BM_MemoryPerSample(benchmark::State& state, const char* tool) {
  const std::string binary = std::string(QPATH_BINARY_DIR_BENCH) + "/apps/" + tool;
  const std::string small = course_file(100.0), large = course_file(10'000.0);
  const auto run = [&](const std::string& file) {
    return std::string(tool) == "pathc"
               ? peak_kib({binary, file, "-q", "-o", "/dev/null"})
               : peak_kib({binary, file, "--speed", "5", "-q", "-o", "/dev/null"});
  };
  double bytes_per_sample = 0.0;
  for (auto _ : state) {
    const long a = run(small), b = run(large);
    if (a < 0 || b < 0) {
      state.SkipWithError("the tool failed");
      break;
    }
    bytes_per_sample = static_cast<double>(b - a) * 1024.0;
  }
  // (Counted after the runs: a child's peak includes this process's peak at its start.)
  const double samples =
      static_cast<double>(qpath::generate_path(qpath::load_script(large)).samples.size() -
                          qpath::generate_path(qpath::load_script(small)).samples.size());
  state.counters["B_per_sample"] = bytes_per_sample / samples;
  std::filesystem::remove(small);
  std::filesystem::remove(large);
}
BENCHMARK_CAPTURE(BM_MemoryPerSample, pathc, "pathc")->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_MemoryPerSample, pathcheck, "pathcheck")
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
