// Waypoint missions: the legs stay within the chord tolerance and the spacing, the WGS-84
// positions agree with the ellipsoid's radii of curvature, and the files have what QGC reads.
#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <string>

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include "qpath/flight/trajectory.hpp"
#include "qpath/io/mission_qgc.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/path/path_generator.hpp"

namespace {

qpath::Path compile_file(const std::string& relative, std::optional<double> step_m = {}) {
  qpath::GenerateOptions options;
  options.step_m = step_m;
  return qpath::generate_path(qpath::load_script(std::string(QPATH_SOURCE_DIR) + "/" + relative),
                              options);
}

double distance_to_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& b) {
  const double s = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (p - (a + s * (b - a))).norm();
}

// The mission of path flown at a constant speed, with the given chord tolerance and spacing.
std::vector<qpath::Waypoint> waypoints_of(const qpath::Path& path, double speed_mps,
                                          double tolerance_m, double spacing_m) {
  qpath::MissionOptions o;
  o.chord_tolerance_m = tolerance_m;
  o.spacing_m = spacing_m;
  return qpath::mission_waypoints(path, qpath::constant_speed_profile(path, speed_mps), o);
}

}  // namespace

TEST_CASE("mission_waypoints: legs within the chord tolerance and the spacing, end to end",
          "[mission]") {
  for (const char* name : {"paths/race_track.yaml", "paths/helix.yaml", "paths/mixed_3d.yaml"}) {
    const qpath::Path path = compile_file(name);
    for (const double tolerance : {0.02, 0.1, 0.5}) {
      const double spacing = 25.0;
      const auto w = waypoints_of(path, 6.0, tolerance, spacing);
      INFO(name << ", tolerance " << tolerance);
      REQUIRE(w.size() > 2);
      CHECK(w.front().r_N == path.samples.front().r_N);
      CHECK(w.back().r_N == path.samples.back().r_N);
      std::size_t leg = 1;
      for (const qpath::PathSample& s : path.samples) {
        while (leg + 1 < w.size() && s.l_m > w[leg].l_m) ++leg;
        const double off = distance_to_segment(s.r_N, w[leg - 1].r_N, w[leg].r_N);
        if (off > tolerance + 1e-12) FAIL("l = " << s.l_m << " is " << off << " m off its leg");
      }
      for (std::size_t i = 1; i < w.size(); ++i) {
        CHECK(w[i].l_m - w[i - 1].l_m <= spacing + 1e-9);
        // At 6 m/s along the arc, a leg's chord is flown a little slower.
        CHECK(w[i].leg_speed_mps <= 6.0 + 1e-9);
        CHECK(w[i].leg_speed_mps > 5.5);
      }
    }
  }
}

TEST_CASE("mission_waypoints: a leg runs along its path, however wide the tolerance", "[mission]") {
  // With a tolerance as wide as the path, the race track's lap was one leg from its start back
  // to itself: 0 m long, at a set speed of 2.6e-14 m/s.
  for (const char* name : {"paths/race_track.yaml", "paths/helix.yaml", "paths/mixed_3d.yaml",
                           "paths/figure_eight.yaml"}) {
    // (at 10 cm: a leg grown over the whole path checks every sample of every candidate, and
    // at 1 cm that took 175 s under the sanitizers)
    const qpath::Path path = compile_file(name, 0.1);
    for (const double tolerance : {1.0, 10.0, 1000.0}) {
      const auto w = waypoints_of(path, 8.0, tolerance, 1e6);
      INFO(name << ", tolerance " << tolerance);
      REQUIRE(w.size() >= 2);
      CHECK(w.back().l_m == path.samples.back().l_m);
      std::size_t leg = 1;
      double along = 0.0;
      for (const qpath::PathSample& s : path.samples) {
        if (leg + 1 < w.size() && s.l_m > w[leg].l_m) {
          ++leg;
          along = 0.0;
        }
        // Each sample is at least as far along its leg's chord as the one before.
        const Eigen::Vector3d chord = w[leg].r_N - w[leg - 1].r_N;
        const double here = (s.r_N - w[leg - 1].r_N).dot(chord);
        if (here < along) FAIL("l = " << s.l_m << " turns back along its leg");
        along = here;
      }
      for (std::size_t i = 1; i < w.size(); ++i) {
        INFO("leg " << i);
        CHECK((w[i].r_N - w[i - 1].r_N).norm() > 1.0);
        CHECK(w[i].leg_speed_mps > 0.5);
        CHECK(w[i].leg_speed_mps <= 8.0 + 1e-9);
      }
    }
  }
}

TEST_CASE("mission_waypoints: a last leg too short to fly shares the way with the one before",
          "[mission]") {
  // A straight just past a whole number of legs ended with a leg of centimetres (20.3 m at 10 m:
  // 10, 20, 20.3), reached before it was flown and warned about by nothing.
  std::mt19937 random(29);
  for (int trial = 0; trial < 40; ++trial) {
    const double legs = static_cast<double>(1 + trial % 5);
    const double length = 10.0 * legs + std::uniform_real_distribution<double>(0.02, 0.98)(random);
    const qpath::Path path = qpath::generate_path(qpath::parse_script(
        fmt::format("name: s\ncommands:\n  - straight: {{length_m: {}}}\n", length), "s.yaml"));
    const auto w = qpath::mission_waypoints(path, qpath::constant_speed_profile(path, 5.0));
    INFO("length " << length);
    REQUIRE(w.size() == static_cast<std::size_t>(legs) + 2);
    CHECK(w.back().l_m == path.samples.back().l_m);
    // The two last legs split the last 10 m and the rest between them, to a sample.
    const double share = 0.5 * (length - 10.0 * (legs - 1.0));
    CHECK(std::abs((w.back().l_m - w[w.size() - 2].l_m) - share) <= path.step_m);
    for (std::size_t i = 1; i < w.size(); ++i) {
      CHECK((w[i].r_N - w[i - 1].r_N).norm() >= qpath::kMissionAcceptanceRadius_m);
      CHECK(w[i].l_m - w[i - 1].l_m <= 10.0 + 1e-9);
    }
  }
  // The examples' curves too: the figure eight at 2 cm ended with a leg of 7 cm.
  const qpath::Path eight = compile_file("paths/figure_eight.yaml");
  const auto w = waypoints_of(eight, 5.0, 0.02, qpath::MissionOptions{}.spacing_m);
  CHECK((w.back().r_N - w[w.size() - 2].r_N).norm() > 5.0);
}

TEST_CASE("to_geodetic: WGS-84 from the ellipsoid's radii of curvature, heights above home",
          "[mission]") {
  // Small offsets against the meridian and prime-vertical radii of WGS-84 at the origin.
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2.0 - f);
  for (const double lat : {-60.0, 0.0, 47.3977, 78.0}) {
    const qpath::GeodeticOrigin origin{lat, 8.5456, 488.0};
    const double s = std::sin(lat * M_PI / 180.0);
    // (at the origin's height above the ellipsoid: the radii grow by it)
    const double M = a * (1.0 - e2) / std::pow(1.0 - e2 * s * s, 1.5) + origin.alt_m;
    const double N = a / std::sqrt(1.0 - e2 * s * s) + origin.alt_m;
    std::vector<qpath::Waypoint> w(3);
    w[0].r_N = {30.0, 0.0, 0.0};
    w[1].r_N = {0.0, 30.0, 0.0};
    w[2].r_N = {0.0, 0.0, -25.0};
    const auto g = qpath::to_geodetic(w, origin);
    INFO("latitude " << lat);
    CHECK((g[0].lat_deg - lat) * M_PI / 180.0 * M == Approx(30.0).epsilon(1e-7));
    CHECK(g[0].lon_deg == Approx(8.5456).epsilon(1e-12));
    CHECK((g[1].lon_deg - 8.5456) * M_PI / 180.0 * N * std::cos(lat * M_PI / 180.0) ==
          Approx(30.0).epsilon(1e-7));
    CHECK(g[2].height_m == Approx(25.0).epsilon(1e-9));
    // The tangent plane rises above the ellipsoid as d^2 / 2R.
    CHECK(g[0].height_m == Approx(30.0 * 30.0 / (2.0 * M)).epsilon(0.01));
  }
  CHECK(qpath::parse_geodetic_origin(" 47.3977, 8.5456 ,488").lon_deg == 8.5456);
  for (const std::string bad : {"47.3977,8.5456", "a,b,c", "91,0,0", "0,181,0", "1,2,3,4", ""}) {
    CHECK_THROWS_WITH(qpath::parse_geodetic_origin(bad), Catch::StartsWith("--origin: expected"));
  }
}

TEST_CASE("check_heights_above_home: a takeoff below home is refused, later waypoints listed",
          "[mission]") {
  const qpath::GeodeticOrigin origin{47.3977, 8.5456, 488.0};
  std::vector<qpath::Waypoint> w(4);
  w[0].r_N = {0.0, 0.0, -5.0};
  w[1].r_N = {10.0, 0.0, -1.0};
  w[2].r_N = {20.0, 0.0, 4.0};  // (z > 0: below home)
  w[3].r_N = {30.0, 0.0, -2.0};
  CHECK(qpath::check_heights_above_home(qpath::to_geodetic(w, origin)) ==
        std::vector<std::size_t>{2});
  w[0].r_N.z() = -1.0;  // a takeoff of the acceptance radius, 1 m
  CHECK(qpath::check_heights_above_home(qpath::to_geodetic(w, origin)).size() == 1);
  w[0].r_N.z() = 5.0;
  CHECK_THROWS_WITH(qpath::check_heights_above_home(qpath::to_geodetic(w, origin)),
                    Catch::Contains("below home"));
  // From home's height (or just above it) the takeoff is reached on the ground.
  for (const double z : {0.0, -5e-10, -0.99}) {
    w[0].r_N.z() = z;
    CHECK_THROWS_WITH(qpath::check_heights_above_home(qpath::to_geodetic(w, origin)),
                      Catch::Contains("less than the 1 m acceptance radius"));
  }
}

TEST_CASE("mission_time_s: the time the mission's set speeds imply", "[mission]") {
  const qpath::Path path = compile_file("paths/race_track.yaml");
  qpath::SpeedProfile p;
  p.l_m = {0.0, 60.0, path.length_m()};
  p.speed_mps = {3.0, 8.0, 5.0};
  const auto w = qpath::mission_waypoints(path, p);
  // Every leg at its own speed (a step of 0): the trajectory's time.
  CHECK(qpath::mission_time_s(w, 0.0) == Approx(qpath::profile_duration_s(p)).epsilon(1e-9));
  // A step no leg reaches: never a speed change, all at the cruise speed (the first leg's).
  double chords = 0.0;
  for (std::size_t i = 1; i < w.size(); ++i) chords += (w[i].r_N - w[i - 1].r_N).norm();
  CHECK(qpath::mission_time_s(w, 100.0) == Approx(chords / w[1].leg_speed_mps).epsilon(1e-12));
  // The default step holds a speed over legs whose own differ by less: not the profile's time.
  const double stepped = qpath::mission_time_s(w, 0.5);
  CHECK(stepped != Approx(qpath::profile_duration_s(p)).epsilon(1e-6));
  CHECK(stepped == Approx(qpath::profile_duration_s(p)).epsilon(0.05));
}

namespace {

// PX4's MapProjection::project (src/lib/geo), written independently: lat/lon to local NED on
// its sphere, azimuthal equidistant about the origin.
Eigen::Vector2d px4_project(double lat, double lon, double lat0, double lon0) {
  const double d = M_PI / 180.0, R = 6371000.0;
  const double a = lat * d, o = lon * d, a0 = lat0 * d, o0 = lon0 * d;
  const double cos_c = std::clamp(
      std::sin(a0) * std::sin(a) + std::cos(a0) * std::cos(a) * std::cos(o - o0), -1.0, 1.0);
  const double c = std::acos(cos_c), k = c == 0.0 ? 1.0 : c / std::sin(c);
  return {k * (std::cos(a0) * std::sin(a) - std::sin(a0) * std::cos(a) * std::cos(o - o0)) * R,
          k * std::cos(a) * std::sin(o - o0) * R};
}

}  // namespace

TEST_CASE("to_geodetic: PX4's projection maps back onto local NED, the ellipsoid's does not",
          "[mission]") {
  std::mt19937 random(6371);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    // (half of them within 0.02 deg of the antimeridian, where PX4's longitudes passed 180)
    const double lon = trial % 2 ? 180.0 * uniform(random)
                                 : std::copysign(180.0, uniform(random)) - 0.02 * uniform(random);
    const qpath::GeodeticOrigin origin{70.0 * uniform(random), std::clamp(lon, -180.0, 180.0),
                                       400.0};
    std::vector<qpath::Waypoint> w(1);
    w[0].r_N = {3000.0 * uniform(random), 3000.0 * uniform(random), -50.0};
    const auto px4 = qpath::to_geodetic(w, origin, qpath::MissionProjection::kPx4Sphere);
    INFO("origin " << origin.lat_deg << ", " << origin.lon_deg << "; " << w[0].r_N.transpose());
    CHECK(std::abs(px4[0].lon_deg) <= 180.0);
    CHECK(std::abs(qpath::to_geodetic(w, origin)[0].lon_deg) <= 180.0);
    const Eigen::Vector2d back =
        px4_project(px4[0].lat_deg, px4[0].lon_deg, origin.lat_deg, origin.lon_deg);
    CHECK((back - w[0].r_N.head<2>()).norm() < 1e-6);
    CHECK(px4[0].height_m == 50.0);
  }
  // The audit's case: 1 km north-east of PX4 SITL's origin, the exact mission lands 2.1 m off in
  // PX4's local frame.
  const qpath::GeodeticOrigin sitl{47.3977, 8.5456, 488.0};
  std::vector<qpath::Waypoint> w(1);
  w[0].r_N = {707.107, 707.107, -20.0};
  const auto exact = qpath::to_geodetic(w, sitl);
  const double off = (px4_project(exact[0].lat_deg, exact[0].lon_deg, sitl.lat_deg, sitl.lon_deg) -
                      w[0].r_N.head<2>())
                         .norm();
  WARN("ellipsoid mission in PX4's local frame: " << off << " m off at 1 km");
  CHECK(off > 1.5);
  CHECK(off < 3.0);
  CHECK(qpath::parse_mission_projection("px4") == qpath::MissionProjection::kPx4Sphere);
  CHECK_THROWS(qpath::parse_mission_projection("sphere"));
}
