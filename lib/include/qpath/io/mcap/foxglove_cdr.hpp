#pragma once
// The Foxglove message types qpath writes, as ROS 2 messages (foxglove_msgs, ros2msg schemas,
// CDR): foxglove_msgs/msg/SceneUpdate (line primitives only) and foxglove_msgs/msg/PoseInFrame.
// Foxglove recognises them by schema name, as it does the JSON ones (foxglove.hpp); the same
// SceneEntity and Line structs describe both. The frames are the JSON ones ("ned" in "enu").

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "qpath/io/mcap/cdr.hpp"
#include "qpath/io/mcap/foxglove.hpp"
#include "qpath/io/mcap/ros2msg.hpp"

namespace qpath::foxglove {

inline constexpr std::string_view kRos2SceneUpdate = "foxglove_msgs/msg/SceneUpdate";  //!< schema
inline constexpr std::string_view kRos2PoseInFrame = "foxglove_msgs/msg/PoseInFrame";  //!< schema

//! The ros2msg schema of foxglove_msgs/msg/SceneUpdate.
std::string scene_update_ros2msg();
//! The ros2msg schema of foxglove_msgs/msg/PoseInFrame.
std::string pose_in_frame_ros2msg();

//! Writes a foxglove_msgs/msg/SceneUpdate that adds or replaces the given entities.
void write_scene_update(CdrWriter& w, const std::vector<SceneEntity>& entities);

//! Writes a foxglove_msgs/msg/PoseInFrame: the pose of a body in frame_id.
void write_pose_in_frame(CdrWriter& w, std::uint64_t timestamp_ns, std::string_view frame_id,
                         const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation);

//! The fixed transform of "ned" (child) in "enu" (parent) at t, for a tf2_msgs/TFMessage.
ros2::StampedTransform ned_in_enu(std::uint64_t timestamp_ns);

//! Writes a tf2_msgs/msg/TFMessage holding ned_in_enu(t) alone (the CDR twin of the JSON
//! write_ned_in_enu).
void write_ned_in_enu(CdrWriter& w, std::uint64_t timestamp_ns);

}  // namespace qpath::foxglove
