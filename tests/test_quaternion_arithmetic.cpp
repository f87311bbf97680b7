// The scalar quaternion arithmetic (quaternion_arithmetic.hpp) and the code written with it
// (Path::at, path_reference) give the very bits of the Eigen expressions they replace, on seeded
// random inputs: the recorded flights and fits depend on it, and a new Eigen could change it.
#include <catch2/catch.hpp>

#include <bit>
#include <cstdint>
#include <random>

#include <Eigen/Geometry>

#include "path_test_support.hpp"
#include "qpath/quaternion_arithmetic.hpp"
#include "qpath/sim/plant.hpp"
#include "qpath/sim/reference_model.hpp"

namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

// The same double, bit for bit (a signed zero included).
bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

template <class A, class B>
bool same_bits(const A& a, const B& b) {
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (!same_bits(a[i], b[i])) return false;
  }
  return a.size() == b.size();
}

// A random quaternion: unit, or scaled by up to 2 (Eigen's formulas do not assume a unit one).
Quaterniond random_quaternion(std::mt19937& rng, bool unit) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> scale(0.5, 2.0);
  Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  q.normalize();
  if (!unit) q.coeffs() *= scale(rng);
  return q;
}

}  // namespace

TEST_CASE("rotation_columns: Eigen's toRotationMatrix, bit for bit") {
  std::mt19937 rng(20261224);
  for (int i = 0; i < 2000; ++i) {
    const Quaterniond q = random_quaternion(rng, i % 2 == 0);
    const Eigen::Matrix3d R = q.toRotationMatrix();
    const qpath::RotationColumns F = qpath::rotation_columns(q);
    INFO("quaternion " << q.coeffs().transpose());
    CHECK(same_bits(F.x, R.col(0)));
    CHECK(same_bits(F.y, R.col(1)));
    CHECK(same_bits(F.z, R.col(2)));
  }
}

TEST_CASE("quaternion_product: Eigen's quaternion product, bit for bit") {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 2000; ++i) {
    const Quaterniond a = random_quaternion(rng, i % 2 == 0), b = random_quaternion(rng, true);
    INFO("a " << a.coeffs().transpose() << ", b " << b.coeffs().transpose());
    CHECK(same_bits(qpath::quaternion_product(a, b.x(), b.y(), b.z(), b.w()), (a * b).coeffs()));
    // A pure quaternion (0, w), as the plant's q o (0, omega).
    const Vector3d w(normal(rng), normal(rng), normal(rng));
    const Quaterniond pure(0.0, w.x(), w.y(), w.z());
    CHECK(same_bits(qpath::sim::times_pure(a, w), (a * pure).coeffs()));
  }
}

TEST_CASE("Path::at and path_reference: the Eigen expressions of eq 2, 3, 5 and 8, bit for bit") {
  // Curvature in both normal directions, changing along the path (a helix, a climb, turns).
  const qpath::Path path =
      qpath::generate_path(qpath::load_script(qpath::test::source_path("paths/mixed_3d.yaml")));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> along(0.0, path.length_m() - path.step_m);
  std::uniform_real_distribution<double> speed(0.0, 20.0), accel(-5.0, 5.0), jerk(-30.0, 30.0);
  for (int i = 0; i < 3000; ++i) {
    const double l = along(rng);
    INFO("l = " << l << " m");
    // The grid sample nearest to l, which Path::at expands from.
    const auto nearest = static_cast<std::size_t>(std::lround(l / path.step_m));
    const qpath::PathSample& p = path.samples[nearest];
    const double s = l - p.l_m, s2 = s * s / 2.0, s3 = s * s * s / 6.0;
    const Eigen::Matrix3d R = p.q_NF.toRotationMatrix();
    const Vector3d T = R.col(0), N1 = R.col(1), N2 = R.col(2);
    const Vector3d dT = p.k1 * N1 + p.k2 * N2;
    const Vector3d ddT = p.dk1 * N1 + p.dk2 * N2 - (p.k1 * p.k1 + p.k2 * p.k2) * T;
    const qpath::PathSample at = path.at(l);
    CHECK(same_bits(at.r_N, Vector3d(p.r_N + s * T + s2 * dT + s3 * ddT)));
    // The frame turned by the rotation vector (0, -turn2, turn1), its quaternion by the series
    // (the turns between neighbouring samples are small), times p's by Eigen's product.
    const double turn1 = p.k1 * s + p.dk1 * s2 + p.ddk1 * s3;
    const double turn2 = p.k2 * s + p.dk2 * s2 + p.ddk2 * s3;
    const Vector3d v(0.0, -turn2, turn1);
    const double t = v.squaredNorm();
    REQUIRE(t < 1e-4);
    const double cosine = 1.0 - t * (1.0 / 8.0 - t / 384.0);
    const double sine = 0.5 - t * (1.0 / 48.0 - t / 3840.0);
    const Quaterniond turned =
        p.q_NF * Quaterniond(cosine, sine * v.x(), sine * v.y(), sine * v.z());
    CHECK(same_bits(at.q_NF.coeffs(), turned.coeffs()));

    const double l_dot = speed(rng), l_ddot = accel(rng), l_dddot = jerk(rng);
    const qpath::sim::TrajectoryPoint ref =
        qpath::sim::path_reference(path, l, l_dot, l_ddot, l_dddot);
    const Eigen::Matrix3d R_NF = at.q_NF.toRotationMatrix();
    const double l_dot2 = l_dot * l_dot, l_dot3 = l_dot2 * l_dot;
    CHECK(same_bits(ref.r_N, at.r_N));
    CHECK(same_bits(ref.T_N, R_NF.col(0)));
    CHECK(same_bits(ref.v_N, Vector3d(R_NF.col(0) * l_dot)));
    CHECK(same_bits(ref.a_N, Vector3d(R_NF * Vector3d(l_ddot, at.k1 * l_dot2, at.k2 * l_dot2))));
    const Vector3d jerk_F(l_dddot - l_dot3 * (at.k1 * at.k1 + at.k2 * at.k2),
                          at.dk1 * l_dot3 + 3.0 * at.k1 * l_dot * l_ddot,
                          at.dk2 * l_dot3 + 3.0 * at.k2 * l_dot * l_ddot);
    CHECK(same_bits(ref.j_N, Vector3d(R_NF * jerk_F)));
  }
}
