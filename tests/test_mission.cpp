// Waypoint missions: the legs stay within the chord tolerance and the spacing, the WGS-84
// positions agree with the ellipsoid's radii of curvature, and the files have what QGC reads.
#include <cmath>
#include <string>

#include <catch2/catch.hpp>

#include "qpath/flight/trajectory.hpp"
#include "qpath/io/mission_qgc.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/path/path_generator.hpp"

namespace {

qpath::Path compile_file(const std::string& relative) {
  return qpath::generate_path(qpath::load_script(std::string(QPATH_SOURCE_DIR) + "/" + relative));
}

double distance_to_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& b) {
  const double s = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (p - (a + s * (b - a))).norm();
}

}  // namespace

TEST_CASE("mission_waypoints: legs within the chord tolerance and the spacing, end to end",
          "[mission]") {
  for (const char* name : {"paths/race_track.yaml", "paths/helix.yaml", "paths/mixed_3d.yaml"}) {
    const qpath::Path path = compile_file(name);
    for (const double tolerance : {0.02, 0.1, 0.5}) {
      qpath::MissionOptions o;
      o.chord_tolerance_m = tolerance;
      o.spacing_m = 25.0;
      const auto w = qpath::mission_waypoints(path, qpath::constant_speed_profile(path, 6.0), o);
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
        CHECK(w[i].l_m - w[i - 1].l_m <= o.spacing_m + 1e-9);
        // At 6 m/s along the arc, a leg's chord is flown a little slower.
        CHECK(w[i].leg_speed_mps <= 6.0 + 1e-9);
        CHECK(w[i].leg_speed_mps > 5.5);
      }
    }
  }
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
