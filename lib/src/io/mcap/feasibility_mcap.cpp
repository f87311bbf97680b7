#include "qpath/io/mcap/feasibility_mcap.hpp"

#include "qpath/io/mcap/foxglove.hpp"
#include "qpath/io/mcap/json_message.hpp"
#include "qpath/io/mcap/path_mcap.hpp"
#include "qpath/io/mcap/ros2msg.hpp"

namespace qpath {

namespace {
constexpr std::string_view kRequirementsTopic = "/check/requirements";
constexpr std::string_view kRequirementSchema = "qpath.Requirement";
constexpr std::string_view kRos2RequirementSchema = "qpath_msgs/msg/Requirement";

void write_requirement(JsonWriter& json, const Requirement& r) {
  json.begin_object();
  json.number("l_m", r.l_m).integer("command", r.command).number("speed_mps", r.speed_mps);
  json.number("accel_mps2", r.accel_mps2).number("delta_T", r.delta_T);
  json.number("tilt_rate_radps", r.tilt_rate_radps).number("thrust_rate_1ps", r.thrust_rate_1ps);
  for (std::size_t i = 0; i < kLimitCount; ++i) {
    json.number("margin_" + limit_name(kAllLimits[i]), r.margins[i]);
  }
  json.string("worst_limit", limit_name(r.worst_limit()));
  json.end_object();
}

// In the order of requirement_ros2msg().
void write_requirement(CdrWriter& w, const Requirement& r) {
  w.f64(r.l_m);
  w.i32(r.command);
  for (double v : {r.speed_mps, r.accel_mps2, r.delta_T, r.tilt_rate_radps, r.thrust_rate_1ps}) {
    w.f64(v);
  }
  for (double margin : r.margins) w.f64(margin);
  w.string(limit_name(r.worst_limit()));
}

}  // namespace

std::string requirement_schema() {
  std::vector<JsonSchemaField> fields = {
      {"l_m", JsonType::number, "arclength [m]"},
      {"command", JsonType::integer, "index of the script command (from 0)"},
      {"speed_mps", JsonType::number, "speed along the path [m/s]"},
      {"accel_mps2", JsonType::number, "tangential acceleration [m/s^2]"},
      {"delta_T", JsonType::number, "normalized thrust [-]"},
      {"tilt_rate_radps", JsonType::number, "tilt rate sqrt(p^2 + q^2) [rad/s]"},
      {"thrust_rate_1ps", JsonType::number, "d delta_T / dt [1/s]"}};
  for (const Limit limit : kAllLimits) {
    // (A limit of 0, e.g. delta_T_min: 0, makes its relative margin infinite.)
    fields.push_back({"margin_" + limit_name(limit), JsonType::number_or_null,
                      "relative margin, >= 0 where the limit holds [-]"});
  }
  fields.push_back({"worst_limit", JsonType::string, "the limit with the smallest margin"});
  return flat_record_schema(kRequirementSchema, fields);
}

std::string requirement_ros2msg() {
  using ros2::FieldType;
  std::vector<ros2::Field> fields = {
      {"l_m", FieldType::float64, "arclength [m]"},
      {"command", FieldType::int32, "index of the script command (from 0)"},
      {"speed_mps", FieldType::float64, "speed along the path [m/s]"},
      {"accel_mps2", FieldType::float64, "tangential acceleration [m/s^2]"},
      {"delta_T", FieldType::float64, "normalized thrust [-]"},
      {"tilt_rate_radps", FieldType::float64, "tilt rate sqrt(p^2 + q^2) [rad/s]"},
      {"thrust_rate_1ps", FieldType::float64, "d delta_T / dt [1/s]"}};
  for (const Limit limit : kAllLimits) {
    fields.push_back({"margin_" + limit_name(limit), FieldType::float64,
                      "relative margin, >= 0 where the limit holds [-]"});
  }
  fields.push_back({"worst_limit", FieldType::string, "the limit with the smallest margin"});
  return ros2::flat_definition(fields);
}

McapStatistics write_requirements_mcap(const Path& path, const CheckReport& report, OutputFile& out,
                                       const McapOptions& options) {
  McapWriter mcap(out, options);
  LogChannels channels(mcap, options.message_encoding);
  static const ChannelSchema schema{kRequirementSchema, requirement_schema, kRos2RequirementSchema,
                                    requirement_ros2msg};
  const std::uint16_t requirements = channels.add(kRequirementsTopic, schema);
  write_path_scene(channels, path);
  for (const Requirement& r : report.samples) {
    channels.write(requirements, path_log_time_ns(r.l_m),
                   [&r](auto& w) { write_requirement(w, r); });
  }
  mcap.finish();
  return mcap.statistics();
}

}  // namespace qpath
