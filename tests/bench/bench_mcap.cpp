// Speed of writing MCAP, per compression, against writing the path CSV of the same samples.
//   bench_mcap --benchmark_filter=Path   the race track at 1 mm steps (about 214 000 samples):
//                                        CSV, and MCAP with none / zstd / lz4 chunks; counters
//                                        give the file size and its ratio to the CSV's
//   bench_mcap --benchmark_filter=Raw    the writer alone on ready-made JSON messages
//   bench_mcap --benchmark_filter=Sim    one race-track lap of pathsim (12 m/s, 100 Hz log) with
//                                        the CSV log and with the MCAP log (CDR: zstd / lz4 /
//                                        none; JSON: zstd): rtf (simulated s per CPU s), file
//                                        size and ratio to CSV; the targets (issue 12): CDR zstd
//                                        <= 1.0x the CSV's time and <= 0.5x its bytes
// bytes_per_second is message data (the JSON text) written per second of process CPU time (both
// threads, with background compression), for MCAP; for CSV it is CSV text per second. The
// second argument of BM_PathMcap is McapOptions::background_compression. Files go to a
// temporary file in /tmp that is never committed.
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "qpath/io/csv/path_csv.hpp"
#include "qpath/io/csv/sim_log_csv.hpp"
#include "qpath/io/mcap/json_message.hpp"
#include "qpath/io/mcap/mcap_writer.hpp"
#include "qpath/io/mcap/path_mcap.hpp"
#include "qpath/io/mcap/sim_log_cdr.hpp"
#include "qpath/io/mcap/sim_log_mcap.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/path/path_generator.hpp"
#include "qpath/sim/simulator.hpp"

namespace {

const qpath::Path& race_track() {
  static const qpath::Path path = [] {
    qpath::GenerateOptions options;
    options.step_m = 0.001;
    return qpath::generate_path(
        qpath::load_script(std::string(QPATH_SOURCE_DIR) + "/paths/race_track.yaml"), options);
  }();
  return path;
}

const std::string kScratch = "/tmp/qpath_bench_mcap";

std::uintmax_t committed_size(const std::string& name,
                              const std::function<void(qpath::OutputFile&)>& write) {
  const std::string path = kScratch + "_" + name;
  {
    qpath::OutputFile out(path);
    write(out);
    out.commit();
  }
  const std::uintmax_t size = std::filesystem::file_size(path);
  std::filesystem::remove(path);
  return size;
}

std::uintmax_t csv_size() {
  static const std::uintmax_t size = committed_size(
      "csv", [](qpath::OutputFile& out) { qpath::write_path_csv(race_track(), out); });
  return size;
}

qpath::McapOptions options_for(int compression) {
  qpath::McapOptions options;
  options.compression = static_cast<qpath::McapCompression>(compression);
  return options;
}

void BM_PathCsv(benchmark::State& state) {
  const qpath::Path& path = race_track();
  for (auto _ : state) {
    qpath::OutputFile out(kScratch + "_csv_loop");
    qpath::write_path_csv(path, out);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * csv_size()));
  state.counters["file_MB"] = static_cast<double>(csv_size()) / 1e6;
  state.counters["samples"] = static_cast<double>(path.samples.size());
}
BENCHMARK(BM_PathCsv)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);

// Times writing the path as MCAP with options, then reports MB/s of message data, the file's
// size and its ratio to the CSV's (scratch names the files).
void measure_path_mcap(benchmark::State& state, const qpath::Path& path,
                       const qpath::McapOptions& options, const std::string& scratch) {
  for (auto _ : state) {
    qpath::OutputFile out(kScratch + "_" + scratch + "_loop");
    benchmark::DoNotOptimize(qpath::write_path_mcap(path, out, options));
  }
  std::uint64_t data_bytes = 0;
  const std::uintmax_t file = committed_size(scratch, [&](qpath::OutputFile& out) {
    data_bytes = qpath::write_path_mcap(path, out, options).message_data_bytes;
  });
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * data_bytes));
  state.counters["file_MB"] = static_cast<double>(file) / 1e6;
  state.counters["ratio_to_csv"] = static_cast<double>(file) / static_cast<double>(csv_size());
}

void BM_PathMcap(benchmark::State& state) {
  const qpath::Path& path = race_track();
  qpath::McapOptions options = options_for(static_cast<int>(state.range(0)));
  options.background_compression = state.range(1) != 0;
  state.SetLabel(std::string(qpath::mcap_compression_name(options.compression)) +
                 (options.background_compression ? "" : " inline"));
  measure_path_mcap(state, path, options, "mcap");
}
BENCHMARK(BM_PathMcap)
    ->Args({static_cast<int>(qpath::McapCompression::none), 1})
    ->Args({static_cast<int>(qpath::McapCompression::zstd), 1})
    ->Args({static_cast<int>(qpath::McapCompression::lz4), 1})
    ->Args({static_cast<int>(qpath::McapCompression::zstd), 0})
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

// zstd at other levels (the default is McapOptions{}.zstd_level).
void BM_PathMcapZstdLevel(benchmark::State& state) {
  const qpath::Path& path = race_track();
  qpath::McapOptions options;
  options.compression = qpath::McapCompression::zstd;
  options.zstd_level = static_cast<int>(state.range(0));
  measure_path_mcap(state, path, options, "level");
}
BENCHMARK(BM_PathMcapZstdLevel)
    ->Arg(-3)
    ->Arg(1)
    ->Arg(3)
    ->Arg(6)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

void BM_RawMcapWriter(benchmark::State& state) {
  const qpath::Path& path = race_track();
  const qpath::McapOptions options = options_for(static_cast<int>(state.range(0)));
  state.SetLabel(std::string(qpath::mcap_compression_name(options.compression)));
  std::vector<std::string> messages;
  qpath::JsonWriter json;
  for (std::size_t i = 0; i < path.samples.size(); i += 10) {
    json.clear();
    qpath::write_path_sample(json, path.samples[i]);
    messages.emplace_back(json.view());
  }
  std::uint64_t data_bytes = 0;
  std::uint64_t file_bytes = 0;
  for (auto _ : state) {
    qpath::OutputFile out(kScratch + "_raw_loop");
    qpath::McapWriter mcap(out, options);
    const std::uint16_t ch =
        qpath::add_json_channel(mcap, "/x", "qpath.PathSample", qpath::path_sample_schema());
    for (std::size_t i = 0; i < messages.size(); ++i) mcap.write_message(ch, i * 1000, messages[i]);
    mcap.finish();
    data_bytes = mcap.statistics().message_data_bytes;
    file_bytes = mcap.bytes_written();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * data_bytes));
  state.counters["file_over_data"] =
      static_cast<double>(file_bytes) / static_cast<double>(data_bytes);
}
BENCHMARK(BM_RawMcapWriter)
    ->Arg(static_cast<int>(qpath::McapCompression::none))
    ->Arg(static_cast<int>(qpath::McapCompression::zstd))
    ->Arg(static_cast<int>(qpath::McapCompression::lz4))
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

// One lap of the race track at the default 0.01 m step, 12 m/s commanded (as bench_sim).
const qpath::Path& sim_track() {
  static const qpath::Path path = qpath::generate_path(
      qpath::load_script(std::string(QPATH_SOURCE_DIR) + "/paths/race_track.yaml"));
  return path;
}

qpath::sim::SimConfig sim_lap() {
  qpath::sim::SimConfig config;
  config.speed = qpath::sim::ConstantSpeed{12.0};
  return config;
}

// The sim log's MCAP options: compression (an McapCompression) and encoding (a
// MessageEncoding), the benchmark's two arguments.
qpath::McapOptions sim_options(const benchmark::State& state) {
  qpath::McapOptions options = options_for(static_cast<int>(state.range(0)));
  options.message_encoding = static_cast<qpath::MessageEncoding>(state.range(1));
  return options;
}

// "csv" for a compression of -1, else e.g. "mcap cdr zstd".
std::string sim_label(const benchmark::State& state) {
  if (state.range(0) < 0) return "csv";
  const qpath::McapOptions o = sim_options(state);
  return fmt::format("mcap {} {}", qpath::message_encoding_name(o.message_encoding),
                     qpath::mcap_compression_name(o.compression));
}

// Flies the lap writing the log (CSV for a compression of -1) to out.
qpath::sim::SimSummary fly_lap(const benchmark::State& state, qpath::OutputFile& out) {
  qpath::SimLogFormat log;
  if (state.range(0) >= 0) log.mcap = sim_options(state);
  return qpath::simulate_with_log(sim_track(), qpath::Vehicle{}, sim_lap(), out, log);
}

void BM_SimLapLog(benchmark::State& state) {
  const int format = static_cast<int>(state.range(0));
  state.SetLabel(sim_label(state));
  double simulated = 0.0;
  for (auto _ : state) {
    qpath::OutputFile out(kScratch + "_sim_loop");
    simulated += fly_lap(state, out).duration_s;
  }
  static std::uintmax_t csv = 0;
  const std::uintmax_t file =
      committed_size("sim", [&](qpath::OutputFile& out) { fly_lap(state, out); });
  if (format < 0) csv = file;
  state.counters["rtf"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["file_MB"] = static_cast<double>(file) / 1e6;
  if (csv > 0)
    state.counters["ratio_to_csv"] = static_cast<double>(file) / static_cast<double>(csv);
}
// Arguments: compression (-1: the CSV log), encoding.
void sim_log_args(benchmark::internal::Benchmark* b) {
  const int cdr = static_cast<int>(qpath::MessageEncoding::cdr);
  const int json = static_cast<int>(qpath::MessageEncoding::json);
  b->Args({-1, cdr});
  for (qpath::McapCompression c :
       {qpath::McapCompression::zstd, qpath::McapCompression::lz4, qpath::McapCompression::none}) {
    b->Args({static_cast<int>(c), cdr});
  }
  b->Args({static_cast<int>(qpath::McapCompression::zstd), json});
}
BENCHMARK(BM_SimLapLog)
    ->Apply(sim_log_args)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
// The same in wall-clock time, what a user waits for: chunks are compressed on a second thread
// while the flight goes on (McapOptions::background_compression).
BENCHMARK(BM_SimLapLog)
    ->Name("BM_SimLapLogWall")
    ->Apply(sim_log_args)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// Wall and process CPU time now [s].
std::pair<double, double> clocks() {
  timespec cpu{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &cpu);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  return {wall, static_cast<double>(cpu.tv_sec) + 1e-9 * static_cast<double>(cpu.tv_nsec)};
}

// The MCAP lap against the CSV lap, paired: every iteration flies both, one after the other, so
// that the shared machine's load drifts alike for both; counters wall_ratio and cpu_ratio are
// the MCAP's time over the CSV's (the target of issue 12: <= 1.0 for CDR zstd).
void BM_SimLapLogVsCsv(benchmark::State& state) {
  state.SetLabel(sim_label(state));
  qpath::SimLogFormat mcap;
  mcap.mcap = sim_options(state);
  double wall[2] = {0.0, 0.0}, cpu[2] = {0.0, 0.0};
  for (auto _ : state) {
    for (int i = 0; i < 2; ++i) {
      const auto [w0, c0] = clocks();
      qpath::OutputFile out(kScratch + "_pair_loop");
      qpath::simulate_with_log(sim_track(), qpath::Vehicle{}, sim_lap(), out,
                               i == 0 ? qpath::SimLogFormat{} : mcap);
      const auto [w1, c1] = clocks();
      wall[i] += w1 - w0;
      cpu[i] += c1 - c0;
    }
  }
  state.counters["wall_ratio"] = wall[1] / wall[0];
  state.counters["cpu_ratio"] = cpu[1] / cpu[0];
}
BENCHMARK(BM_SimLapLogVsCsv)
    ->Args({static_cast<int>(qpath::McapCompression::zstd),
            static_cast<int>(qpath::MessageEncoding::cdr)})
    ->Args({static_cast<int>(qpath::McapCompression::lz4),
            static_cast<int>(qpath::MessageEncoding::cdr)})
    ->Args({static_cast<int>(qpath::McapCompression::zstd),
            static_cast<int>(qpath::MessageEncoding::json)})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// Writes the samples with a sim log Writer; returns the message data written [bytes].
template <class Writer>
std::uint64_t write_log(qpath::OutputFile& out, const std::vector<qpath::sim::SimSample>& samples,
                        const qpath::McapOptions& options) {
  Writer log(out, sim_track(), options);
  for (const auto& s : samples) log.write(s);
  log.finish();
  return log.statistics().message_data_bytes;
}

// The log writing alone for the lap's samples (recorded once): log data per CPU second.
void BM_SimLogMcapWrite(benchmark::State& state) {
  static const std::vector<qpath::sim::SimSample> samples = [] {
    std::vector<qpath::sim::SimSample> out;
    qpath::sim::simulate(sim_track(), qpath::Vehicle{}, sim_lap(),
                         [&](const qpath::sim::SimSample& s) { out.push_back(s); });
    return out;
  }();
  const int format = static_cast<int>(state.range(0));
  std::uint64_t data_bytes = 0;
  for (auto _ : state) {
    qpath::OutputFile out(kScratch + "_simw_loop");
    if (format < 0) {
      qpath::SimLogCsvWriter log(out);
      for (const auto& s : samples) log.write(s);
      log.finish();
      data_bytes = out.bytes_written();
    } else if (sim_options(state).message_encoding == qpath::MessageEncoding::cdr) {
      data_bytes = write_log<qpath::SimLogCdrWriter>(out, samples, sim_options(state));
    } else {
      data_bytes = write_log<qpath::SimLogMcapWriter>(out, samples, sim_options(state));
    }
  }
  state.SetLabel(sim_label(state));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * data_bytes));
  state.counters["rows"] = static_cast<double>(samples.size());
}
BENCHMARK(BM_SimLogMcapWrite)
    ->Apply(sim_log_args)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
