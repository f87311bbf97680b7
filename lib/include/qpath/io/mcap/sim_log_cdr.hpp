#pragma once
// The pathsim log as compact MCAP: ROS 2 CDR with ros2msg schemas (share/doc/mcap.md), for
// Foxglove, PlotJuggler and ROS 2 tools. Log time is simulated time (sim_log_time_ns).
//
//   /sim/log    qpath_msgs/msg/SimLog, one per log row: t_s, then one nested message per group
//               of the JSON log's flat topics (vehicle, reference, errors, thrust, rates, wind),
//               each with that topic's fields but t_s (sim_log_topics()), except that rates holds
//               the commands only (the measured rates are vehicle's); plot e.g.
//               /sim/log.errors.cross_track_m. Field types (sim_log_cdr_field_type): t_s, l_m
//               and l_closest_m float64; lap int32; saturated bool; every other quantity float32
//               (about 7 significant digits, as PX4's ULog logs).
//   /tf         tf2_msgs/msg/TFMessage every kSimPosePeriodNs of simulated time and at the last
//               row: "ned" in "enu" (fixed), "vehicle" (r_N, q_NB) and "reference" (r(l), path
//               frame q_NF) in "ned"; viewers interpolate between them. The full-rate numbers
//               are in /sim/log.
//   /sim/scene  foxglove_msgs/msg/SceneUpdate, one message at log time 0 written when the
//               flight ends: entity "path" and entity "track", the whole flown track (FlownTrack),
//               so that Foxglove shows both from the first frame and after any seek, and the track
//               is written once instead of once per second.
// Resolution: every number (t_s too; the log time keeps whole nanoseconds) is rounded to a
// multiple of 2^-20 (0.95e-6, the CSV's six decimals) before it is written, so the bits below
// the CSV's resolution are zero and compress (sim_log_quantized).
// One message per row keeps the MCAP index small (16 bytes per message and topic); the bytes
// and write time against the CSV are in tests/bench/bench_mcap.cpp.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "qpath/io/mcap/cdr.hpp"
#include "qpath/io/mcap/flown_track.hpp"
#include "qpath/io/mcap/mcap_writer.hpp"
#include "qpath/io/mcap/ros2msg.hpp"
#include "qpath/io/output_file.hpp"
#include "qpath/path/path.hpp"
#include "qpath/sim/simulator.hpp"

namespace qpath {

inline constexpr std::string_view kSimLogTopic = "/sim/log";                //!< topic
inline constexpr std::string_view kSimLogSchema = "qpath_msgs/msg/SimLog";  //!< schema
inline constexpr std::string_view kSimReferenceFrame = "reference";  //!< frame F at l, in "ned"
inline constexpr std::uint64_t kSimPosePeriodNs = 100'000'000u;      //!< /tf every 100 ms (10 Hz)
inline constexpr int kSimLogResolutionExponent = 20;  //!< numbers are multiples of 2^-20

//! v rounded to the nearest multiple of 2^-20 (ties to even, -0 to +0); non-finite values and
//! |v| >= 2^31 unchanged.
double sim_log_quantized(double v);

//! The CDR type of a log column: see the top of this file.
ros2::FieldType sim_log_cdr_field_type(std::string_view column);

//! The ros2msg schema of qpath_msgs/msg/SimLog (with its nested types).
std::string sim_log_ros2msg();

//! Streams a pathsim log as CDR MCAP (topics above) to an OutputFile: construct, write() every
//! sample, finish(), then commit the OutputFile. The path must outlive the writer.
class SimLogCdrWriter {
 public:
  //! Starts the file: header, schemas and channels.
  SimLogCdrWriter(OutputFile& out, const Path& path, const McapOptions& options = {});
  //! Writes one log row (and the transforms when their period has passed).
  void write(const sim::SimSample& sample);
  //! Writes the last transforms, the scene and the MCAP summary; call once, before committing.
  void finish();
  //! What has been written so far.
  const McapStatistics& statistics() const { return mcap_.statistics(); }

 private:
  // What the transforms of one row need.
  struct Poses {
    std::uint64_t t_ns = 0;
    double l_m = 0.0;  // of the reference, for the path frame q_NF
    Eigen::Vector3d r_N, r_ref_N;
    Eigen::Quaterniond q_NB;
  };
  struct Column {
    std::size_t index;  // into sim_log_row()
    ros2::FieldType type;
    std::size_t offset;  // of its value in the record
  };
  // Writes v as c's type at c's place in the record.
  static void store(std::string& record, const Column& c, double v);

  void write_transforms(const Poses& poses);

  const Path& path_;
  McapWriter mcap_;
  std::vector<Column> columns_;  // in message order, t_s first
  std::string record_;           // one /sim/log message: every row has the same layout
  std::uint16_t log_ = 0, tf_ = 0, scene_ = 0;
  CdrWriter cdr_;
  FlownTrack track_;
  std::uint64_t next_poses_ns_ = 0;
  std::optional<Poses> pending_;  // the last row's poses when not yet written
  std::optional<Eigen::Vector3d> last_position_;
};

}  // namespace qpath
