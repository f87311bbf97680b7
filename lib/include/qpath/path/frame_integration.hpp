#pragma once
// The parallel-transport frame driven by the filtered curvature: one RK4 step of eq 10 (shared by
// the path generator and the command solver), and the frame after a stretch of desired curvature
// or after the filter's transient has died out ("settled"), without sampling a path.

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "qpath/path/curvature_filter.hpp"

namespace qpath {

//! A stretch of path with one desired-curvature law (the input of eq 11).
struct Segment {
  DesiredCurvature kd;
  double length_m = 0.0;  //!< [m]
};

//! A transient left by an earlier command whose filter ran at another omega_n: it decays with
//! zero input at that omega_n.
struct Transient {
  CurvatureState x;
  double omega_n_1pm = 1.0;  //!< [1/m]
};

//! The curvature filter's state (eq 11): the current command's filter, at its omega_n, plus the
//! transients of earlier commands that ran at other omega_n, each decaying at its own. Eq 11 is
//! linear, so the curvature is their sum, and each command's curvature keeps its own area.
struct FilterState {
  CurvatureState active;
  std::vector<Transient> inherited;
  Complex k() const;   //!< total curvature k1 + i k2 [1/m]
  Complex dk() const;  //!< total dk/dl [1/m^2]
  //! Total d2k/dl2 for the desired curvature k_desired of the active filter at omega_n [1/m^3].
  Complex ddk(Complex k_desired, double omega_n_1pm) const;
};

//! The largest curvature or rate on a segment that starts with the filter in `filter` (at
//! omega_n): what RK4's step must be small against [1/m].
double fastest_scale(const Segment& segment, const FilterState& filter, double omega_n_1pm);

//! Whether kd is constant along its segment (no slope, no rotating phasor).
bool is_constant(const DesiredCurvature& kd);

//! Whether the filter has settled on the constant desired curvature k_desired (at omega_n): no
//! inherited transient, and what the active one still has to turn below area_rad [rad].
bool settled_on(const FilterState& filter, Complex k_desired, double omega_n_1pm, double area_rad);

//! The filter for a command at omega_new after one at omega_before: the same state while omega_n
//! stays; otherwise the running filter becomes an inherited transient and a new one starts at
//! rest. Transients below double precision are dropped.
FilterState hand_over(FilterState filter, double omega_before_1pm, double omega_new_1pm);

//! Half steps of ds / 2 for each inherited transient of the filter, for advance_inherited.
std::vector<FilterStep> inherited_half_steps(const FilterState& filter, double ds_m);

//! Advances every inherited transient (zero input, its own omega_n) over one step made of two of
//! its half steps; returns middle_k plus their curvatures at the middle of the step [1/m].
Complex advance_inherited(FilterState& filter, const std::vector<FilterStep>& half_steps,
                          Complex middle_k);

//! The frame and the curvature filter's state at one place on a path.
struct FrameState {
  Eigen::Quaterniond q_NF = Eigen::Quaterniond::Identity();  //!< F -> N, unit
  FilterState filter;
  Eigen::Vector3d T() const { return q_NF * Eigen::Vector3d::UnitX(); }  //!< tangent, eq 1
};

//! dq/dl = 1/2 q o (0, 0, -k2, k1), eq 10 (q need not be unit).
inline Eigen::Quaterniond frame_rate(const Eigen::Quaterniond& q, Complex k) {
  const double wy = -k.imag(), wz = k.real();
  return Eigen::Quaterniond(0.5 * (-q.y() * wy - q.z() * wz), 0.5 * (q.y() * wz - q.z() * wy),
                            0.5 * (q.w() * wy - q.x() * wz), 0.5 * (q.w() * wz + q.x() * wy));
}

//! One classical RK4 step of eq 10 over ds, with the exact filtered curvature at the start (k0),
//! middle (km) and end (k1) of the step; returns q after the step, renormalized. on_stage(q_i, w_i)
//! is called with each stage's quaternion and RK4 weight (1, 2, 2, 1), e.g. to integrate eq 9.
template <class OnStage>
inline Eigen::Quaterniond frame_rk4_step(const Eigen::Quaterniond& q, Complex k0, Complex km,
                                         Complex k1, double ds, OnStage&& on_stage) {
  auto plus = [](const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double scale) {
    return Eigen::Quaterniond(a.coeffs() + scale * b.coeffs());
  };
  const Eigen::Quaterniond dq1 = frame_rate(q, k0);
  on_stage(q, 1.0);
  const Eigen::Quaterniond q2 = plus(q, dq1, 0.5 * ds);
  const Eigen::Quaterniond dq2 = frame_rate(q2, km);
  on_stage(q2, 2.0);
  const Eigen::Quaterniond q3 = plus(q, dq2, 0.5 * ds);
  const Eigen::Quaterniond dq3 = frame_rate(q3, km);
  on_stage(q3, 2.0);
  const Eigen::Quaterniond q4 = plus(q, dq3, ds);
  const Eigen::Quaterniond dq4 = frame_rate(q4, k1);
  on_stage(q4, 1.0);
  return Eigen::Quaterniond(
             q.coeffs() +
             ds / 6.0 * (dq1.coeffs() + 2.0 * dq2.coeffs() + 2.0 * dq3.coeffs() + dq4.coeffs()))
      .normalized();
}

//! The same step for the frame alone.
inline Eigen::Quaterniond frame_rk4_step(const Eigen::Quaterniond& q, Complex k0, Complex km,
                                         Complex k1, double ds) {
  return frame_rk4_step(q, k0, km, k1, ds, [](const Eigen::Quaterniond&, double) {});
}

//! The frame rotated by the constant curvature k over the arclength s (exact: a rotation about
//! the fixed F axis (0, -k2, k1) by |k| s).
Eigen::Quaterniond rotate_by_constant_curvature(const Eigen::Quaterniond& q_NF, Complex k,
                                                double s_m);

//! The frame and filter state after the segments, starting from x, with the active filter at
//! omega (eq 10, 11). RK4 with steps of at most 0.01 m and 1 % of the shortest length scale
//! (1/omega_n, 1/|k|), about 1e-12 rad per radian turned, each times step_scale (a search that
//! needs less: the error grows as its 4th power); where a constant segment's filter has settled
//! the rest is rotated exactly.
FrameState integrate_frame(FrameState x, const std::vector<Segment>& segments, double omega_n_1pm,
                           double step_scale = 1.0);

//! The frame once the filter's transient from x has died out with zero desired curvature:
//! where a straight after this point would point (eq 10, 11). Exact rotation by the pending area
//! (k' + 2 w k) / w^2 when the transient stays in one plane, integrated otherwise (steps as
//! integrate_frame's).
FrameState settle_frame(const FrameState& x, double omega_n_1pm, double step_scale = 1.0);

//! The rotation still to come from a filter's transient with zero input, as a complex area: the
//! integral of k from here on, (k' + 2 w k) / w^2 [rad].
Complex pending_area(const CurvatureState& x, double omega_n_1pm);
//! The same for the whole filter, the active part at omega_n [rad].
Complex pending_area(const FilterState& filter, double omega_n_1pm);

//! How much of the filter's transients (active part at omega_n) lies outside the plane of the
//! unit curvature direction: the parts of k / w + k' / w^2 across it, summed [rad]. Zero when the
//! transients stay in that plane.
double out_of_plane(const FilterState& filter, double omega_n_1pm, Complex direction);

}  // namespace qpath
