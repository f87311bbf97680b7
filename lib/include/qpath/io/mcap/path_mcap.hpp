#pragma once
// The path as MCAP (share/doc/mcap.md), for Foxglove and PlotJuggler, in CDR (ROS 2 types) or
// JSON (McapOptions::message_encoding); the schema names are CDR / JSON:
//   /path/samples  qpath_msgs/msg/PathSample / qpath.PathSample: one message per sample, the
//                  path CSV's columns and numbers (write_path_csv), float64 and int32 in CDR;
//   /path/pose     foxglove_msgs/msg/PoseInFrame / foxglove.PoseInFrame: the frame F (position r,
//                  orientation q_NF) in "ned", every path_pose_stride(path) samples and the last;
//   /path/scene    foxglove_msgs/msg/SceneUpdate / foxglove.SceneUpdate: the whole path as one
//                  LINE_STRIP in "ned" (same points as /path/pose), at log time 0;
//   /tf            tf2_msgs/msg/TFMessage / foxglove.FrameTransform: "ned" in "enu" (fixed), at
//                  log time 0.
// Time: a path has no time, so arclength stands for it: 1 m of arclength = 1 s of log time,
// log_time_ns = round(l_m * 1e9) (path_log_time_ns).

#include <cstddef>
#include <cstdint>
#include <string>

#include "qpath/io/mcap/foxglove.hpp"
#include "qpath/io/mcap/json_message.hpp"
#include "qpath/io/mcap/log_channels.hpp"
#include "qpath/io/mcap/mcap_writer.hpp"
#include "qpath/io/output_file.hpp"
#include "qpath/path/path.hpp"

namespace qpath {

inline constexpr std::string_view kPathSamplesTopic = "/path/samples";     //!< topic
inline constexpr std::string_view kPathPoseTopic = "/path/pose";           //!< topic
inline constexpr std::string_view kPathSceneTopic = "/path/scene";         //!< topic
inline constexpr std::string_view kTransformTopic = "/tf";                 //!< topic
inline constexpr std::string_view kPathSampleSchema = "qpath.PathSample";  //!< schema name
inline constexpr std::string_view kRos2PathSampleSchema = "qpath_msgs/msg/PathSample";  //!< CDR

//! Log time standing for arclength l: 1 m = 1 s, round(l_m * 1e9) [ns]; l_m < 0 gives 0.
std::uint64_t path_log_time_ns(double l_m);

//! Every how many samples /path/pose and the scene's line take a point: about every 0.1 m,
//! round(0.1 m / step_m), at least 1.
std::size_t path_pose_stride(const Path& path);

//! The jsonschema of qpath.PathSample: the path CSV columns, all numbers (command an integer).
std::string path_sample_schema();

//! The ros2msg definition of qpath_msgs/msg/PathSample: the path CSV columns, float64 (command
//! int32), each with its unit as a comment.
std::string path_sample_ros2msg();

//! Writes one sample as a qpath_msgs/msg/PathSample (CDR; the numbers of its CSV row).
void write_path_sample(CdrWriter& w, const PathSample& s);

//! Writes one sample as a qpath.PathSample JSON object (same numbers as its CSV row).
void write_path_sample(JsonWriter& w, const PathSample& s);

//! The path as a scene entity: a line strip through its positions in "ned", at log time 0.
foxglove::SceneEntity path_scene_entity(const Path& path, std::string id = "path",
                                        foxglove::Color color = {0.1, 0.6, 1.0, 1.0});

//! Adds the /path/scene and /tf channels and writes, at log time 0, the fixed "ned"-in-"enu"
//! transform and the path as a scene; returns the /tf channel (for later transforms).
std::uint16_t write_path_scene(LogChannels& channels, const Path& path);

//! Writes the path as a complete MCAP file (topics above) to out and returns what was written;
//! the caller commits out. Throws InputError on write errors.
McapStatistics write_path_mcap(const Path& path, OutputFile& out, const McapOptions& options = {});

}  // namespace qpath
