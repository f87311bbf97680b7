// Real-time factor of pathsim: one lap of the race track (12 m/s commanded, PCH on, hummingbird)
// at the default 1 kHz plant / 500 Hz controller, with the CSV log written to a file (100 Hz and
// 1 kHz rows) and without logging. The counter "rtf" is simulated seconds per CPU second (Google
// Benchmark's rate counters use CPU time), the file's commit excluded; "commit_ms" is the wall
// time of that commit.
#include <chrono>
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include "qpath/io/csv/sim_log_csv.hpp"
#include "qpath/io/output_file.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/path/path_generator.hpp"
#include "qpath/sim/simulator.hpp"

namespace {

const qpath::Path& race_track() {
  static const qpath::Path path = qpath::generate_path(
      qpath::load_script(std::string(QPATH_SOURCE_DIR_BENCH) + "/paths/race_track.yaml"));
  return path;
}

qpath::sim::SimConfig lap_config() {
  qpath::sim::SimConfig config;
  config.speed = qpath::sim::ConstantSpeed{12.0};
  return config;
}

void BM_RaceTrackLap_NoLog(benchmark::State& state) {
  const qpath::Vehicle vehicle;
  const auto config = lap_config();
  double simulated = 0.0;
  for (auto _ : state) {
    const auto summary = qpath::sim::simulate(race_track(), vehicle, config);
    simulated += summary.duration_s;
    benchmark::DoNotOptimize(summary.max_cross_track_m);
  }
  state.counters["rtf"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

void BM_RaceTrackLap_CsvLog(benchmark::State& state) {
  const qpath::Vehicle vehicle;
  auto config = lap_config();
  config.log_rate_hz = static_cast<double>(state.range(0));
  const std::string file =
      (std::filesystem::temp_directory_path() / "qpath_bench_sim_log.csv").string();
  double simulated = 0.0, commit_s = 0.0;
  for (auto _ : state) {
    qpath::OutputFile out(file);
    qpath::SimLogCsvWriter log(out);
    const auto summary = qpath::sim::simulate(
        race_track(), vehicle, config, [&](const qpath::sim::SimSample& s) { log.write(s); });
    log.finish();
    // The commit (flush, fsync, rename over the previous lap's file, which frees its pages) is
    // timed apart: its CPU time is the kernel's, and the target excludes it.
    state.PauseTiming();
    const auto start = std::chrono::steady_clock::now();
    out.commit();
    commit_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    state.ResumeTiming();
    simulated += summary.duration_s;
  }
  std::filesystem::remove(file);
  state.counters["rtf"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  // Wall time of OutputFile::commit per lap (mostly fsync), to tell it apart from the work.
  state.counters["commit_ms"] =
      benchmark::Counter(1e3 * commit_s / static_cast<double>(state.iterations()));
}

}  // namespace

BENCHMARK(BM_RaceTrackLap_NoLog)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RaceTrackLap_CsvLog)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
