#pragma once
// The channels of qpath's MCAP logs in either message encoding (share/doc/mcap.md): each message
// type has a JSON name and jsonschema and a ROS 2 name and ros2msg definition; LogChannels adds
// channels and writes the Foxglove messages (scene, "ned" in "enu", poses) in the encoding of
// the file, so that the path, requirements and sim logs share one way of writing them.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "qpath/io/mcap/cdr.hpp"
#include "qpath/io/mcap/foxglove.hpp"
#include "qpath/io/mcap/json_message.hpp"
#include "qpath/io/mcap/mcap_writer.hpp"

namespace qpath {

//! A message type in both encodings.
struct ChannelSchema {
  std::string_view json_name;   //!< e.g. "foxglove.SceneUpdate"
  std::string (*jsonschema)();  //!< its jsonschema
  std::string_view ros2_name;   //!< e.g. "foxglove_msgs/msg/SceneUpdate"
  std::string (*ros2msg)();     //!< its ros2msg schema text
};

//! foxglove.SceneUpdate / foxglove_msgs/msg/SceneUpdate.
const ChannelSchema& scene_schema();
//! foxglove.FrameTransform (one per message) / tf2_msgs/msg/TFMessage.
const ChannelSchema& transform_schema();
//! foxglove.PoseInFrame / foxglove_msgs/msg/PoseInFrame.
const ChannelSchema& pose_schema();

//! Adds channels to an MCAP file and writes the Foxglove messages, in one message encoding.
class LogChannels {
 public:
  LogChannels(McapWriter& mcap, MessageEncoding encoding);
  //! Adds the schema (once per call) and a channel on topic; returns the channel id.
  std::uint16_t add(std::string_view topic, const ChannelSchema& schema);
  //! Writes a scene update with the given entities at t [ns].
  void write_scene(std::uint16_t channel, std::uint64_t t_ns,
                   const std::vector<foxglove::SceneEntity>& entities);
  //! Writes the fixed transform of "ned" in "enu" at t [ns].
  void write_ned_in_enu(std::uint16_t channel, std::uint64_t t_ns);
  //! Writes a pose in "ned" at t [ns].
  void write_pose(std::uint16_t channel, std::uint64_t t_ns, const Eigen::Vector3d& position,
                  const Eigen::Quaterniond& orientation);

  //! Writes one message on channel at t: write(w) fills the writer of the file's encoding (it
  //! takes a CdrWriter& or a JsonWriter&, e.g. a generic lambda over overloads).
  template <class Write>
  void write(std::uint16_t channel, std::uint64_t t_ns, const Write& write_message) {
    if (encoding_ == MessageEncoding::cdr) {
      cdr_.clear();
      write_message(cdr_);
      mcap_.write_message(channel, t_ns, cdr_.bytes());
    } else {
      json_.clear();
      write_message(json_);
      mcap_.write_message(channel, t_ns, json_.view());
    }
  }

 private:
  McapWriter& mcap_;
  MessageEncoding encoding_;
  JsonWriter json_;
  CdrWriter cdr_;
};

}  // namespace qpath
