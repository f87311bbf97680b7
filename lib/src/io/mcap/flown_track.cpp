#include "qpath/io/mcap/flown_track.hpp"

namespace qpath {

void FlownTrack::add(const Eigen::Vector3d& position) {
  if (!points_.empty() && (position - points_.back()).norm() < spacing_m_) return;
  points_.push_back(position);
  if (points_.size() > kSimTrackMaxPoints) {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < points_.size(); i += 2) points_[kept++] = points_[i];
    if ((points_.size() - 1) % 2 != 0) points_[kept++] = points_.back();
    points_.resize(kept);
    spacing_m_ *= 2.0;
  }
}

std::vector<Eigen::Vector3d> FlownTrack::line_to(const Eigen::Vector3d& newest) const {
  std::vector<Eigen::Vector3d> line = points_;
  if (line.empty() || line.back() != newest) line.push_back(newest);
  return line;
}

foxglove::SceneEntity track_scene_entity(const FlownTrack& track, const Eigen::Vector3d& newest,
                                         std::uint64_t timestamp_ns) {
  foxglove::SceneEntity entity;
  entity.timestamp_ns = timestamp_ns;
  entity.id = "track";
  foxglove::Line line;
  line.color = {1.0, 0.45, 0.0, 1.0};
  line.points = track.line_to(newest);
  entity.lines.push_back(std::move(line));
  return entity;
}

}  // namespace qpath
