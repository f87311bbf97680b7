#pragma once
// The path where the filtered curvature is constant (a settled straight or turn): eq 9 and 10
// solved in closed form. The frame turns about the fixed F axis (0, -k2, k1) / |k| by |k| s, and
// the position runs on a circle of radius 1 / |k| in the plane of T and the curvature direction
// (a straight line for k = 0). Written in the half angle of that rotation, a unit complex number
// (cos, sin) of |k| s / 2, which a caller walking a grid advances by one product per step.

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "qpath/path/curvature_filter.hpp"

namespace qpath {

class ConstantCurvatureArc {
 public:
  //! The arc that starts at r0_N with the unit frame q0_NF and has the constant curvature k.
  ConstantCurvatureArc(const Eigen::Quaterniond& q0_NF, const Eigen::Vector3d& r0_N, Complex k)
      : q0_(q0_NF.coeffs()), r0_(r0_N), magnitude_(std::abs(k)) {
    const Eigen::Quaterniond q0 = q0_NF;
    tangent_ = q0 * Eigen::Vector3d::UnitX();
    if (magnitude_ == 0.0) return;
    // q0 o (0, u): the part of the frame that grows with the sine of the half angle.
    const Eigen::Quaterniond axis_F(0.0, 0.0, -k.imag() / magnitude_, k.real() / magnitude_);
    q_sine_ = (q0 * axis_F).coeffs();
    // Where the curvature points (u x e1 in F, rotated to N).
    normal_ = q0 * Eigen::Vector3d(0.0, k.real() / magnitude_, k.imag() / magnitude_);
  }

  //! (cos, sin) of the half angle |k| s / 2 turned over the arclength s from the start.
  Complex half_turn(double s_m) const { return std::polar(1.0, 0.5 * magnitude_ * s_m); }

  //! The frame at the half angle `half`: q0 o (cos, sin u) (eq 10 for constant k).
  Eigen::Quaterniond frame(Complex half) const {
    if (magnitude_ == 0.0) return Eigen::Quaterniond(q0_);
    return Eigen::Quaterniond(half.real() * q0_ + half.imag() * q_sine_);
  }

  //! The position at the arclength s_m and its half angle `half` (eq 9 for constant k):
  //! r0 + (sin(|k| s) T0 + (1 - cos(|k| s)) N0) / |k|, by sin = 2 s c and 1 - cos = 2 s^2.
  Eigen::Vector3d position(double s_m, Complex half) const {
    if (magnitude_ == 0.0) return r0_ + s_m * tangent_;
    const double c = half.real(), s = half.imag();
    return r0_ + (2.0 * s * c / magnitude_) * tangent_ + (2.0 * s * s / magnitude_) * normal_;
  }

 private:
  Eigen::Vector4d q0_;       // the start frame's coefficients (x, y, z, w)
  Eigen::Vector3d r0_;       // [m]
  double magnitude_;         // |k| [1/m]
  Eigen::Vector3d tangent_;  // T at the start
  Eigen::Vector4d q_sine_ = Eigen::Vector4d::Zero();
  Eigen::Vector3d normal_ = Eigen::Vector3d::Zero();
};

}  // namespace qpath
