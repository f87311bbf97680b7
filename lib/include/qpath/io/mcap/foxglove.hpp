#pragma once
// JSON encoders and jsonschema schemas for the Foxglove message types qpath writes to MCAP:
// foxglove.PoseInFrame, foxglove.FrameTransform and foxglove.SceneUpdate (line primitives only).
// Foxglove recognises them by schema name; every field the published schemas require is written.
// Times inside messages are {"sec","nsec"}, from nanoseconds.
//
// Frames (share/doc/mcap.md): "ned" is the paper's N frame (x north, y east, z down, [m]);
// "enu" (x east, y north, z up) is its parent, so that Foxglove's 3D panel, which draws z up,
// shows altitude upwards. write_ned_in_enu() writes the fixed transform between them.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "qpath/io/mcap/json_message.hpp"

namespace qpath::foxglove {

inline constexpr std::string_view kPoseInFrame = "foxglove.PoseInFrame";        //!< schema name
inline constexpr std::string_view kFrameTransform = "foxglove.FrameTransform";  //!< schema name
inline constexpr std::string_view kSceneUpdate = "foxglove.SceneUpdate";        //!< schema name
inline constexpr std::string_view kSchemaEncoding = "jsonschema";  //!< encoding of the schemas
inline constexpr std::string_view kNedFrame = "ned";               //!< N: north, east, down [m]
inline constexpr std::string_view kEnuFrame = "enu";  //!< east, north, up [m]; parent of "ned"

//! The jsonschema of foxglove.PoseInFrame.
std::string pose_in_frame_schema();
//! The jsonschema of foxglove.FrameTransform.
std::string frame_transform_schema();
//! The jsonschema of foxglove.SceneUpdate.
std::string scene_update_schema();

//! A colour, each channel in [0, 1].
struct Color {
  double r = 1.0, g = 1.0, b = 1.0, a = 1.0;
};

//! How the points of a line primitive are joined (foxglove.LineType).
enum class LineType : int {
  line_strip = 0,  //!< 0-1, 1-2, ..., (n-1)-n
  line_loop = 1,   //!< as line_strip, plus n-0
  line_list = 2,   //!< 0-1, 2-3, ...
};

//! A foxglove.LinePrimitive with identity pose, one colour and no indices.
struct Line {
  LineType type = LineType::line_strip;
  std::vector<Eigen::Vector3d> points;  //!< in the entity's frame [m]
  double thickness = 2.0;               //!< [px] if scale_invariant, else [m]
  bool scale_invariant = true;          //!< thickness in screen pixels rather than metres
  Color color;
};

//! A foxglove.SceneEntity made of lines only.
struct SceneEntity {
  std::uint64_t timestamp_ns = 0;  //!< [ns]
  std::string frame_id = std::string(kNedFrame);
  std::string id;                 //!< replaces an earlier entity with the same id on the topic
  std::uint64_t lifetime_ns = 0;  //!< 0 = until replaced or deleted [ns]
  bool frame_locked = false;      //!< follow frame_id as it moves (true) or stay put (false)
  std::vector<Line> lines;
};

//! Writes {"sec":..,"nsec":..} for a time in nanoseconds as member key.
void write_time(JsonWriter& w, std::string_view key, std::uint64_t time_ns);

//! Writes a foxglove.PoseInFrame message: the pose of a body in frame_id.
void write_pose_in_frame(JsonWriter& w, std::uint64_t timestamp_ns, std::string_view frame_id,
                         const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation);

//! Writes a foxglove.FrameTransform message: child's origin and orientation in parent.
void write_frame_transform(JsonWriter& w, std::uint64_t timestamp_ns,
                           std::string_view parent_frame_id, std::string_view child_frame_id,
                           const Eigen::Vector3d& translation, const Eigen::Quaterniond& rotation);

//! The orientation of "ned" in "enu": half a turn about (1, 1, 0) / sqrt(2).
Eigen::Quaterniond ned_in_enu_rotation();

//! Writes the fixed foxglove.FrameTransform from "enu" (parent) to "ned" (child).
void write_ned_in_enu(JsonWriter& w, std::uint64_t timestamp_ns);

//! Writes a foxglove.SceneUpdate message that adds or replaces the given entities.
void write_scene_update(JsonWriter& w, const std::vector<SceneEntity>& entities);

}  // namespace qpath::foxglove
