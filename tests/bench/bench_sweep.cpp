// Many flights (issue target: 16 race-track flights in one sweep on 2 threads >= 3x faster than
// 16 pathsim processes one after another). Each benchmark flies the same 16 flights: the race
// track at 5 to 12.5 m/s in steps of 0.5, PCH on, the hummingbird, no log. BM_Sweep runs them with
// run_sweep on 1 and 2 threads; BM_Processes runs `pathsim paths/race_track.yaml --speed V -q`
// 16 times in a row (process start, compiling the path and flying, as a shell loop would).
// Counters: flights per second of wall time. Compare BM_Sweep/threads:2 with BM_Processes from
// the same run.
#include <spawn.h>
#include <sys/wait.h>

#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/path/path_generator.hpp"
#include "qpath/sim/sweep.hpp"

extern char** environ;

namespace {

constexpr int kFlights = 16;
const char* kSpeeds = "speed=5:12.5:0.5";

std::string race_track_file() {
  return std::string(QPATH_SOURCE_DIR_BENCH) + "/paths/race_track.yaml";
}

void BM_Sweep(benchmark::State& state) {
  // The path is compiled once per sweep, as pathsim --sweep does.
  const qpath::sim::Sweep sweep({qpath::sim::parse_sweep_axis(kSpeeds)});
  qpath::sim::SweepOptions options;
  options.threads = static_cast<unsigned>(state.range(0));
  for (auto _ : state) {
    const qpath::Path path = qpath::generate_path(qpath::load_script(race_track_file()));
    const auto result = qpath::sim::run_sweep(path, {{}}, sweep, {}, {}, options);
    benchmark::DoNotOptimize(result.summaries.back()->max_cross_track_m);
  }
  state.counters["flights_per_s"] = benchmark::Counter(
      kFlights * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// Runs a command and waits for it; false unless it exits 0.
bool run(std::vector<std::string> words) {
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  pid_t child = 0;
  if (::posix_spawn(&child, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return false;
  int status = 0;
  return ::waitpid(child, &status, 0) == child && WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

void BM_Processes(benchmark::State& state) {
  const std::string pathsim = std::string(QPATH_BINARY_DIR_BENCH) + "/apps/pathsim";
  for (auto _ : state) {
    for (int i = 0; i < kFlights; ++i) {
      if (!run({pathsim, race_track_file(), "--speed", fmt::format("{}", 5.0 + 0.5 * i), "-q"})) {
        state.SkipWithError("pathsim failed");
        return;
      }
    }
  }
  state.counters["flights_per_s"] = benchmark::Counter(
      kFlights * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_Sweep)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Processes)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
