// pathsim on vertical loops (paper, sec. 5, Fig. 7): flown slowly with ordinary attitudes, and
// fast enough to need a flip (k V^2 > g at the top: the thrust must point down). With the paper's
// drag (c_d = 2) a flip only fits a tight loop; a low-drag vehicle (c_d = 0.4) flips on a larger
// one and stays closer to the path.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/path/path_generator.hpp"
#include "qpath/sim/simulator.hpp"

namespace {

using qpath::sim::SimSample;

struct LoopFlight {
  qpath::sim::SimSummary summary;
  double min_z_down = 1.0;      // min of z_B . down over the flight: < 0 means inverted
  double top_k_v2 = 0.0;        // k l_dot^2 of the reference at the loop's top [m/s^2]
  double top_z_down_ref = 0.0;  // sign of the required thrust's vertical part at the top
};

LoopFlight fly_loop(const std::string& script, const qpath::Vehicle& vehicle, double speed,
                    bool two_sided_hedging = false) {
  const qpath::Path path =
      qpath::generate_path(qpath::load_script(std::string(QPATH_SOURCE_DIR) + "/" + script));
  qpath::sim::SimConfig config;
  config.speed = qpath::sim::ConstantSpeed{speed};
  if (two_sided_hedging) config.reference.hedge_bounds = qpath::sim::HedgeBounds::forward;
  std::vector<SimSample> samples;
  LoopFlight f;
  f.summary = qpath::sim::simulate(path, vehicle, config,
                                   [&](const SimSample& s) { samples.push_back(s); });
  const auto top = std::min_element(
      samples.begin(), samples.end(),
      [](const auto& a, const auto& b) { return a.reference.r_N.z() < b.reference.r_N.z(); });
  f.top_k_v2 = top->reference.a_N.norm();
  // Required specific thrust t = a - g + c_d v at the top; thrust along -z_B, so z_B = -t_hat.
  const Eigen::Vector3d t = top->reference.a_N - Eigen::Vector3d(0, 0, vehicle.gravity_mps2) +
                            vehicle.c_d_1ps * top->reference.v_N;
  f.top_z_down_ref = -t.normalized().z();
  for (const SimSample& s : samples) {
    f.min_z_down = std::min(f.min_z_down, (s.q_NB * Eigen::Vector3d::UnitZ()).z());
  }
  return f;
}

}  // namespace

TEST_CASE("vertical loop, slow: ordinary attitudes and on the path", "[sim]") {
  const LoopFlight f = fly_loop("tests/data/sim_loop_slow.yaml", qpath::Vehicle{}, 3.0);
  WARN("slow loop (R = 10 m, 3 m/s, c_d = 2): max cross-track "
       << f.summary.max_cross_track_m << " m, min z_B.down " << f.min_z_down
       << ", k V^2 at the top " << f.top_k_v2);
  CHECK(f.summary.reached_end);
  CHECK(f.top_k_v2 < 9.80665);
  CHECK(f.min_z_down > 0.7);  // never tilted more than ~45 deg
  CHECK(f.summary.max_cross_track_m < 0.05);
}

TEST_CASE("vertical loop, fast with a flip, paper's drag: only a tight loop", "[sim]") {
  // R = 2.5 m commanded 7 m/s: PCH slows the reference at the bottom (thrust saturated), the top
  // is still passed with k V^2 > g.
  const LoopFlight f = fly_loop("paths/flip_loop.yaml", qpath::Vehicle{}, 7.0);
  WARN("tight loop (R = 2.5 m, 7 m/s commanded, c_d = 2): max cross-track "
       << f.summary.max_cross_track_m << " m (RMS " << f.summary.rms_cross_track_m
       << "), min z_B.down " << f.min_z_down << ", k V^2 at the top " << f.top_k_v2
       << ", saturated " << 100 * f.summary.saturated_share << " %");
  CHECK(f.summary.reached_end);
  CHECK(f.top_k_v2 > 9.80665);
  CHECK(f.min_z_down < -0.9);  // flipped
  CHECK(f.summary.max_cross_track_m < 2.0);
  CHECK(f.summary.rms_cross_track_m < 0.5);
}

TEST_CASE("vertical loop, fast with a flip, low-drag vehicle", "[sim]") {
  qpath::Vehicle racer;
  racer.name = "low_drag";
  racer.c_d_1ps = 0.4;
  const LoopFlight f = fly_loop("tests/data/sim_loop_8m.yaml", racer, 10.0);
  WARN("loop (R = 8 m, 10 m/s, c_d = 0.4): max cross-track "
       << f.summary.max_cross_track_m << " m, min z_B.down " << f.min_z_down
       << ", k V^2 at the top " << f.top_k_v2 << ", required z_B.down at the top "
       << f.top_z_down_ref);
  CHECK(f.summary.reached_end);
  CHECK(f.top_k_v2 > 9.80665);
  CHECK(f.top_z_down_ref < -0.3);  // the thrust must point down at the top
  CHECK(f.min_z_down < -0.9);
  CHECK(f.summary.max_cross_track_m < 0.7);
  CHECK(f.summary.max_reference_speed_mps <= 10.0);
  // Over the top the thrust is at its minimum and gravity speeds the vehicle up: a reference
  // that may speed up with it (two-sided hedging) stays closer.
  const LoopFlight two_sided = fly_loop("tests/data/sim_loop_8m.yaml", racer, 10.0, true);
  WARN("the same, two-sided hedging: max cross-track "
       << two_sided.summary.max_cross_track_m << " m, reference up to "
       << two_sided.summary.max_reference_speed_mps << " m/s");
  CHECK(two_sided.summary.max_cross_track_m < 0.5);
  CHECK(two_sided.summary.max_cross_track_m < f.summary.max_cross_track_m);
  CHECK(two_sided.summary.max_reference_speed_mps > 10.2);
  // The same loop slowly needs no flip.
  const LoopFlight slow = fly_loop("tests/data/sim_loop_8m.yaml", racer, 4.0);
  CHECK(slow.min_z_down > 0.5);
  CHECK(slow.summary.max_cross_track_m < 0.05);
}
