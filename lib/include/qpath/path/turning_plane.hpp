#pragma once
// Where the filtered curvature keeps one direction d (a level turn, a vertical loop, a straight
// between them, a settled turn), eq 9 and 10 stay in one plane: the frame turns about the fixed F
// axis u = (0, -d2, d1) by theta, the integral of the curvature along d, and the tangent turns
// in the plane of T0 and N0 = R(q0) (0, d1, d2). So q = q0 o (cos, sin u) of theta / 2, and
// T = cos(theta) T0 + sin(theta) N0. Both are written with the half angle as a unit complex
// number z = (cos, sin) of theta / 2.
//   TurningPlane          the plane and its mapping from z to the frame, from (a, b) to a point
//   ConstantCurvatureArc  constant curvature: theta = |k| s, the path a circle, in closed form
//   PlanarFrame           any curvature along d: RK4 on z and on the position in the plane

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "qpath/path/curvature_filter.hpp"

namespace qpath {

//! z brought back to |z| = 1 after a step that kept it near (RK4, a product of unit numbers):
//! by one Newton step where |z|^2 = 1 + e is within 1e-8 of 1 (its error, 3 e^2 / 4, is then
//! below the last bit), by the division after a long step.
inline Complex unit_again(Complex z) {
  const double norm2 = std::norm(z);
  return std::abs(norm2 - 1.0) < 1e-8 ? z * (0.5 * (3.0 - norm2)) : z / std::sqrt(norm2);
}

//! The plane of a path that turns along the unit curvature direction d from the frame q0 at r0.
class TurningPlane {
 public:
  TurningPlane(const Eigen::Quaterniond& q0_NF, const Eigen::Vector3d& r0_N, Complex d)
      : q0_(q0_NF.coeffs()), r0_(r0_N) {
    tangent_ = q0_NF * Eigen::Vector3d::UnitX();
    // q0 o (0, u): the part of the frame that grows with the sine of the half angle.
    q_sine_ = (q0_NF * Eigen::Quaterniond(0.0, 0.0, -d.imag(), d.real())).coeffs();
    normal_ = q0_NF * Eigen::Vector3d(0.0, d.real(), d.imag());  // u x e1, rotated to N
  }

  //! The frame at the half angle z: q0 o (Re z, Im z u) (eq 10 in the plane).
  Eigen::Quaterniond frame(Complex z) const {
    return Eigen::Quaterniond(z.real() * q0_ + z.imag() * q_sine_);
  }
  //! The point r0 + a T0 + b N0 [m].
  Eigen::Vector3d point(double a_m, double b_m) const {
    return r0_ + a_m * tangent_ + b_m * normal_;
  }

 private:
  Eigen::Vector4d q0_;       // the start frame's coefficients (x, y, z, w)
  Eigen::Vector3d r0_;       // [m]
  Eigen::Vector3d tangent_;  // T0
  Eigen::Vector4d q_sine_;
  Eigen::Vector3d normal_;  // N0
};

//! The path from q0, r0 with the constant curvature k, in closed form.
class ConstantCurvatureArc {
 public:
  ConstantCurvatureArc(const Eigen::Quaterniond& q0_NF, const Eigen::Vector3d& r0_N, Complex k)
      : plane_(q0_NF, r0_N, k == Complex(0.0, 0.0) ? Complex(1.0, 0.0) : k / std::abs(k)),
        magnitude_(std::abs(k)) {}

  //! (cos, sin) of the half angle |k| s / 2 turned over the arclength s from the start.
  Complex half_turn(double s_m) const { return std::polar(1.0, 0.5 * magnitude_ * s_m); }

  //! The frame at the half angle `half` (eq 10 for constant k).
  Eigen::Quaterniond frame(Complex half) const { return plane_.frame(half); }

  //! The position at the arclength s_m and its half angle `half` (eq 9 for constant k):
  //! r0 + (sin(|k| s) T0 + (1 - cos(|k| s)) N0) / |k|, by sin = 2 s c and 1 - cos = 2 s^2.
  Eigen::Vector3d position(double s_m, Complex half) const {
    if (magnitude_ == 0.0) return plane_.point(s_m, 0.0);
    const double c = half.real(), s = half.imag();
    return plane_.point(2.0 * s * c / magnitude_, 2.0 * s * s / magnitude_);
  }

 private:
  TurningPlane plane_;
  double magnitude_;  // |k| [1/m]
};

//! The frame and position along a path whose curvature kappa d keeps the direction d, integrated
//! by RK4 in the plane: the same steps as frame_rk4_step's on q and eq 9's on r (the quaternion
//! system restricted to the plane is this one), in two coordinates instead of four.
class PlanarFrame {
 public:
  PlanarFrame(const Eigen::Quaterniond& q0_NF, const Eigen::Vector3d& r0_N, Complex d)
      : plane_(q0_NF, r0_N, d) {}

  //! One RK4 step over ds for the curvature along d at the step's start, middle and end [1/m].
  void step(double kappa0, double kappa_m, double kappa1, double ds) {
    // z' = i kappa / 2 z; the tangent in the plane is z^2 = (cos, sin) of theta.
    const auto rate = [](double kappa, Complex z) {
      return Complex(-0.5 * kappa * z.imag(), 0.5 * kappa * z.real());
    };
    const auto square = [](Complex z) {
      return Complex(z.real() * z.real() - z.imag() * z.imag(), 2.0 * z.real() * z.imag());
    };
    const Complex z1 = z_, d1 = rate(kappa0, z1);
    const Complex z2 = z1 + (0.5 * ds) * d1, d2 = rate(kappa_m, z2);
    const Complex z3 = z1 + (0.5 * ds) * d2, d3 = rate(kappa_m, z3);
    const Complex z4 = z1 + ds * d3, d4 = rate(kappa1, z4);
    const Complex tangents = square(z1) + 2.0 * square(z2) + 2.0 * square(z3) + square(z4);
    const Complex next = z1 + (ds / 6.0) * (d1 + 2.0 * d2 + 2.0 * d3 + d4);
    z_ = unit_again(next);
    // Compensated (Kahan) summation of the position in the plane, as the 3D integration's.
    const Complex increment = (ds / 6.0) * tangents - rounding_;
    const Complex sum = position_ + increment;
    rounding_ = (sum - position_) - increment;
    position_ = sum;
  }

  //! The frame now.
  Eigen::Quaterniond frame() const { return plane_.frame(z_); }
  //! The position now [m].
  Eigen::Vector3d position() const { return plane_.point(position_.real(), position_.imag()); }

 private:
  TurningPlane plane_;
  Complex z_{1.0, 0.0};         // half angle turned
  Complex position_{0.0, 0.0};  // along T0 and N0 [m]
  Complex rounding_{0.0, 0.0};  // what the compensated sum owes
};

}  // namespace qpath
