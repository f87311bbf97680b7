#include "qpath/io/mcap/sim_log_mcap.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "qpath/io/csv/sim_log_csv.hpp"
#include "qpath/io/mcap/foxglove.hpp"
#include "qpath/io/mcap/path_mcap.hpp"
#include "qpath/io/mcap/sim_log_cdr.hpp"
#include "qpath/source_location.hpp"

namespace qpath {

namespace {

constexpr std::uint64_t kTrackUpdateNs = 1'000'000'000u;

// Columns whose values are whole numbers (schema type integer).
bool integer_column(std::string_view name) {
  return name == "lap" || name == "saturated";
}

// Positions and orientations rounded as the CSV rounds them: the same numbers, and short JSON.
Eigen::Vector3d rounded(const Eigen::Vector3d& v) {
  return {log_rounded(v.x()), log_rounded(v.y()), log_rounded(v.z())};
}

Eigen::Quaterniond rounded(const Eigen::Quaterniond& q) {
  return {log_rounded(q.w()), log_rounded(q.x()), log_rounded(q.y()), log_rounded(q.z())};
}

}  // namespace

const std::vector<SimLogTopic>& sim_log_topics() {
  static const std::vector<SimLogTopic> topics = {
      {"/sim/vehicle",
       "qpath.SimVehicle",
       {"t_s", "x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps", "ax_mps2", "ay_mps2", "az_mps2",
        "qw", "qx", "qy", "qz", "p_radps", "q_radps", "r_radps"}},
      {"/sim/reference",
       "qpath.SimReference",
       {"t_s", "lap", "l_m", "ldot_mps", "lddot_mps2", "ldddot_mps3", "p_h_mps3", "speed_cmd_mps",
        "x_ref_m", "y_ref_m", "z_ref_m", "vx_ref_mps", "vy_ref_mps", "vz_ref_mps", "ax_ref_mps2",
        "ay_ref_mps2", "az_ref_mps2"}},
      {"/sim/errors", "qpath.SimErrors", {"t_s", "cross_track_m", "along_track_m", "l_closest_m"}},
      {"/sim/thrust",
       "qpath.SimThrust",
       {"t_s", "delta_T_cmd", "delta_T", "delta_T_dot_cmd_1ps", "delta_T_dot_est_1ps", "saturated",
        "rpm"}},
      {"/sim/rates",
       "qpath.SimRates",
       {"t_s", "p_cmd_radps", "q_cmd_radps", "r_cmd_radps", "p_radps", "q_radps", "r_radps"}},
      {"/sim/wind",
       "qpath.SimWind",
       {"t_s", "wind_x_mps", "wind_y_mps", "wind_z_mps", "wind_est_x_mps", "wind_est_y_mps",
        "wind_est_z_mps"}},
  };
  return topics;
}

std::uint64_t sim_log_time_ns(double t_s) {
  if (!(t_s > 0.0)) return 0;
  return static_cast<std::uint64_t>(std::llround(t_s * 1e9));
}

SimLogMcapWriter::SimLogMcapWriter(OutputFile& out, const Path& path, const McapOptions& options)
    : path_(path), mcap_(out, options) {
  for (const SimLogTopic& t : sim_log_topics()) {
    FlatChannel flat;
    std::vector<JsonSchemaField> fields;
    for (std::string_view name : t.fields) {
      flat.prefixes.push_back(fmt::format("{}\"{}\":", flat.columns.empty() ? '{' : ',', name));
      flat.columns.push_back(sim_log_column(name));
      // (A flight that diverges logs its last state, which may not be a number: null.)
      fields.push_back({std::string(name),
                        integer_column(name) ? JsonType::integer : JsonType::number_or_null, ""});
    }
    flat.channel = add_json_channel(mcap_, t.topic, t.schema, flat_record_schema(t.schema, fields));
    flat_.push_back(std::move(flat));
  }
  const std::uint16_t pose = mcap_.add_schema(foxglove::kPoseInFrame, foxglove::kSchemaEncoding,
                                              foxglove::pose_in_frame_schema());
  vehicle_pose_ = mcap_.add_channel(pose, kSimVehiclePoseTopic, "json");
  reference_pose_ = mcap_.add_channel(pose, kSimReferencePoseTopic, "json");
  tf_ = add_json_channel(mcap_, kTransformTopic, foxglove::kFrameTransform,
                         foxglove::frame_transform_schema());
  scene_ = add_json_channel(mcap_, kSimSceneTopic, foxglove::kSceneUpdate,
                            foxglove::scene_update_schema());

  json_.clear();
  foxglove::write_ned_in_enu(json_, 0);
  mcap_.write_message(tf_, 0, json_.view());
  json_.clear();
  foxglove::write_scene_update(json_, {path_scene_entity(path_)});
  mcap_.write_message(scene_, 0, json_.view());
}

void SimLogMcapWriter::write(const sim::SimSample& s) {
  const std::uint64_t t = sim_log_time_ns(s.t_s);
  const SimLogRow row = sim_log_row(s);
  for (const FlatChannel& flat : flat_) {
    text_.clear();
    for (std::size_t i = 0; i < flat.columns.size(); ++i) {
      text_.append(flat.prefixes[i]);
      const double v = row[flat.columns[i]];
      if (std::isfinite(v)) {
        append_log_number(text_, v);
      } else {
        text_.append(std::string_view("null"));
      }
    }
    text_.push_back('}');
    mcap_.write_message(flat.channel, t, {text_.data(), text_.size()});
  }

  const Eigen::Vector3d r = rounded(s.r_N);
  const Eigen::Quaterniond q_NB = rounded(s.q_NB);
  json_.clear();
  foxglove::write_pose_in_frame(json_, t, foxglove::kNedFrame, r, q_NB);
  mcap_.write_message(vehicle_pose_, t, json_.view());
  json_.clear();
  foxglove::write_pose_in_frame(json_, t, foxglove::kNedFrame, rounded(s.reference.r_N),
                                rounded(path_.at(s.l_m).q_NF));
  mcap_.write_message(reference_pose_, t, json_.view());
  json_.clear();
  foxglove::write_frame_transform(json_, t, foxglove::kNedFrame, kSimVehicleFrame, r, q_NB);
  mcap_.write_message(tf_, t, json_.view());

  track_.add(r);
  last_position_ = r;
  if (t >= next_update_ns_) {
    write_track_update(t, r);
    while (next_update_ns_ <= t) next_update_ns_ += kTrackUpdateNs;
    pending_ns_.reset();
  } else {
    pending_ns_ = t;
  }
}

void SimLogMcapWriter::finish() {
  if (pending_ns_) write_track_update(*pending_ns_, last_position_);
  pending_ns_.reset();
  mcap_.finish();
}

void SimLogMcapWriter::write_track_update(std::uint64_t t_ns, const Eigen::Vector3d& position) {
  json_.clear();
  foxglove::write_scene_update(json_, {track_scene_entity(track_, position, t_ns)});
  mcap_.write_message(scene_, t_ns, json_.view());
  // Again with every update, so that a viewer that seeks finds "ned" within a second.
  json_.clear();
  foxglove::write_ned_in_enu(json_, t_ns);
  mcap_.write_message(tf_, t_ns, json_.view());
}

namespace {
// Flies the path with every sample going to log.write() and to observer, then finishes log.
template <class Log>
sim::SimSummary fly_logged(Log& log, const Path& path, const Vehicle& vehicle,
                           const sim::SimConfig& config, const sim::SampleSink& observer) {
  const auto summary = sim::simulate(path, vehicle, config, [&](const sim::SimSample& s) {
    log.write(s);
    if (observer) observer(s);
  });
  log.finish();
  return summary;
}
}  // namespace

sim::SimSummary simulate_with_log(const Path& path, const Vehicle& vehicle,
                                  const sim::SimConfig& config, OutputFile& out,
                                  const SimLogFormat& format, const sim::SampleSink& observer) {
  if (format.mcap && format.mcap->message_encoding == MessageEncoding::cdr) {
    SimLogCdrWriter log(out, path, *format.mcap);
    return fly_logged(log, path, vehicle, config, observer);
  }
  if (format.mcap) {
    SimLogMcapWriter log(out, path, *format.mcap);
    return fly_logged(log, path, vehicle, config, observer);
  }
  SimLogCsvWriter log(out);
  return fly_logged(log, path, vehicle, config, observer);
}

}  // namespace qpath
