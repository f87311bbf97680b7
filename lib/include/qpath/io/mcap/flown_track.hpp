#pragma once
// The flown track of a simulated flight, for drawing in a 3D scene with bounded memory: a point
// whenever the vehicle has moved kSimTrackSpacing_m from the last one; past kSimTrackMaxPoints
// the track is thinned to every other point (keeping the first and the newest) and the spacing
// doubled, so that a long flight keeps its whole shape in at most that many points.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "qpath/io/mcap/foxglove.hpp"

namespace qpath {

inline constexpr double kSimTrackSpacing_m = 0.1;        //!< initial spacing of track points [m]
inline constexpr std::size_t kSimTrackMaxPoints = 5000;  //!< track points kept at most

class FlownTrack {
 public:
  //! Takes the vehicle's position; keeps it if it is far enough from the last kept point.
  void add(const Eigen::Vector3d& position);
  //! The kept points, then `newest` if it is not the last of them (the line to draw).
  std::vector<Eigen::Vector3d> line_to(const Eigen::Vector3d& newest) const;
  //! The current spacing between kept points [m].
  double spacing_m() const { return spacing_m_; }

 private:
  std::vector<Eigen::Vector3d> points_;
  double spacing_m_ = kSimTrackSpacing_m;
};

//! The track as the scene entity "track": an orange line strip in "ned" through its points and
//! `newest`, at log time timestamp_ns.
foxglove::SceneEntity track_scene_entity(const FlownTrack& track, const Eigen::Vector3d& newest,
                                         std::uint64_t timestamp_ns);

}  // namespace qpath
