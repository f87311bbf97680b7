#include "qpath/io/mcap/path_mcap.hpp"

#include <array>
#include <cmath>

#include "qpath/io/csv/path_csv.hpp"
#include "qpath/io/mcap/ros2msg.hpp"

namespace qpath {

namespace {

// What each path column means, for the schema (columns: path_columns()).
constexpr std::array<const char*, kPathColumnCount> kDescriptions = {
    "arclength [m]",
    "position north [m]",
    "position east [m]",
    "position down [m]",
    "q_NF w",
    "q_NF x",
    "q_NF y",
    "q_NF z",
    "tangent T, north",
    "tangent T, east",
    "tangent T, down",
    "normal N1, north",
    "normal N1, east",
    "normal N1, down",
    "normal N2, north",
    "normal N2, east",
    "normal N2, down",
    "curvature along N1 [1/m]",
    "curvature along N2 [1/m]",
    "dk1/dl [1/m^2]",
    "dk2/dl [1/m^2]",
    "d2k1/dl2 [1/m^3]",
    "d2k2/dl2 [1/m^3]",
    "index of the script command (from 0)"};

}  // namespace

std::uint64_t path_log_time_ns(double l_m) {
  if (!(l_m > 0.0)) return 0;
  return static_cast<std::uint64_t>(std::llround(l_m * 1e9));
}

std::size_t path_pose_stride(const Path& path) {
  if (!(path.step_m > 0.0)) return 1;
  const double stride = std::round(0.1 / path.step_m);
  return stride < 1.0 ? 1 : static_cast<std::size_t>(stride);
}

std::string path_sample_schema() {
  std::vector<JsonSchemaField> fields;
  const auto& columns = path_columns();
  for (std::size_t i = 0; i < columns.size(); ++i) {
    fields.push_back({columns[i], i + 1 == columns.size() ? JsonType::integer : JsonType::number,
                      kDescriptions[i]});
  }
  return flat_record_schema(kPathSampleSchema, fields);
}

std::string path_sample_ros2msg() {
  std::vector<ros2::Field> fields;
  const auto& columns = path_columns();
  for (std::size_t i = 0; i < columns.size(); ++i) {
    fields.push_back({columns[i],
                      i + 1 == columns.size() ? ros2::FieldType::int32 : ros2::FieldType::float64,
                      kDescriptions[i]});
  }
  return ros2::flat_definition(fields);
}

void write_path_sample(CdrWriter& w, const PathSample& s) {
  const std::array<double, kPathColumnCount> row = path_row(s);
  for (std::size_t i = 0; i + 1 < row.size(); ++i) w.f64(row[i]);
  w.i32(s.command);
}

void write_path_sample(JsonWriter& w, const PathSample& s) {
  const auto& columns = path_columns();
  const std::array<double, kPathColumnCount> row = path_row(s);
  w.begin_object();
  for (std::size_t i = 0; i + 1 < row.size(); ++i) w.number(columns[i], row[i]);
  w.integer(columns.back(), s.command);
  w.end_object();
}

foxglove::SceneEntity path_scene_entity(const Path& path, std::string id, foxglove::Color color) {
  foxglove::SceneEntity entity;
  entity.id = std::move(id);
  entity.frame_id = std::string(foxglove::kNedFrame);
  foxglove::Line line;
  line.color = color;
  const std::size_t stride = path_pose_stride(path);
  for (std::size_t i = 0; i < path.samples.size(); i += stride) {
    line.points.push_back(path.samples[i].r_N);
  }
  if (!path.samples.empty() && (path.samples.size() - 1) % stride != 0) {
    line.points.push_back(path.samples.back().r_N);
  }
  entity.lines.push_back(std::move(line));
  return entity;
}

std::uint16_t write_path_scene(LogChannels& channels, const Path& path) {
  const std::uint16_t scene = channels.add(kPathSceneTopic, scene_schema());
  const std::uint16_t tf = channels.add(kTransformTopic, transform_schema());
  channels.write_ned_in_enu(tf, 0);
  channels.write_scene(scene, 0, {path_scene_entity(path)});
  return tf;
}

McapStatistics write_path_mcap(const Path& path, OutputFile& out, const McapOptions& options) {
  McapWriter mcap(out, options);
  LogChannels channels(mcap, options.message_encoding);
  static const ChannelSchema sample_schema{kPathSampleSchema, path_sample_schema,
                                           kRos2PathSampleSchema, path_sample_ros2msg};
  const std::uint16_t samples = channels.add(kPathSamplesTopic, sample_schema);
  const std::uint16_t pose = channels.add(kPathPoseTopic, pose_schema());
  write_path_scene(channels, path);

  const std::size_t stride = path_pose_stride(path);
  for (std::size_t i = 0; i < path.samples.size(); ++i) {
    const PathSample& s = path.samples[i];
    const std::uint64_t t = path_log_time_ns(s.l_m);
    channels.write(samples, t, [&s](auto& w) { write_path_sample(w, s); });
    if (i % stride == 0 || i + 1 == path.samples.size()) {
      channels.write_pose(pose, t, s.r_N, s.q_NF);
    }
  }
  mcap.finish();
  return mcap.statistics();
}

}  // namespace qpath
