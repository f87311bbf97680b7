// The preview (sim/speed_preview.hpp): the reference's command capped by the path's flyable
// speed ahead. Its pieces against exact values, then closed-loop flights on seeded random loops
// and turns commanded well beyond v_max: with the preview no limit binds and the vehicle stays
// on the path. Figures are printed (WARN) so that ctest -V shows them.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include "path_test_support.hpp"
#include "qpath/feasibility/design_velocity.hpp"
#include "qpath/sim/simulator.hpp"
#include "qpath/sim/speed_preview.hpp"
#include "qpath/sim/sweep.hpp"
#include "qpath/source_location.hpp"

namespace {

using namespace qpath::sim;

// A profile over [0, 10] m: 8 m/s, down to 2 m/s at 5 m, back up; planned accel and jerk.
qpath::SpeedProfile vee() {
  return {{0.0, 5.0, 10.0}, {8.0, 2.0, 8.0}, {-1.0, 0.0, 1.0}, {0.5, 0.0, -0.5}};
}

SimConfig previewed(const qpath::Path& path, double speed) {
  SimConfig config;
  config.speed = ConstantSpeed{speed};
  config.speed_limit = std::make_shared<const qpath::SpeedProfile>(
      preview_speed_limit(path, qpath::Vehicle{}, PreviewConfig{}, speed));
  return config;
}

}  // namespace

TEST_CASE("capped_command: the slower of the command and the limit, with the limit's plan",
          "[sim][preview]") {
  const qpath::SpeedProfile limit = vee();
  const SpeedCommand command{5.0, 0.25, 0.125, true};
  // At 2.5 m the limit is 5 m/s: a tie keeps the command.
  CHECK(capped_command(command, limit, 2.5).accel_mps2 == 0.25);
  const SpeedCommand low = capped_command(command, limit, 3.75);  // limit 3.5 m/s
  CHECK(low.speed_mps == Approx(3.5).epsilon(1e-15));
  CHECK(low.accel_mps2 == Approx(-0.25).epsilon(1e-15));
  CHECK(low.jerk_mps3 == Approx(0.125).epsilon(1e-15));
  CHECK(low.ends_at_rest);
  const SpeedCommand high = capped_command(command, limit, 0.5);  // limit 7.4 m/s
  CHECK(high.speed_mps == 5.0);
  CHECK(high.accel_mps2 == 0.25);
  CHECK(high.jerk_mps3 == 0.125);
}

TEST_CASE("fastest_commanded_speed: of a constant, steps and a profile", "[sim][preview]") {
  CHECK(fastest_commanded_speed(ConstantSpeed{7.5}) == 7.5);
  CHECK(fastest_commanded_speed(SpeedSteps{{{0.0, 3.0}, {5.0, 9.0}, {9.0, 4.0}}}) == 9.0);
  CHECK(fastest_commanded_speed(SpeedSteps{}) == 0.0);
  CHECK(fastest_commanded_speed(vee()) == 8.0);
}

TEST_CASE("preview_speed_limit: under the cap and v_max's pointwise limit, planned",
          "[sim][preview]") {
  const qpath::Path loop =
      qpath::generate_path(qpath::load_script(qpath::test::source_path("paths/flip_loop.yaml")));
  const double vmax = qpath::design_velocity(loop, qpath::Vehicle{}).v_max_mps;
  const qpath::SpeedProfile limit = preview_speed_limit(loop, qpath::Vehicle{}, {}, 6.0);
  REQUIRE(limit.planned());
  const double top = *std::max_element(limit.speed_mps.begin(), limit.speed_mps.end());
  const double low = *std::min_element(limit.speed_mps.begin(), limit.speed_mps.end());
  WARN("tight loop: v_max " << vmax << " m/s, preview from " << low << " to " << top << " m/s");
  CHECK(top <= 6.0 + 1e-9);
  CHECK(top > 5.9);  // on the straights it flies the cap
  CHECK(low <= vmax + 1e-6);
  CHECK(low > 0.5 * vmax);
  // A flight commanded to hover is not limited; a vehicle that cannot hover cannot fly the path
  // at any speed.
  const qpath::SpeedProfile hover = preview_speed_limit(loop, qpath::Vehicle{}, {}, 0.0);
  CHECK(capped_command(SpeedCommand{0.0}, hover, 40.0).speed_mps == 0.0);
  CHECK(capped_command(SpeedCommand{0.0}, hover, 40.0).accel_mps2 == 0.0);
  qpath::Vehicle weak;
  weak.delta_T_max = 0.5 * weak.delta_T_max * 9.81 / -weak.a_z_mps2;
  weak.delta_T_min = 0.1 * weak.delta_T_max;
  CHECK_THROWS_AS(preview_speed_limit(loop, weak, {}, 6.0), qpath::InputError);
}

TEST_CASE("simulate: with the preview, loops and turns flown far beyond v_max stay on the path",
          "[sim][preview]") {
  std::mt19937_64 rng(1909);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 8; ++trial) {
    // A straight, a turn of 120 to 360 deg about a random axis (a loop, a climbing or level
    // turn) of radius 2.5 to 8 m, a straight; flown at 1.5 to 3 times its v_max.
    const double radius = 2.5 + 5.5 * u(rng);
    const double angle = 120.0 + 240.0 * u(rng);
    const double tilt = 180.0 * u(rng);
    const std::string script = fmt::format(
        "start: {{position_m: [0, 0, -20], heading_deg: 0}}\n"
        "defaults: {{omega_n_1pm: {:.3f}}}\n"
        "commands:\n"
        "  - straight: {{length_m: 30}}\n"
        "  - turn: {{angle_deg: {:.2f}, radius_m: {:.3f}, axis: [0, {:.4f}, {:.4f}]}}\n"
        "  - straight: {{length_m: 30}}\n",
        0.8 + 1.2 * u(rng), angle, radius, std::cos(tilt * M_PI / 180.0),
        -std::sin(tilt * M_PI / 180.0));
    const qpath::Path path = qpath::test::compile(script);
    const double vmax = qpath::design_velocity(path, qpath::Vehicle{}).v_max_mps;
    const double speed = vmax * (1.5 + 1.5 * u(rng));
    const SimConfig config = previewed(path, speed);
    double worst_excess = 0.0;  // of the reference's speed over the limit there [m/s]
    const SimSummary s = simulate(path, qpath::Vehicle{}, config, [&](const SimSample& x) {
      worst_excess = std::max(worst_excess, x.l_dot_mps - config.speed_limit->speed_at(x.l_m));
    });
    SimConfig blind = config;
    blind.speed_limit = nullptr;
    const SimSummary without = simulate(path, qpath::Vehicle{}, blind);
    INFO(script);
    WARN(
        fmt::format("R {:.2f} m, {:.0f} deg, axis tilt {:.0f} deg, {:.2f} m/s = {:.2f} v_max: "
                    "max cross-track {:.3f} m with the preview ({:.3f} m without), rates "
                    "limited {:.1f} %, reference over the limit by {:.4f} m/s",
                    radius, angle, tilt, speed, speed / vmax, s.max_cross_track_m,
                    without.max_cross_track_m, 100 * s.rate_limited_share, worst_excess));
    CHECK(s.reached_end);
    CHECK(s.max_cross_track_m < 0.1);
    CHECK(s.max_cross_track_m <= without.max_cross_track_m + 1e-3);
    CHECK(s.rate_limited_share < 0.002);
    CHECK(worst_excess < 0.05);
    CHECK(s.max_reference_speed_mps <= speed + 0.01);
  }
}

TEST_CASE("simulate: the tight flip loop at 6 m/s with the preview (issue 16's figure)",
          "[sim][preview]") {
  const qpath::Path loop =
      qpath::generate_path(qpath::load_script(qpath::test::source_path("paths/flip_loop.yaml")));
  const SimSummary with_pch = simulate(loop, qpath::Vehicle{}, previewed(loop, 6.0));
  SimConfig off = previewed(loop, 6.0);
  off.pch = false;
  const SimSummary without_pch = simulate(loop, qpath::Vehicle{}, off);
  WARN("tight flip loop 6 m/s, preview: max cross-track "
       << with_pch.max_cross_track_m << " m with PCH, " << without_pch.max_cross_track_m
       << " m without");
  CHECK(with_pch.reached_end);
  CHECK(with_pch.max_cross_track_m <= 0.7);
  CHECK(with_pch.max_cross_track_m < 0.1);
  CHECK(without_pch.max_cross_track_m < 0.1);
}

TEST_CASE("run_sweep: a previewed flight is the same alone and in a sweep", "[sim][preview]") {
  const qpath::Path loop =
      qpath::generate_path(qpath::load_script(qpath::test::source_path("paths/flip_loop.yaml")));
  const Sweep sweep({parse_sweep_axis("speed=5,7"), parse_sweep_axis("pch=on,off")});
  SweepOptions options;
  options.threads = 2;
  options.preview = PreviewConfig{};
  const SweepResult result =
      run_sweep(loop, {qpath::Vehicle{}}, sweep, Shard{}, SimConfig{}, options);
  REQUIRE(result.complete());
  for (std::size_t i = 0; i < sweep.flights(); ++i) {
    SimConfig alone = previewed(loop, i < 2 ? 5.0 : 7.0);
    alone.pch = i % 2 == 0;
    const SimSummary s = simulate(loop, qpath::Vehicle{}, alone);
    CHECK(result.summaries[i]->max_cross_track_m == s.max_cross_track_m);
    CHECK(result.summaries[i]->time_of_flight_s == s.time_of_flight_s);
    CHECK(result.summaries[i]->rms_cross_track_m == s.rms_cross_track_m);
  }
}
