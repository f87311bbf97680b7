#pragma once
// Cross-track error: the distance from the vehicle to the nearest point of the sampled path
// near its progress, found by a local descent along the samples from a hint (the previous
// closest point and the reference's arclength), then refined on the neighbouring chords. It is
// a tracking error, not the distance to the whole path: where the path passes near itself (a
// figure eight's crossing, a loop over a straight), a stretch the descent does not reach is not
// counted, however near. Cheap per call: the descent moves a few samples per step in normal
// flight.

#include <cmath>
#include <cstddef>
#include <limits>

#include <Eigen/Core>

#include "qpath/path/path.hpp"

namespace qpath::sim {

//! Whether std::sqrt(d2) < std::sqrt(best2): of two points at squared distances d2 and best2,
//! the first is nearer by its rounded distance (the projection's rule). Mostly without the roots:
//! below best2 (1 - 2^-48) the roots differ by more than 4 ulps, where best2 is not subnormal.
inline bool nearer_by_root(double d2, double best2) {
  if (!(d2 < best2)) return false;
  if (d2 < best2 * (1.0 - 0x1p-48) && best2 >= std::numeric_limits<double>::min()) return true;
  return std::sqrt(d2) < std::sqrt(best2);
}

struct Projection {
  double l_m = 0.0;         //!< arclength of the closest point [m]
  double distance_m = 0.0;  //!< cross-track error [m]
};

class PathProjector {
 public:
  //! Keeps a reference to path (which must outlive the projector).
  explicit PathProjector(const Path& path);
  //! Closest path point to r_N near the previous answer and near l_hint (both searched locally).
  Projection project(const Eigen::Vector3d& r_N, double l_hint_m);

 private:
  std::size_t descend(const Eigen::Vector3d& r_N, std::size_t start) const;
  Projection refine(const Eigen::Vector3d& r_N, std::size_t i) const;
  std::size_t index_of(double l_m) const;
  const Path& path_;
  std::size_t count_;  // distinct samples (closed paths: the last one repeats the first)
  std::size_t last_ = 0;
};

}  // namespace qpath::sim
