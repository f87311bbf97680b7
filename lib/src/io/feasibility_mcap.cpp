#include "qpath/io/feasibility_mcap.hpp"

#include "qpath/io/foxglove.hpp"
#include "qpath/io/json_message.hpp"
#include "qpath/io/path_mcap.hpp"

namespace qpath {

namespace {
constexpr std::string_view kRequirementsTopic = "/check/requirements";
constexpr std::string_view kRequirementSchema = "qpath.Requirement";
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
    fields.push_back({"margin_" + limit_name(limit), JsonType::number,
                      "relative margin, >= 0 where the limit holds [-]"});
  }
  fields.push_back({"worst_limit", JsonType::string, "the limit with the smallest margin"});
  return flat_record_schema(kRequirementSchema, fields);
}

McapStatistics write_requirements_mcap(const Path& path, const CheckReport& report, OutputFile& out,
                                       const McapOptions& options) {
  McapWriter mcap(out, options);
  const std::uint16_t requirements =
      add_json_channel(mcap, kRequirementsTopic, kRequirementSchema, requirement_schema());
  write_path_scene(mcap, path);
  JsonWriter json;
  for (const Requirement& r : report.samples) {
    json.clear();
    json.begin_object();
    json.number("l_m", r.l_m).integer("command", r.command).number("speed_mps", r.speed_mps);
    json.number("accel_mps2", r.accel_mps2).number("delta_T", r.delta_T);
    json.number("tilt_rate_radps", r.tilt_rate_radps).number("thrust_rate_1ps", r.thrust_rate_1ps);
    for (std::size_t i = 0; i < kLimitCount; ++i) {
      json.number("margin_" + limit_name(kAllLimits[i]), r.margins[i]);
    }
    json.string("worst_limit", limit_name(r.worst_limit()));
    json.end_object();
    mcap.write_message(requirements, path_log_time_ns(r.l_m), json.view());
  }
  mcap.finish();
  return mcap.statistics();
}

}  // namespace qpath
