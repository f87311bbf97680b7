// Speed of writing MCAP, per compression, against writing the path CSV of the same samples.
//   bench_mcap --benchmark_filter=Path   the race track at 1 mm steps (about 214 000 samples):
//                                        CSV, and MCAP with none / zstd / lz4 chunks; counters
//                                        give the file size and its ratio to the CSV's
//   bench_mcap --benchmark_filter=Raw    the writer alone on ready-made JSON messages
// bytes_per_second is message data (the JSON text) written per second of process CPU time (both
// threads, with background compression), for MCAP; for CSV it is CSV text per second. The
// second argument of BM_PathMcap is McapOptions::background_compression. Files go to a
// temporary file in /tmp that is never committed.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "qpath/io/json_message.hpp"
#include "qpath/io/mcap_writer.hpp"
#include "qpath/io/path_csv.hpp"
#include "qpath/io/path_mcap.hpp"
#include "qpath/io/script_yaml.hpp"
#include "qpath/path_generator.hpp"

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

void BM_PathMcap(benchmark::State& state) {
  const qpath::Path& path = race_track();
  qpath::McapOptions options = options_for(static_cast<int>(state.range(0)));
  options.background_compression = state.range(1) != 0;
  state.SetLabel(std::string(qpath::mcap_compression_name(options.compression)) +
                 (options.background_compression ? "" : " inline"));
  for (auto _ : state) {
    qpath::OutputFile out(kScratch + "_mcap_loop");
    benchmark::DoNotOptimize(qpath::write_path_mcap(path, out, options));
  }
  std::uint64_t data_bytes = 0;
  const std::uintmax_t file = committed_size("mcap", [&](qpath::OutputFile& out) {
    data_bytes = qpath::write_path_mcap(path, out, options).message_data_bytes;
  });
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * data_bytes));
  state.counters["file_MB"] = static_cast<double>(file) / 1e6;
  state.counters["ratio_to_csv"] = static_cast<double>(file) / static_cast<double>(csv_size());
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
  for (auto _ : state) {
    qpath::OutputFile out(kScratch + "_level_loop");
    benchmark::DoNotOptimize(qpath::write_path_mcap(path, out, options));
  }
  std::uint64_t data_bytes = 0;
  const std::uintmax_t file = committed_size("level", [&](qpath::OutputFile& out) {
    data_bytes = qpath::write_path_mcap(path, out, options).message_data_bytes;
  });
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * data_bytes));
  state.counters["file_MB"] = static_cast<double>(file) / 1e6;
  state.counters["ratio_to_csv"] = static_cast<double>(file) / static_cast<double>(csv_size());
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
    qpath::write_path_sample_json(json, path.samples[i]);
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

}  // namespace

BENCHMARK_MAIN();
