#pragma once
// Eigen's quaternion arithmetic written out in scalars, operation for operation (the same bits).
// Eigen builds a rotation matrix, or a product's operand, in memory one coefficient at a time and
// then reads it back two at a time; such a read cannot be forwarded from the stores and waits for
// them. On the simulator's hot path and in Path::at those waits cost more than the arithmetic.
// The same bits hold for Eigen 3.4 vectorized with SSE2 and without FMA (the build's plain
// x86-64): tests/test_quaternion_arithmetic.cpp checks them against Eigen's own expressions.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace qpath {

//! The columns of a rotation matrix: R = [x y z].
struct RotationColumns {
  Eigen::Vector3d x, y, z;
};

//! The columns of R(q) for a unit q; for any q, the bits of Eigen's toRotationMatrix().
inline RotationColumns rotation_columns(const Eigen::Quaterniond& q) {
  const double tx = 2.0 * q.x(), ty = 2.0 * q.y(), tz = 2.0 * q.z();
  const double twx = tx * q.w(), twy = ty * q.w(), twz = tz * q.w();
  const double txx = tx * q.x(), txy = ty * q.x(), txz = tz * q.x();
  const double tyy = ty * q.y(), tyz = tz * q.y(), tzz = tz * q.z();
  return {{1.0 - (tyy + tzz), txy + twz, txz - twy},
          {txy - twz, 1.0 - (txx + tzz), tyz + twx},
          {txz + twy, tyz - twx, 1.0 - (txx + tyy)}};
}

//! The coefficients (x, y, z, w) of the product a o b, b given by its coefficients: Eigen's SSE2
//! quaternion product, operation for operation (zero terms included).
inline Eigen::Vector4d quaternion_product(const Eigen::Quaterniond& a, double bx, double by,
                                          double bz, double bw) {
  const double ax = a.x(), ay = a.y(), az = a.z(), aw = a.w();
  return {(aw * bx + ay * bz) - (az * by - ax * bw), (aw * by + ay * bw) + (az * bx - ax * bz),
          (aw * bz - ay * bx) + (az * bw + ax * by), (aw * bw - ay * by) - (az * bz + ax * bx)};
}

}  // namespace qpath
