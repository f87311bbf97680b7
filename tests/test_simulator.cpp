// The steppable simulator (sim::Simulator): simulate() is a thin loop over it, and both give
// the logs and summaries the closed loop gave before it was split into parts (checksums of the
// CSV logs and summaries recorded from the single-loop simulate() of 2026-12-17), for flights
// that cover PCH on and off, wind with a gust and turbulence, aligned yaw, the thrust-rate limit,
// speed steps, two laps to the end and a diverging start. Those flights use the paper's loop
// (paper_loop_config), which must keep those bits; the flights of today's defaults (every limit's
// hedging one-sided, the wind estimator, the thrust-rate limit) were recorded on 2026-12-17 too.
// Two were recorded again on 2026-12-23, when settled arcs began to be sampled in closed form
// and planar stretches integrated in their plane (the race track moved by up to 2e-13 m),
// Path::at to rotate by a series (within 2e-15 rad) and the plant's thrust to take z_B as a
// column of R (the same polynomial): the flights of today's defaults, whose thrust saturates a
// third of the time and so carries such bits into the log (the gust flight's summary:
// saturated 36.9 -> 37.3 %, the rest the same).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <string>

#include <fmt/format.h>

#include "qpath/io/csv/sim_log_csv.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/path/path_generator.hpp"
#include "qpath/path/path_summary.hpp"
#include "qpath/sim/simulator.hpp"

using namespace qpath;

namespace {

// FNV-1a, 64 bits.
std::uint64_t fnv1a(std::string_view text) {
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

Path example(const char* name) {
  return generate_path(load_script(std::string(QPATH_SOURCE_DIR) + "/paths/" + name));
}

struct Flight {
  const char* name;
  const char* path;
  sim::SimConfig config;
  std::uint64_t csv_fnv = 0, summary_fnv = 0;  // of the single-loop simulate()
  long rows = 0;
  std::size_t columns = sim_log_columns().size();  // the log columns the checksum covers
};

// The paper loop's checksums cover the log's columns of their day, up to wind_z_mps.
constexpr std::size_t kColumnsOfTheSingleLoop = 48;

std::vector<Flight> flights() {
  std::vector<Flight> out;
  {
    sim::SimConfig c = sim::paper_loop_config();
    c.speed = sim::ConstantSpeed{12.0};
    c.duration_s = 6.0;
    out.push_back({"race track 12 m/s, PCH", "race_track.yaml", c, 0xbd209dc89d5e2ae7,
                   0x303f95df03d128c8, 601, kColumnsOfTheSingleLoop});
    c.pch = false;
    out.push_back({"race track 12 m/s, no PCH", "race_track.yaml", c, 0xefebfdba16a26901,
                   0x545291ac03ef4f47, 601, kColumnsOfTheSingleLoop});
  }
  {
    sim::SimConfig c = sim::paper_loop_config();
    c.speed = sim::ConstantSpeed{6.0};
    c.duration_s = 5.0;
    c.wind.constant_N_mps = Eigen::Vector3d(1.0, -2.0, 0.5);
    c.wind.gusts.push_back({1.0, 2.0, Eigen::Vector3d(0.0, 4.0, 0.0)});
    sim::Turbulence turbulence;
    turbulence.sigma_mps = 0.7;
    turbulence.seed = 7;
    c.wind.turbulence = turbulence;
    c.yaw.mode = sim::YawMode::kAlignWithPath;
    c.limit_thrust_rate = true;
    out.push_back({"helix in wind, aligned yaw, thrust-rate limit", "helix.yaml", c,
                   0x38fda3b4cedb7992, 0x60d9a0c070b378e7, 501, kColumnsOfTheSingleLoop});
  }
  {
    sim::SimConfig c = sim::paper_loop_config();
    c.speed = sim::SpeedSteps{{{0.0, 4.0}, {2.0, 9.0}, {4.0, 6.0}}};
    c.laps = 2;
    c.log_rate_hz = 50.0;
    out.push_back({"circle, speed steps, two laps to the end", "circle.yaml", c, 0x493957dfd2404dc8,
                   0x36f96d94fb4c6a5, 2493, kColumnsOfTheSingleLoop});
  }
  {
    sim::SimConfig c = sim::paper_loop_config();
    c.speed = sim::ConstantSpeed{25.0};
    c.pch = false;
    c.initial_offset_N = Eigen::Vector3d(0.0, 1.0, 0.0);
    c.divergence_m = 6.0;
    out.push_back({"race track at 25 m/s without PCH, started 1 m off: diverges", "race_track.yaml",
                   c, 0x460d00e1b0260fd, 0x6c54b9253b082733, 386, kColumnsOfTheSingleLoop});
  }
  {
    sim::SimConfig c;  // today's defaults
    c.speed = sim::ConstantSpeed{12.0};
    c.duration_s = 14.0;
    c.wind.gusts.push_back({10.0, 3.0, Eigen::Vector3d(0.0, 5.0, 0.0)});
    out.push_back({"race track 12 m/s in a gust, defaults (estimator, one-sided)",
                   "race_track.yaml", c, 0xb3b6c72cf04529b7, 0xf20fa8fc52314f63, 1401});
    c.hedging = sim::HedgingConfig{true, true, true};
    c.wind.gusts.clear();
    c.wind.constant_N_mps = Eigen::Vector3d(3.0, 0.0, 0.0);
    out.push_back({"race track 12 m/s in wind, hedging thrust, rates and motor", "race_track.yaml",
                   c, 0x248e1f13341c11b9, 0x5ae8f154d58dcb25, 1401});
  }
  return out;
}

// A sample's first `columns` log columns as a line of CSV numbers.
std::string csv_line(const sim::SimSample& sample, std::size_t columns) {
  fmt::memory_buffer row;
  const SimLogRow values = sim_log_row(sample);
  for (std::size_t i = 0; i < columns; ++i) {
    append_log_number(row, values[i]);
    row.push_back(',');
  }
  return fmt::to_string(row) + "\n";
}

// The CSV log and the summary of a flight by simulate().
std::pair<std::string, std::string> fly(const Flight& f) {
  std::string csv;
  const sim::SimSummary s =
      sim::simulate(example(f.path), Vehicle{}, f.config,
                    [&](const sim::SimSample& sample) { csv += csv_line(sample, f.columns); });
  return {csv, format_sim_summary(s, f.name) + s.stopped};
}

}  // namespace

TEST_CASE("simulate: the logs and summaries of the single-loop closed loop, bit for bit", "[sim]") {
  for (const Flight& f : flights()) {
    const auto [csv, summary] = fly(f);
    INFO(f.name << "\n" << summary);
    CHECK(std::count(csv.begin(), csv.end(), '\n') == f.rows);
    CHECK(fnv1a(csv) == f.csv_fnv);
    CHECK(fnv1a(summary) == f.summary_fnv);
  }
}

TEST_CASE("Simulator: stepped by hand, reset, and over once over", "[sim]") {
  const Flight f = flights().at(2);  // the helix in gusty, turbulent wind
  const Path path = example(f.path);
  sim::Simulator simulator(path, Vehicle{}, f.config);
  const auto [csv, summary] = fly(f);
  for (int round = 0; round < 2; ++round) {
    INFO("round " << round);
    std::string log;
    long steps = 0;
    double t_previous = -0.001;
    while (simulator.step()) {
      ++steps;
      const sim::SimSample& s = simulator.sample();
      CHECK(s.t_s == Approx(t_previous + 0.001).margin(1e-12).epsilon(0));
      t_previous = s.t_s;
      if (simulator.on_log_step()) log += csv_line(s, f.columns);
    }
    CHECK(steps == 5001);  // 0 ... 5 s at 1 kHz
    CHECK(log == csv);     // the same samples as simulate() hands its sink
    CHECK(format_sim_summary(simulator.summary(), f.name) + simulator.summary().stopped == summary);
    // Over is over.
    CHECK_FALSE(simulator.step());
    CHECK(simulator.summary().plant_steps == 5001);
    simulator.reset();  // the same flight again: the turbulence starts from its seed
    CHECK(simulator.summary().plant_steps == 0);
  }
}

TEST_CASE("Simulator: laps of a closed script whose ends do not meet are refused", "[sim]") {
  // The race track with one straight 0.5 m longer: closed: true, its ends 0.5 m apart. Two laps
  // flew through such a jump of the reference at the seam (at 1 m: cross-track 0.494 m, against
  // 0.017); its CSV, read back as open, was refused. One lap flies; so do two of the true track.
  Script script = load_script(std::string(QPATH_SOURCE_DIR) + "/paths/race_track.yaml");
  std::get<Straight>(script.commands.front().kind).length_m += 0.5;
  const Path open_ends = generate_path(script);
  REQUIRE(open_ends.closed);
  CHECK_FALSE(ends_meet(open_ends));
  sim::SimConfig c;
  c.laps = 2;
  CHECK_THROWS_WITH(
      sim::Simulator(open_ends, Vehicle{}, c),
      Catch::Contains("needs a path whose ends meet") && Catch::Contains("0.5 m and"));
  c.laps = 1;
  CHECK_NOTHROW(sim::Simulator(open_ends, Vehicle{}, c));
  const Path track = example("race_track.yaml");
  CHECK(ends_meet(track));
  c.laps = 2;
  CHECK_NOTHROW(sim::Simulator(track, Vehicle{}, c));
  // pathc's summary says so.
  CHECK_THAT(format_summary(summarize(open_ends), "race_track"),
             Catch::Contains("its ends do NOT meet"));
  CHECK_THAT(format_summary(summarize(track), "race_track"), !Catch::Contains("do NOT meet"));
}

TEST_CASE("Simulator: a bad config is refused at construction", "[sim]") {
  const Path path = example("circle.yaml");
  sim::SimConfig c;
  c.control_rate_hz = 300.0;  // does not divide 1000 Hz
  CHECK_THROWS_AS(sim::Simulator(path, Vehicle{}, c), InputError);
  // Eq 18 stepped at the control rate: omega_v 1000 rad/s at 500 Hz overshot by a third, and
  // ran away a little beyond (1e108 m/s, "diverged", exit 1): refused as the input it is.
  c.control_rate_hz = 500.0;
  c.reference.omega_v_radps = 1000.0;
  CHECK_THROWS_WITH(sim::Simulator(path, Vehicle{}, c),
                    Catch::Contains("too fast for the control rate"));
  c.reference.omega_v_radps = 500.0;
  CHECK_NOTHROW(sim::Simulator(path, Vehicle{}, c));
  c.reference.omega_v_radps = 1.0;
  // A vehicle whose motors go down to zero thrust flies (the vehicle file allows it, pathcheck
  // checks it; pathsim refused it).
  Vehicle idle_to_zero;
  idle_to_zero.delta_T_min = 0.0;
  CHECK_NOTHROW(sim::Simulator(path, idle_to_zero, c));
  c.control_rate_hz = 300.0;
  // A rate loop or motor lag faster than the plant step resolves: RK4 would blow up (a rate
  // loop at 1e6 rad/s "diverged at t = 0.002 s, 7.6e28 m off the path").
  c.control_rate_hz = 500.0;
  Vehicle fast_rates, fast_motors;
  fast_rates.rate_loop_omega_radps = 1e6;
  fast_motors.motor_time_constant_s = 1e-4;
  CHECK_THROWS_WITH(sim::Simulator(path, fast_rates, c),
                    Catch::Contains("needs a plant rate of at least 400000 Hz"));
  CHECK_THROWS_AS(sim::Simulator(path, fast_motors, c), InputError);
  Vehicle draggy;
  draggy.c_d_1ps = 1e6;  // (drag -c_d v is a pole of the plant too)
  CHECK_THROWS_AS(sim::Simulator(path, draggy, c), InputError);
  c.plant_rate_hz = 10000.0;  // resolved at 10 kHz: 1e4 rad/s x 1e-4 s = 1
  CHECK_NOTHROW(sim::Simulator(path, fast_motors, c));
  // Up to the bound the paper's vehicle is fine at 100 Hz (its motor pole: 66.7 rad/s).
  c.plant_rate_hz = 100.0;
  c.control_rate_hz = 50.0;
  CHECK_NOTHROW(sim::Simulator(path, Vehicle{}, c));
  // A profile from rest without a planned acceleration: eq 18 would follow its 0 m/s at the
  // start forever (pathsim hovered to the 3600 s limit); planned, or moving at the start, flies.
  SpeedProfile from_rest;
  from_rest.l_m = {0.0, 1.0, path.length_m()};
  from_rest.speed_mps = {0.0, 2.0, 2.0};
  c.speed = from_rest;
  CHECK_THROWS_WITH(sim::Simulator(path, Vehicle{}, c), Catch::Contains("starts at rest"));
  from_rest.accel_mps2 = {2.0, 0.0, 0.0};
  from_rest.jerk_mps3 = {0.0, 0.0, 0.0};
  c.speed = from_rest;
  CHECK_NOTHROW(sim::Simulator(path, Vehicle{}, c));
  from_rest.accel_mps2.clear();
  from_rest.jerk_mps3.clear();
  from_rest.speed_mps[0] = 0.5;
  c.speed = from_rest;
  CHECK_NOTHROW(sim::Simulator(path, Vehicle{}, c));
}
