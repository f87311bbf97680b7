// Speed of path generation and of writing the path CSV.
//   bench_path --benchmark_filter=Generate   samples per second, and growth with the length
//   bench_path --benchmark_filter=Csv        MB/s of CSV written (to /dev/null)
//   bench_path --benchmark_filter=ToChars    MB/s of std::to_chars on the same numbers (yardstick)
#include <benchmark/benchmark.h>

#include <fcntl.h>
#include <unistd.h>
#include <charconv>
#include <cstdio>
#include <span>
#include <vector>

#include "qpath/io/csv/path_csv.hpp"
#include "qpath/path/path_generator.hpp"

namespace {

// A level course of the given length: repeated 60 m straights and 90 deg turns of 15 m radius
// with 3 m clothoid ramps, at the default step of 1 cm.
qpath::Script course(double length_m) {
  qpath::Script script;
  script.defaults.kmax_1pm = 1.0 / 15.0;
  script.defaults.ramp_m = 3.0;
  const double turn_m = (M_PI / 2.0) * 15.0;
  for (double l = 0.0; l < length_m; l += 60.0 + turn_m) {
    script.commands.push_back({qpath::Straight{60.0}, {}, {}, {}});
    script.commands.push_back({qpath::Turn{90.0, Eigen::Vector3d::UnitZ()}, {}, {}, {}});
  }
  return script;
}

void BM_GeneratePath(benchmark::State& state) {
  const double length_m = static_cast<double>(state.range(0)) * 0.01;
  const qpath::Script script = course(length_m);
  std::size_t samples = 0;
  for (auto _ : state) {
    const qpath::Path path = qpath::generate_path(script);
    samples = path.samples.size();
    benchmark::DoNotOptimize(path.samples.back().r_N);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * samples));
  state.SetComplexityN(static_cast<int64_t>(samples));
  state.counters["samples"] = static_cast<double>(samples);
}
BENCHMARK(BM_GeneratePath)
    ->Arg(100'000)
    ->Arg(1'000'000)
    ->Arg(10'000'000)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);

// The same courses streamed, as pathc -o CSV generates them: chunks of samples handed on (here
// only looked at), no path held, no fresh memory to touch.
void BM_GeneratePathStreamed(benchmark::State& state) {
  const double length_m = static_cast<double>(state.range(0)) * 0.01;
  const qpath::Script script = course(length_m);
  std::size_t samples = 0;
  for (auto _ : state) {
    samples = 0;
    double last_x = 0.0;
    qpath::generate_path_streamed(script, {}, [&](std::span<const qpath::PathSample> chunk) {
      samples += chunk.size();
      last_x = chunk.back().r_N.x();
    });
    benchmark::DoNotOptimize(last_x);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * samples));
  state.counters["samples"] = static_cast<double>(samples);
}
BENCHMARK(BM_GeneratePathStreamed)
    ->Arg(100'000)
    ->Arg(1'000'000)
    ->Arg(10'000'000)
    ->Unit(benchmark::kMillisecond);

void BM_WritePathCsv(benchmark::State& state) {
  const qpath::Path path = qpath::generate_path(course(10'000.0));  // 10 km, 1e6 samples
  // Standard output goes to /dev/null while timing, and back for the report.
  std::fflush(stdout);
  const int saved_stdout = ::dup(1);
  const int null_fd = ::open("/dev/null", O_WRONLY);
  ::dup2(null_fd, 1);
  std::size_t bytes = 0;
  for (auto _ : state) {
    qpath::OutputFile out("-");
    qpath::write_path_csv(path, out);
    out.commit();
    bytes = out.bytes_written();
  }
  std::fflush(stdout);
  ::dup2(saved_stdout, 1);
  ::close(saved_stdout);
  ::close(null_fd);
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes));
  state.counters["MB_per_pass"] = static_cast<double>(bytes) / 1e6;
}
BENCHMARK(BM_WritePathCsv)->Unit(benchmark::kMillisecond);

// The yardstick of BM_WritePathCsv: the same numbers of the same path formatted with
// std::to_chars (shortest round trip) into a buffer, separators included, nothing written out.
// Issue target: the CSV at >= 0.6 of this rate, both measured in the same run.
void BM_ToCharsSameNumbers(benchmark::State& state) {
  const qpath::Path path = qpath::generate_path(course(10'000.0));
  std::vector<char> buffer(1 << 20);
  std::size_t bytes = 0;
  for (auto _ : state) {
    bytes = 0;
    char* p = buffer.data();
    for (const qpath::PathSample& s : path.samples) {
      for (const double v : qpath::path_row(s)) {
        p = std::to_chars(p, buffer.data() + buffer.size(), v).ptr;
        *p++ = ',';
      }
      if (p - buffer.data() > static_cast<std::ptrdiff_t>(buffer.size()) - 1024) {
        bytes += static_cast<std::size_t>(p - buffer.data());
        benchmark::DoNotOptimize(buffer.data());
        p = buffer.data();
      }
    }
    bytes += static_cast<std::size_t>(p - buffer.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes));
}
BENCHMARK(BM_ToCharsSameNumbers)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
