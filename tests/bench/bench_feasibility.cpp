// Speed of the feasibility module (issue 3 targets: race-track --vmax <= 20 ms, fit <= 100 ms)
// and its growth with the number of commands.
#include <benchmark/benchmark.h>

#include <string>

#include "qpath/feasibility/curvature_fit.hpp"
#include "qpath/feasibility/design_velocity.hpp"
#include "qpath/feasibility/speed_profile.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/io/yaml/vehicle_yaml.hpp"
#include "qpath/path/path_generator.hpp"

namespace {

qpath::Script race_track() {
  return qpath::load_script(QPATH_SOURCE_DIR "/paths/race_track.yaml");
}
qpath::Vehicle hummingbird() {
  return qpath::load_vehicle(QPATH_SOURCE_DIR "/share/vehicles/hummingbird.yaml");
}

// n commands: 20 m straights and level 90 deg turns alternating left and right, 15 m radius.
qpath::Script zigzag(int n) {
  qpath::Script s;
  s.name = "zigzag";
  s.defaults.kmax_1pm = 1.0 / 15.0;
  for (int i = 0; i < n; ++i) {
    qpath::Command c;
    if (i % 2 == 0) {
      c.kind = qpath::Straight{20.0};
    } else {
      c.kind = qpath::Turn{(i / 2) % 2 == 0 ? 90.0 : -90.0, Eigen::Vector3d::UnitZ()};
    }
    s.commands.push_back(c);
  }
  return s;
}

void BM_CheckConstantSpeed_RaceTrack(benchmark::State& state) {
  const qpath::Path path = qpath::generate_path(race_track());
  const qpath::Vehicle v = hummingbird();
  for (auto _ : state) {
    benchmark::DoNotOptimize(qpath::check_constant_speed(path, v, 8.0, {0.0, false}));
  }
}
BENCHMARK(BM_CheckConstantSpeed_RaceTrack)->Unit(benchmark::kMillisecond);

void BM_Vmax_RaceTrack(benchmark::State& state) {
  const qpath::Path path = qpath::generate_path(race_track());
  const qpath::Vehicle v = hummingbird();
  for (auto _ : state) benchmark::DoNotOptimize(qpath::design_velocity(path, v));
}
BENCHMARK(BM_Vmax_RaceTrack)->Unit(benchmark::kMillisecond);

void BM_Fit_RaceTrack(benchmark::State& state) {
  const qpath::Script script = race_track();
  const qpath::Vehicle v = hummingbird();
  qpath::FitOptions o;
  o.speed_mps = 8.0;
  for (auto _ : state) benchmark::DoNotOptimize(qpath::fit_curvature(script, v, o));
}
BENCHMARK(BM_Fit_RaceTrack)->Unit(benchmark::kMillisecond);

// A jerk-limited profile from hover to hover (pathcheck --profile-out --start-speed 0
// --end-speed 0 --jerk-max 4): most of it the motion's average in time (jerk_limit.cpp).
void BM_JerkLimitedProfile_RaceTrack(benchmark::State& state) {
  const qpath::Path path = qpath::generate_path(race_track());
  const qpath::Vehicle v = hummingbird();
  qpath::SpeedProfileOptions o;
  o.start_speed_mps = 0.0;
  o.end_speed_mps = 0.0;
  o.jerk_max_mps3 = 4.0;
  for (auto _ : state) benchmark::DoNotOptimize(qpath::speed_profile(path, v, o));
}
BENCHMARK(BM_JerkLimitedProfile_RaceTrack)->Unit(benchmark::kMillisecond);

void BM_Vmax_Commands(benchmark::State& state) {
  const qpath::Path path = qpath::generate_path(zigzag(static_cast<int>(state.range(0))));
  const qpath::Vehicle v = hummingbird();
  for (auto _ : state) benchmark::DoNotOptimize(qpath::design_velocity(path, v));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_Vmax_Commands)
    ->Arg(10)
    ->Arg(25)
    ->Arg(50)
    ->Arg(100)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);

void BM_Fit_Commands(benchmark::State& state) {
  const qpath::Script script = zigzag(static_cast<int>(state.range(0)));
  const qpath::Vehicle v = hummingbird();
  qpath::FitOptions o;
  o.speed_mps = 8.0;
  for (auto _ : state) benchmark::DoNotOptimize(qpath::fit_curvature(script, v, o));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_Fit_Commands)
    ->Arg(10)
    ->Arg(25)
    ->Arg(50)
    ->Arg(100)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);

}  // namespace

BENCHMARK_MAIN();
