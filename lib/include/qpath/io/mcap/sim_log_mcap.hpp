#pragma once
// The pathsim log as JSON MCAP (--encoding json; share/doc/mcap.md), for Foxglove and
// PlotJuggler; the default CDR log is sim_log_cdr.hpp. Log time is the simulated time,
// log_time_ns = round(t_s * 1e9) (sim_log_time_ns); the flight starts at 0.
//
//   /sim/vehicle, /sim/reference, /sim/errors, /sim/thrust, /sim/rates, /sim/wind
//       flat jsonschema records, one per log row; the field names are the CSV columns
//       (sim_log_columns(), each topic starts with t_s) and the numbers the CSV's text
//       (append_log_number), so both formats carry the same numbers; non-finite values are null;
//   /sim/vehicle_pose    foxglove.PoseInFrame in "ned": r_N, q_NB, per row;
//   /sim/reference_pose  foxglove.PoseInFrame in "ned": r(l), path frame q_NF at l, per row;
//   /tf                  foxglove.FrameTransform: "ned" in "enu" at 0 and with every track
//                        update; "vehicle" in "ned" per row;
//   /sim/scene           foxglove.SceneUpdate: entity "path" (path_scene_entity) at 0; entity
//                        "track", the flown track as a line strip (a point every 0.1 m), every
//                        second of simulated time and after the last row.
// Memory is bounded: the MCAP writer's two chunks and at most kSimTrackMaxPoints track points
// (past that the track is thinned to every other point and the spacing doubled).

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <Eigen/Core>

#include "qpath/io/mcap/flown_track.hpp"
#include "qpath/io/mcap/json_message.hpp"
#include "qpath/io/mcap/mcap_writer.hpp"
#include "qpath/io/output_file.hpp"
#include "qpath/path/path.hpp"
#include "qpath/sim/simulator.hpp"
#include "qpath/vehicle.hpp"

namespace qpath {

inline constexpr std::string_view kSimVehiclePoseTopic = "/sim/vehicle_pose";      //!< topic
inline constexpr std::string_view kSimReferencePoseTopic = "/sim/reference_pose";  //!< topic
inline constexpr std::string_view kSimSceneTopic = "/sim/scene";                   //!< topic
inline constexpr std::string_view kSimVehicleFrame = "vehicle";  //!< frame B, child of "ned"

//! A flat topic of the log: its name, schema name and the CSV columns it carries.
struct SimLogTopic {
  std::string_view topic;                //!< e.g. "/sim/vehicle"
  std::string_view schema;               //!< e.g. "qpath.SimVehicle"
  std::vector<std::string_view> fields;  //!< CSV column names, in order
};

//! The six flat topics, in channel order; together they carry every CSV column.
const std::vector<SimLogTopic>& sim_log_topics();

//! Log time of simulated time t: round(t_s * 1e9) [ns]; t_s <= 0 gives 0.
std::uint64_t sim_log_time_ns(double t_s);

//! Streams a pathsim log as MCAP (topics above) to an OutputFile: construct, write() every
//! sample, finish(), then commit the OutputFile. The path must outlive the writer.
class SimLogMcapWriter {
 public:
  //! Starts the file: header, schemas, channels, the /tf and /sim/scene messages at time 0.
  SimLogMcapWriter(OutputFile& out, const Path& path, const McapOptions& options = {});
  //! Writes one log row on every per-row topic (and a track update once per second).
  void write(const sim::SimSample& sample);
  //! Writes the last track update and the MCAP summary; call once, before committing.
  void finish();
  //! What has been written so far.
  const McapStatistics& statistics() const { return mcap_.statistics(); }

 private:
  struct FlatChannel {
    std::uint16_t channel = 0;
    std::vector<std::size_t> columns;   // indices into sim_log_row()
    std::vector<std::string> prefixes;  // {"name": or ,"name": before each value
  };

  void write_track_update(std::uint64_t t_ns, const Eigen::Vector3d& position);

  const Path& path_;
  McapWriter mcap_;
  std::vector<FlatChannel> flat_;
  std::uint16_t vehicle_pose_ = 0, reference_pose_ = 0, tf_ = 0, scene_ = 0;
  JsonWriter json_;
  fmt::memory_buffer text_;
  FlownTrack track_;
  std::uint64_t next_update_ns_ = 1'000'000'000u;
  std::optional<std::uint64_t> pending_ns_;  // last row's time when not yet in a track update
  Eigen::Vector3d last_position_ = Eigen::Vector3d::Zero();
};

//! How simulate_with_log writes the log: CSV, or MCAP with these options (CDR or JSON by
//! McapOptions::message_encoding).
struct SimLogFormat {
  std::optional<McapOptions> mcap;  //!< nullopt: CSV (sim_log_csv.hpp)
};

//! Flies path with vehicle (sim::simulate) and writes every sample to out as CSV or MCAP (also
//! passing it to `observer`, if any, e.g. for progress); the caller commits out.
sim::SimSummary simulate_with_log(const Path& path, const Vehicle& vehicle,
                                  const sim::SimConfig& config, OutputFile& out,
                                  const SimLogFormat& format, const sim::SampleSink& observer = {});

}  // namespace qpath
