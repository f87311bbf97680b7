// Solving a path (issue targets: the 5-gate closed course <= 200 ms, with the fit at 7 m/s
// <= 1 s). Wall time, and the CPU time of the whole process: the Jacobian's probes run on the
// threads given as the argument (0: every core). Run: build/tests/bench/bench_solver
#include <benchmark/benchmark.h>

#include "qpath/feasibility/path_design.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/path/path_solver.hpp"

namespace {

qpath::Script example(const char* name) {
  return qpath::load_script(std::string(QPATH_SOURCE_DIR) + "/paths/" + name);
}

void solve(benchmark::State& state, const char* name) {
  const qpath::Script script = example(name);
  qpath::SolveOptions options;
  options.threads = static_cast<unsigned>(state.range(0));
  int paths = 0;
  for (auto _ : state) {
    const qpath::SolveReport r = qpath::solve_path(script, options);
    benchmark::DoNotOptimize(r.solved);
    paths = r.path_evaluations;
    if (!r.solved) state.SkipWithError("not solved");
  }
  state.counters["paths"] = paths;
}

void solve_and_fit(benchmark::State& state, const char* name, double speed_mps) {
  const qpath::Script script = example(name);
  qpath::FitTarget fit;
  fit.options.speed_mps = speed_mps;
  for (auto _ : state) {
    const qpath::DesignResult r = qpath::design_path(script, {}, fit);
    benchmark::DoNotOptimize(r.script);
    state.counters["rounds"] = r.rounds;
    state.counters["ok"] = r.ok() ? 1 : 0;
  }
}

}  // namespace

BENCHMARK_CAPTURE(solve, figure_eight_free, "figure_eight_free.yaml")
    ->ArgName("threads")
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK_CAPTURE(solve, gate_course, "gate_course.yaml")
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK_CAPTURE(solve_and_fit, figure_eight_free_8mps, "figure_eight_free.yaml", 8.0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK_CAPTURE(solve_and_fit, gate_course_7mps, "gate_course.yaml", 7.0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

BENCHMARK_MAIN();
