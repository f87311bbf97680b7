#include "qpath/io/mcap/log_channels.hpp"

#include "qpath/io/mcap/foxglove_cdr.hpp"
#include "qpath/io/mcap/ros2msg.hpp"

namespace qpath {

LogChannels::LogChannels(McapWriter& mcap, MessageEncoding encoding)
    : mcap_(mcap), encoding_(encoding) {}

std::uint16_t LogChannels::add(std::string_view topic, const ChannelSchema& schema) {
  if (encoding_ == MessageEncoding::cdr) {
    return ros2::add_cdr_channel(mcap_, schema.ros2_name, schema.ros2msg(), topic);
  }
  return add_json_channel(mcap_, topic, schema.json_name, schema.jsonschema());
}

void LogChannels::write_scene(std::uint16_t channel, std::uint64_t t_ns,
                              const std::vector<foxglove::SceneEntity>& entities) {
  write(channel, t_ns, [&](auto& w) { foxglove::write_scene_update(w, entities); });
}

void LogChannels::write_ned_in_enu(std::uint16_t channel, std::uint64_t t_ns) {
  write(channel, t_ns, [&](auto& w) { foxglove::write_ned_in_enu(w, t_ns); });
}

void LogChannels::write_pose(std::uint16_t channel, std::uint64_t t_ns,
                             const Eigen::Vector3d& position,
                             const Eigen::Quaterniond& orientation) {
  write(channel, t_ns, [&](auto& w) {
    foxglove::write_pose_in_frame(w, t_ns, foxglove::kNedFrame, position, orientation);
  });
}

const ChannelSchema& scene_schema() {
  static const ChannelSchema schema{foxglove::kSceneUpdate, foxglove::scene_update_schema,
                                    foxglove::kRos2SceneUpdate, foxglove::scene_update_ros2msg};
  return schema;
}

const ChannelSchema& transform_schema() {
  static const ChannelSchema schema{foxglove::kFrameTransform, foxglove::frame_transform_schema,
                                    ros2::kTfMessage, ros2::tf_message_schema};
  return schema;
}

const ChannelSchema& pose_schema() {
  static const ChannelSchema schema{foxglove::kPoseInFrame, foxglove::pose_in_frame_schema,
                                    foxglove::kRos2PoseInFrame, foxglove::pose_in_frame_ros2msg};
  return schema;
}

}  // namespace qpath
