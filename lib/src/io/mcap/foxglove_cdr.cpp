#include "qpath/io/mcap/foxglove_cdr.hpp"

namespace qpath::foxglove {

namespace {

using ros2::MessageType;

// foxglove_msgs definitions (the published ones; field order is the CDR layout).
constexpr MessageType kColor{"foxglove_msgs/Color", "float64 r\nfloat64 g\nfloat64 b\nfloat64 a\n"};
constexpr MessageType kKeyValuePair{"foxglove_msgs/KeyValuePair", "string key\nstring value\n"};
constexpr MessageType kDeletion{"foxglove_msgs/SceneEntityDeletion",
                                "uint8 MATCHING_ID=0\nuint8 ALL=1\n"
                                "builtin_interfaces/Time timestamp\nuint8 type\nstring id\n"};
constexpr MessageType kArrow{"foxglove_msgs/ArrowPrimitive",
                             "geometry_msgs/Pose pose\nfloat64 shaft_length\n"
                             "float64 shaft_diameter\nfloat64 head_length\n"
                             "float64 head_diameter\nfoxglove_msgs/Color color\n"};
constexpr MessageType kCube{
    "foxglove_msgs/CubePrimitive",
    "geometry_msgs/Pose pose\ngeometry_msgs/Vector3 size\nfoxglove_msgs/Color color\n"};
constexpr MessageType kSphere{
    "foxglove_msgs/SpherePrimitive",
    "geometry_msgs/Pose pose\ngeometry_msgs/Vector3 size\nfoxglove_msgs/Color color\n"};
constexpr MessageType kCylinder{"foxglove_msgs/CylinderPrimitive",
                                "geometry_msgs/Pose pose\ngeometry_msgs/Vector3 size\n"
                                "float64 bottom_scale\nfloat64 top_scale\n"
                                "foxglove_msgs/Color color\n"};
constexpr MessageType kLine{"foxglove_msgs/LinePrimitive",
                            "uint8 LINE_STRIP=0\nuint8 LINE_LOOP=1\nuint8 LINE_LIST=2\n"
                            "uint8 type\ngeometry_msgs/Pose pose\nfloat64 thickness\n"
                            "bool scale_invariant\ngeometry_msgs/Point[] points\n"
                            "foxglove_msgs/Color color\nfoxglove_msgs/Color[] colors\n"
                            "uint32[] indices\n"};
constexpr MessageType kTriangles{"foxglove_msgs/TriangleListPrimitive",
                                 "geometry_msgs/Pose pose\ngeometry_msgs/Point[] points\n"
                                 "foxglove_msgs/Color color\nfoxglove_msgs/Color[] colors\n"
                                 "uint32[] indices\n"};
constexpr MessageType kText{"foxglove_msgs/TextPrimitive",
                            "geometry_msgs/Pose pose\nbool billboard\nfloat64 font_size\n"
                            "bool scale_invariant\nfoxglove_msgs/Color color\nstring text\n"};
constexpr MessageType kModel{"foxglove_msgs/ModelPrimitive",
                             "geometry_msgs/Pose pose\ngeometry_msgs/Vector3 scale\n"
                             "foxglove_msgs/Color color\nbool override_color\nstring url\n"
                             "string media_type\nuint8[] data\n"};
constexpr MessageType kEntity{
    "foxglove_msgs/SceneEntity",
    "builtin_interfaces/Time timestamp\nstring frame_id\nstring id\n"
    "builtin_interfaces/Duration lifetime\nbool frame_locked\n"
    "foxglove_msgs/KeyValuePair[] metadata\nfoxglove_msgs/ArrowPrimitive[] arrows\n"
    "foxglove_msgs/CubePrimitive[] cubes\nfoxglove_msgs/SpherePrimitive[] spheres\n"
    "foxglove_msgs/CylinderPrimitive[] cylinders\nfoxglove_msgs/LinePrimitive[] lines\n"
    "foxglove_msgs/TriangleListPrimitive[] triangles\nfoxglove_msgs/TextPrimitive[] texts\n"
    "foxglove_msgs/ModelPrimitive[] models\n"};

void write_color(CdrWriter& w, const Color& c) {
  w.f64(c.r);
  w.f64(c.g);
  w.f64(c.b);
  w.f64(c.a);
}

}  // namespace

std::string scene_update_ros2msg() {
  using namespace ros2;
  return schema(
      "foxglove_msgs/SceneEntityDeletion[] deletions\n"
      "foxglove_msgs/SceneEntity[] entities\n",
      {kDeletion, kTime, kEntity, kDuration, kKeyValuePair, kArrow, kPose, kPoint, kQuaternion,
       kColor, kCube, kVector3, kSphere, kCylinder, kLine, kTriangles, kText, kModel});
}

std::string pose_in_frame_ros2msg() {
  using namespace ros2;
  return schema("builtin_interfaces/Time timestamp\nstring frame_id\ngeometry_msgs/Pose pose\n",
                {kTime, kPose, kPoint, kQuaternion});
}

void write_scene_update(CdrWriter& w, const std::vector<SceneEntity>& entities) {
  w.sequence(0);  // deletions
  w.sequence(entities.size());
  for (const SceneEntity& e : entities) {
    ros2::write_time(w, e.timestamp_ns);
    w.string(e.frame_id);
    w.string(e.id);
    ros2::write_time(w, e.lifetime_ns);
    w.u8(e.frame_locked ? 1 : 0);
    for (int empty = 0; empty < 5; ++empty) w.sequence(0);  // metadata ... cylinders
    w.sequence(e.lines.size());
    for (const Line& line : e.lines) {
      w.u8(static_cast<std::uint8_t>(line.type));
      ros2::write_vector3(w, Eigen::Vector3d::Zero());
      ros2::write_quaternion(w, Eigen::Quaterniond::Identity());
      w.f64(line.thickness);
      w.u8(line.scale_invariant ? 1 : 0);
      w.sequence(line.points.size());
      for (const Eigen::Vector3d& p : line.points) ros2::write_vector3(w, p);
      write_color(w, line.color);
      w.sequence(0);  // colors
      w.sequence(0);  // indices
    }
    for (int empty = 0; empty < 3; ++empty) w.sequence(0);  // triangles, texts, models
  }
}

void write_pose_in_frame(CdrWriter& w, std::uint64_t timestamp_ns, std::string_view frame_id,
                         const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation) {
  ros2::write_time(w, timestamp_ns);
  w.string(frame_id);
  ros2::write_vector3(w, position);
  ros2::write_quaternion(w, orientation);
}

ros2::StampedTransform ned_in_enu(std::uint64_t timestamp_ns) {
  ros2::StampedTransform t;
  t.t_ns = timestamp_ns;
  t.parent = kEnuFrame;
  t.child = kNedFrame;
  t.rotation = ned_in_enu_rotation();
  return t;
}

void write_ned_in_enu(CdrWriter& w, std::uint64_t timestamp_ns) {
  ros2::write_tf_message(w, {ned_in_enu(timestamp_ns)});
}

}  // namespace qpath::foxglove
