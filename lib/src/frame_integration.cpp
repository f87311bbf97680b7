#include "qpath/frame_integration.hpp"

#include <algorithm>
#include <cmath>

namespace qpath {

namespace {

// Below this the transient's remaining rotation is beneath double precision [rad].
constexpr double kSettledArea = 1e-17;
// A transient longer than this many 1/omega_n has decayed below kSettledArea (e^-45 * 46).
constexpr double kSettleLengths = 45.0;
// Steps are at most this fraction of the shortest length scale (1/omega_n, 1/|k|, 1/rate), which
// keeps RK4's rotation error near 1e-12 rad per radian turned.
constexpr double kStepPerScale = 0.01;

bool is_constant(const DesiredCurvature& kd) {
  return kd.slope == Complex(0.0, 0.0) && kd.phasor == Complex(0.0, 0.0);
}

// Largest curvature or rate on the segment, for the step size [1/m].
double fastest_scale(const Segment& segment, double omega) {
  const DesiredCurvature& kd = segment.kd;
  return std::max({omega, std::abs(kd.offset) + std::abs(kd.slope) * segment.length_m +
                              std::abs(kd.phasor) * std::abs(filter_gain(omega, kd.rate_1pm)),
                   std::abs(kd.rate_1pm)});
}

}  // namespace

Complex pending_area(const CurvatureState& x, double omega_n_1pm) {
  return (x.dk + 2.0 * omega_n_1pm * x.k) / (omega_n_1pm * omega_n_1pm);
}

Eigen::Quaterniond rotate_by_constant_curvature(const Eigen::Quaterniond& q_NF, Complex k,
                                                double s_m) {
  const double magnitude = std::abs(k);
  if (magnitude == 0.0 || s_m == 0.0) return q_NF;
  const Eigen::Vector3d axis_F(0.0, -k.imag() / magnitude, k.real() / magnitude);
  return (q_NF * Eigen::Quaterniond(Eigen::AngleAxisd(magnitude * s_m, axis_F))).normalized();
}

FrameState integrate_frame(FrameState x, const std::vector<Segment>& segments, double omega,
                           double max_step_m) {
  for (const Segment& segment : segments) {
    if (!(segment.length_m > 0.0)) continue;
    const double h = std::min(max_step_m, kStepPerScale / fastest_scale(segment, omega));
    const auto steps = static_cast<long long>(std::ceil(segment.length_m / h));
    const double ds = segment.length_m / static_cast<double>(steps);
    const FilterStep half(omega, 0.5 * ds);
    const bool constant = is_constant(segment.kd);
    double s = 0.0;
    for (long long i = 0; i < steps; ++i) {
      if (constant && std::abs(x.k.k - segment.kd.offset) / omega + std::abs(x.k.dk) /
                                                                         (omega * omega) <
                          kSettledArea) {
        // Settled on a constant input: the rest is a rotation about a fixed axis.
        x.q_NF = rotate_by_constant_curvature(x.q_NF, segment.kd.offset, segment.length_m - s);
        x.k = {segment.kd.offset, 0.0};
        break;
      }
      const CurvatureState middle = half.advance(x.k, segment.kd, s);
      const CurvatureState end = half.advance(middle, segment.kd, s + 0.5 * ds);
      x.q_NF = frame_rk4_step(x.q_NF, x.k.k, middle.k, end.k, ds);
      x.k = end;
      s = static_cast<double>(i + 1) * ds;
    }
  }
  return x;
}

FrameState settle_frame(const FrameState& x, double omega) {
  const Complex area = pending_area(x.k, omega);
  // The transient (A + B s) e^(-w s) stays in one plane when k and k' are parallel.
  const double out_of_plane =
      std::abs((x.k.k * std::conj(x.k.dk)).imag()) / (omega * omega * omega);
  if (out_of_plane < kSettledArea) {
    return {rotate_by_constant_curvature(x.q_NF, area, 1.0), {}};
  }
  FrameState settled = integrate_frame(x, {{{}, kSettleLengths / omega}}, omega);
  settled.q_NF = rotate_by_constant_curvature(settled.q_NF, pending_area(settled.k, omega), 1.0);
  settled.k = {};
  return settled;
}

}  // namespace qpath
