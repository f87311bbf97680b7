#pragma once
// ROS 2 message definitions (ros2msg) and their CDR encoding, shared by the trajectory bag and
// the CDR logs of the three tools (share/doc/mcap.md):
// - the standard types qpath writes (builtin_interfaces, std_msgs, geometry_msgs, tf2_msgs), as
//   in ROS 2 Humble;
// - the schema text MCAP's ros2msg encoding expects: the message's definition, then each type it
//   uses after a line of 80 '=' and "MSG: package/Type";
// - flat records: qpath's own message types whose fields are all primitives;
// - writers for the common parts (time, header, vectors, tf2_msgs/TFMessage).

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "qpath/io/mcap/cdr.hpp"
#include "qpath/io/mcap/mcap_writer.hpp"

namespace qpath::ros2 {

//! A message type: its full name ("geometry_msgs/Point") and definition ("float64 x\n...").
struct MessageType {
  std::string_view name;
  std::string_view definition;
};

inline constexpr MessageType kTime{"builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n"};
inline constexpr MessageType kDuration{"builtin_interfaces/Duration",
                                       "int32 sec\nuint32 nanosec\n"};
inline constexpr MessageType kHeader{"std_msgs/Header",
                                     "builtin_interfaces/Time stamp\nstring frame_id\n"};
inline constexpr MessageType kPoint{"geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n"};
inline constexpr MessageType kVector3{"geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n"};
inline constexpr MessageType kQuaternion{"geometry_msgs/Quaternion",
                                         "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n"};
inline constexpr MessageType kPose{
    "geometry_msgs/Pose", "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n"};
inline constexpr MessageType kPoseStamped{"geometry_msgs/PoseStamped",
                                          "std_msgs/Header header\ngeometry_msgs/Pose pose\n"};
inline constexpr MessageType kTransform{
    "geometry_msgs/Transform",
    "geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n"};
inline constexpr MessageType kTransformStamped{
    "geometry_msgs/TransformStamped",
    "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n"};
inline constexpr MessageType kTwist{
    "geometry_msgs/Twist", "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n"};

inline constexpr std::string_view kTfMessage = "tf2_msgs/msg/TFMessage";  //!< schema name

//! The ros2msg schema text: definition, then every used type after its separator line.
std::string schema(std::string_view definition, const std::vector<MessageType>& uses);

//! Adds a ros2msg schema and a CDR channel on topic; returns the channel id. A ROS 2 bag's
//! channels (the MCAP ros2 profile) carry the offered QoS (bag_channel_metadata).
std::uint16_t add_cdr_channel(
    McapWriter& mcap, std::string_view schema_name, std::string_view schema_text,
    std::string_view topic, const std::vector<std::pair<std::string, std::string>>& metadata = {});

//! The channel metadata the MCAP ros2 profile requires: offered_qos_profiles, as rosbag2 writes
//! it (YAML): reliable, keep last 10, volatile, no deadline, lifespan or lease; latched (a topic
//! sent once): keep last 1, transient local, so that `ros2 bag play` hands it to subscribers
//! that come later (rviz2 started after the play), as a latched topic.
std::vector<std::pair<std::string, std::string>> bag_channel_metadata(bool latched = false);

//! Writes builtin_interfaces/Time (or Duration) of t >= 0 [ns]: whole seconds and the rest.
void write_time(CdrWriter& w, std::uint64_t t_ns);
//! Writes std_msgs/Header: stamp t [ns] and frame_id.
void write_header(CdrWriter& w, std::uint64_t t_ns, std::string_view frame_id);
//! Writes geometry_msgs/Vector3 (or Point): x, y, z.
void write_vector3(CdrWriter& w, const Eigen::Vector3d& v);
//! Writes geometry_msgs/Quaternion: x, y, z, w.
void write_quaternion(CdrWriter& w, const Eigen::Quaterniond& q);

//! One transform of a tf2_msgs/TFMessage: child's origin and orientation in parent at t.
struct StampedTransform {
  std::uint64_t t_ns = 0;  //!< [ns]
  std::string_view parent, child;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();         //!< in parent [m]
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  //!< child to parent
};

//! The ros2msg schema of tf2_msgs/msg/TFMessage.
std::string tf_message_schema();
//! Writes a tf2_msgs/msg/TFMessage with the given transforms.
void write_tf_message(CdrWriter& w, std::initializer_list<StampedTransform> transforms);

//! The type of one field of a flat record.
enum class FieldType { float32, float64, int32, boolean, string };

//! One field of a flat record (a message of primitives only).
struct Field {
  std::string name;
  FieldType type = FieldType::float64;
  std::string comment;  //!< e.g. the unit; "" = none
};

//! The ROS 2 field name of a column: lower case, as ROS 2 requires ("delta_T" -> "delta_t").
std::string field_name(std::string_view column);

//! The definition of a flat record: one "type field_name(name)  # comment" line per field.
std::string flat_definition(const std::vector<Field>& fields);

//! Writes one numeric field of a flat record: value as the field's type (float32 rounds, int32
//! and boolean take the nearest whole number; not for strings).
void write_number(CdrWriter& w, FieldType type, double value);

}  // namespace qpath::ros2
