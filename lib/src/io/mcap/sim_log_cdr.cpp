#include "qpath/io/mcap/sim_log_cdr.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "qpath/io/csv/sim_log_csv.hpp"
#include "qpath/io/mcap/foxglove_cdr.hpp"
#include "qpath/io/mcap/path_mcap.hpp"
#include "qpath/io/mcap/sim_log_mcap.hpp"
#include "qpath/source_location.hpp"

namespace qpath {

namespace {

// "qpath.SimVehicle" -> "qpath_msgs/SimVehicle"; the group's field in SimLog: "vehicle".
std::string ros2_type(std::string_view json_schema) {
  return "qpath_msgs/" + std::string(json_schema.substr(json_schema.find('.') + 1));
}
std::string group_name(std::string_view topic) {
  return std::string(topic.substr(topic.rfind('/') + 1));
}

// The rates group carries the commands; the measured rates are the vehicle's (the JSON log's
// /sim/rates repeats them).
bool in_cdr_log(const SimLogTopic& topic, std::string_view name) {
  if (name == "t_s") return false;
  return topic.topic != "/sim/rates" || name.find("_cmd_") != std::string_view::npos;
}

Eigen::Vector3d quantized(const Eigen::Vector3d& v) {
  return {sim_log_quantized(v.x()), sim_log_quantized(v.y()), sim_log_quantized(v.z())};
}
Eigen::Quaterniond quantized(const Eigen::Quaterniond& q) {
  return {sim_log_quantized(q.w()), sim_log_quantized(q.x()), sim_log_quantized(q.y()),
          sim_log_quantized(q.z())};
}

// Bytes of a value of the type in CDR.
std::size_t field_size(ros2::FieldType type) {
  switch (type) {
    case ros2::FieldType::float64:
      return 8;
    case ros2::FieldType::boolean:
      return 1;
    default:
      return 4;
  }
}

// Puts v, as the column's type, at its place in a record of the fixed layout.
template <class T>
void put_at(std::string& record, std::size_t offset, T v) {
  std::memcpy(record.data() + offset, &v, sizeof v);
}

}  // namespace

void SimLogCdrWriter::store(std::string& record, const Column& c, double v) {
  switch (c.type) {
    case ros2::FieldType::float32:
      return put_at(record, c.offset, static_cast<float>(v));
    case ros2::FieldType::float64:
      return put_at(record, c.offset, v);
    case ros2::FieldType::int32:
      return put_at(record, c.offset, static_cast<std::int32_t>(std::lround(v)));
    case ros2::FieldType::boolean:
      return put_at(record, c.offset, static_cast<std::uint8_t>(v != 0.0 ? 1 : 0));
    case ros2::FieldType::string:
      break;
  }
}

double sim_log_quantized(double v) {
  if (!(std::abs(v) < 0x1p31)) return v;  // also NaN and infinities
  // Scaling by powers of two is exact; adding and subtracting 1.5 * 2^52 rounds the scaled
  // value (below 2^51) to the nearest whole number, ties to even, without a libm call.
  constexpr double kScale = 0x1p20, kRound = 0x1.8p52;
  static_assert(kScale == double(1u << kSimLogResolutionExponent));
  return ((v * kScale + kRound) - kRound) / kScale;
}

ros2::FieldType sim_log_cdr_field_type(std::string_view column) {
  if (column == "t_s" || column == "l_m" || column == "l_closest_m") {
    return ros2::FieldType::float64;
  }
  if (column == "lap") return ros2::FieldType::int32;
  if (column == "saturated") return ros2::FieldType::boolean;
  return ros2::FieldType::float32;
}

std::string sim_log_ros2msg() {
  std::string definition = "float64 t_s  # simulated time [s]\n";
  std::vector<std::string> names, bodies;  // the nested types (MessageType holds views of them)
  for (const SimLogTopic& topic : sim_log_topics()) {
    definition += ros2_type(topic.schema) + " " + group_name(topic.topic) + "\n";
    std::vector<ros2::Field> fields;
    for (std::string_view name : topic.fields) {
      if (in_cdr_log(topic, name)) {
        fields.push_back({std::string(name), sim_log_cdr_field_type(name), ""});
      }
    }
    names.push_back(ros2_type(topic.schema));
    bodies.push_back(ros2::flat_definition(fields));
  }
  std::vector<ros2::MessageType> uses;
  for (std::size_t i = 0; i < names.size(); ++i) uses.push_back({names[i], bodies[i]});
  return ros2::schema(definition, uses);
}

SimLogCdrWriter::SimLogCdrWriter(OutputFile& out, const Path& path, const McapOptions& options)
    : path_(path), mcap_(out, options) {
  columns_.push_back({sim_log_column("t_s"), sim_log_cdr_field_type("t_s"), 0});
  for (const SimLogTopic& topic : sim_log_topics()) {
    for (std::string_view name : topic.fields) {
      if (in_cdr_log(topic, name)) {
        columns_.push_back({sim_log_column(name), sim_log_cdr_field_type(name), 0});
      }
    }
  }
  // Every row has the same layout: write one of zeros and note where each value goes.
  CdrWriter layout;
  for (Column& c : columns_) {
    ros2::write_number(layout, c.type, 0.0);
    c.offset = layout.bytes().size() - field_size(c.type);
  }
  record_ = layout.bytes();
  log_ = ros2::add_cdr_channel(mcap_, kSimLogSchema, sim_log_ros2msg(), kSimLogTopic);
  tf_ = ros2::add_cdr_channel(mcap_, ros2::kTfMessage, ros2::tf_message_schema(), kTransformTopic);
  scene_ = ros2::add_cdr_channel(mcap_, foxglove::kRos2SceneUpdate,
                                 foxglove::scene_update_ros2msg(), kSimSceneTopic);
}

void SimLogCdrWriter::write(const sim::SimSample& s) {
  const std::uint64_t t = sim_log_time_ns(s.t_s);
  const SimLogRow row = sim_log_row(s);
  for (const Column& c : columns_) store(record_, c, sim_log_quantized(row[c.index]));
  mcap_.write_message(log_, t, record_);

  const Eigen::Vector3d r_N = quantized(s.r_N);
  track_.add(r_N);
  last_position_ = r_N;
  const Poses poses{t, s.l_m, r_N, quantized(s.reference.r_N), quantized(s.q_NB)};
  if (t >= next_poses_ns_) {
    write_transforms(poses);
    while (next_poses_ns_ <= t) next_poses_ns_ += kSimPosePeriodNs;
    pending_.reset();
  } else {
    pending_ = poses;
  }
}

void SimLogCdrWriter::write_transforms(const Poses& p) {
  cdr_.clear();
  ros2::StampedTransform vehicle{p.t_ns, foxglove::kNedFrame, kSimVehicleFrame, p.r_N, p.q_NB};
  ros2::StampedTransform reference{p.t_ns, foxglove::kNedFrame, kSimReferenceFrame, p.r_ref_N,
                                   quantized(path_.at(p.l_m).q_NF)};
  ros2::write_tf_message(cdr_, {foxglove::ned_in_enu(p.t_ns), vehicle, reference});
  mcap_.write_message(tf_, p.t_ns, cdr_.bytes());
}

void SimLogCdrWriter::finish() {
  if (pending_) write_transforms(*pending_);
  pending_.reset();
  // The scene at time 0, now that the whole track is known (MCAP readers order by log time).
  std::vector<foxglove::SceneEntity> entities = {path_scene_entity(path_)};
  for (Eigen::Vector3d& p : entities.front().lines.front().points) p = quantized(p);
  if (last_position_) {
    entities.push_back(track_scene_entity(track_, *last_position_, 0));
  }
  cdr_.clear();
  foxglove::write_scene_update(cdr_, entities);
  mcap_.write_message(scene_, 0, cdr_.bytes());
  mcap_.finish();
}

}  // namespace qpath
