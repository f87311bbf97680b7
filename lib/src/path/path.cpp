#include "qpath/path/path.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "qpath/quaternion_arithmetic.hpp"

namespace qpath {

double PathSample::curvature() const {
  return std::hypot(k1, k2);
}

namespace {

// The coefficients (x, y, z, w) of the unit quaternion of the rotation vector v = (0, v_y, v_z)
// (angle |v|; the rotation of F about its T axis is zero). Below 1e-2 rad (Path::at's rotations
// between neighbouring samples are this small) by its series to |v|^4, without a sine, cosine,
// root or division: the remainder, |v|^6 / 46080 < 2.2e-17, is below the last bit of 1.
Eigen::Vector4d rotation_quaternion(double v_y, double v_z) {
  const double t = v_y * v_y + v_z * v_z;  // Eigen's squaredNorm of v: (0 + v_y^2) + v_z^2
  if (t < 1e-4) {
    const double cosine = 1.0 - t * (1.0 / 8.0 - t / 384.0);  // cos(|v| / 2)
    const double sine = 0.5 - t * (1.0 / 48.0 - t / 3840.0);  // sin(|v| / 2) / |v|
    return {0.0, sine * v_y, sine * v_z, cosine};             // sine > 0: sine * 0 is +0
  }
  const double angle = std::sqrt(t);
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d(0.0, v_y, v_z) / angle))
      .coeffs();
}

}  // namespace

PathSample Path::at(double l_m) const {
  if (samples.empty()) return {};
  l_m = std::clamp(l_m, 0.0, length_m());
  const std::size_t last = samples.size() - 1;
  std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(std::lround(l_m / step_m)), last);
  // The final sample may sit off the grid: pick whichever neighbour is nearest.
  if (i < last && std::abs(samples[i + 1].l_m - l_m) < std::abs(samples[i].l_m - l_m)) ++i;
  if (i > 0 && std::abs(samples[i - 1].l_m - l_m) < std::abs(samples[i].l_m - l_m)) --i;
  const PathSample& p = samples[i];
  const double s = l_m - p.l_m;

  PathSample out = p;
  out.l_m = l_m;
  out.k1 = p.k1 + s * (p.dk1 + 0.5 * s * p.ddk1);
  out.k2 = p.k2 + s * (p.dk2 + 0.5 * s * p.ddk2);
  out.dk1 = p.dk1 + s * p.ddk1;
  out.dk2 = p.dk2 + s * p.ddk2;
  // Rotation of F over s: the integral of (0, -k2, k1), to third order in s.
  const double s2 = s * s / 2.0, s3 = s * s * s / 6.0;
  const double turn1 = p.k1 * s + p.dk1 * s2 + p.ddk1 * s3;
  const double turn2 = p.k2 * s + p.dk2 * s2 + p.ddk2 * s3;
  if (turn1 != 0.0 || turn2 != 0.0) {
    const Eigen::Vector4d turn = rotation_quaternion(-turn2, turn1);
    out.q_NF.coeffs() = quaternion_product(p.q_NF, turn[0], turn[1], turn[2], turn[3]);
  }
  // r(l + s) = r + T s + T' s^2/2 + T'' s^3/6 with T' = k1 N1 + k2 N2 and
  // T'' = k1' N1 + k2' N2 - |k|^2 T (eq 2).
  // Component by component (as Eigen's sums are: the same bits), in scalars.
  const RotationColumns F = rotation_columns(p.q_NF);  // T, N1, N2
  const double k_squared = p.k1 * p.k1 + p.k2 * p.k2;
  for (int c = 0; c < 3; ++c) {
    const double T = F.x[c], N1 = F.y[c], N2 = F.z[c];
    const double dT = p.k1 * N1 + p.k2 * N2;
    const double ddT = (p.dk1 * N1 + p.dk2 * N2) - k_squared * T;
    out.r_N[c] = ((p.r_N[c] + s * T) + s2 * dT) + s3 * ddT;
  }
  return out;
}

namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
}  // namespace

double heading_deg(const Eigen::Vector3d& T_N) {
  return std::atan2(T_N.y(), T_N.x()) * kRadToDeg;
}

double climb_deg(const Eigen::Vector3d& T_N) {
  return std::asin(std::clamp(-T_N.z(), -1.0, 1.0)) * kRadToDeg;
}

double angle_between_rad(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

ClosureError closure_error(const Path& path) {
  if (path.samples.empty()) return {};
  return closure_error(path.samples.front(), path.samples.back());
}

ClosureError closure_error(const PathSample& first, const PathSample& last) {
  const Eigen::Vector3d t0 = first.T(), t1 = last.T();
  return {(last.r_N - first.r_N).norm(), angle_between_rad(t0, t1)};
}

bool ends_meet(const ClosureError& closure, double length_m, double step_m,
               double max_curvature_1pm) {
  // (Fourth order: the integrator's error over L is about L (h k_max)^4.)
  const double coarse = std::pow(step_m * max_curvature_1pm, 4);
  return closure.position_m <= (1e-9 + coarse) * length_m + 1e-9 &&
         closure.direction_rad <= 1e-6 + coarse * max_curvature_1pm * length_m;
}

bool ends_meet(const Path& path) {
  double k_max = 0.0;
  for (const PathSample& s : path.samples) k_max = std::max(k_max, s.curvature());
  return ends_meet(closure_error(path), path.length_m(), path.step_m, k_max);
}

}  // namespace qpath
