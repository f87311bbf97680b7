// Writes the MCAP files that tests/mcap_check/check_mcap.mjs reads with the official TypeScript
// reader, each with NAME.expect.json saying what the reader must find (channels, schemas, counts,
// time range, chunk compression, some values): synthetic logs, empty logs, the race track path
// and a short pathsim flight of it (both in CDR and in JSON), each with all three compressions.
// Usage: mcap_fixtures DIR
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "qpath/io/csv/sim_log_csv.hpp"
#include "qpath/io/mcap/foxglove.hpp"
#include "qpath/io/mcap/foxglove_cdr.hpp"
#include "qpath/io/mcap/json_message.hpp"
#include "qpath/io/mcap/mcap_writer.hpp"
#include "qpath/io/mcap/path_mcap.hpp"
#include "qpath/io/mcap/ros2msg.hpp"
#include "qpath/io/mcap/sim_log_cdr.hpp"
#include "qpath/io/mcap/sim_log_mcap.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/path/path_generator.hpp"
#include "qpath/sim/simulator.hpp"

using namespace qpath;

namespace {

struct ExpectedChannel {
  std::string topic, schema;
  std::uint64_t count = 0;
  bool cdr = false;  // ros2msg schema and CDR messages, else jsonschema and JSON
};

// One value the reader must find: field (dotted path; ".length" of an array) of the index-th
// message (in log time order) on topic.
struct ExpectedValue {
  std::string topic;
  std::uint64_t index = 0;
  std::string field;
  std::string json;  // the expected value as JSON text
};

struct Expectation {
  std::string file;
  McapCompression compression = McapCompression::zstd;
  std::uint64_t message_count = 0, start_ns = 0, end_ns = 0;
  std::size_t min_chunks = 0;
  std::vector<ExpectedChannel> channels;
  std::vector<ExpectedValue> values;
};

void write_text(const std::string& path, std::string_view text) {
  OutputFile out(path);
  out.write(text);
  out.commit();
}

void write_expectation(const std::string& dir, const Expectation& e) {
  JsonWriter w;
  w.begin_object().string("file", e.file);
  w.string("compression", e.compression == McapCompression::none
                              ? ""
                              : std::string(mcap_compression_name(e.compression)));
  w.string("library", McapOptions{}.library);
  w.string("message_count", fmt::format("{}", e.message_count));
  w.string("start_ns", fmt::format("{}", e.start_ns)).string("end_ns", fmt::format("{}", e.end_ns));
  w.integer("min_chunks", static_cast<std::int64_t>(e.min_chunks));
  w.begin_array("channels");
  for (const ExpectedChannel& c : e.channels) {
    w.begin_object().string("topic", c.topic).string("schema", c.schema);
    w.string("schema_encoding", c.cdr ? "ros2msg" : "jsonschema");
    w.string("message_encoding", c.cdr ? "cdr" : "json");
    w.string("count", fmt::format("{}", c.count)).end_object();
  }
  w.end_array().begin_array("values");
  for (const ExpectedValue& v : e.values) {
    w.begin_object().string("topic", v.topic).integer("index", static_cast<std::int64_t>(v.index));
    w.string("field", v.field).raw("value", v.json).end_object();
  }
  w.end_array().end_object();
  std::string text(w.view());
  text += '\n';
  write_text(dir + "/" + e.file.substr(0, e.file.size() - 5) + ".expect.json", text);
}

std::string number_json(double v) {
  JsonWriter w;
  w.begin_array().number(v).end_array();
  const std::string_view s = w.view();
  return std::string(s.substr(1, s.size() - 2));
}

// A synthetic log: /a and /b with flat numeric records, /unused without messages; small
// chunks so that there are many.
void synthetic(const std::string& dir, McapCompression compression) {
  Expectation e;
  e.file = fmt::format("synthetic_{}.mcap", mcap_compression_name(compression));
  e.compression = compression;
  McapOptions options;
  options.compression = compression;
  options.chunk_size_bytes = 16 * 1024;
  const int count = 20000;
  {
    OutputFile out(dir + "/" + e.file);
    McapWriter mcap(out, options);
    const std::uint16_t a =
        add_json_channel(mcap, "/a", "test.A", flat_number_schema("test.A", {"i", "x"}));
    const std::uint16_t b =
        add_json_channel(mcap, "/b", "test.B", flat_number_schema("test.B", {"y"}));
    add_json_channel(mcap, "/unused", "test.B", flat_number_schema("test.B", {"y"}));
    JsonWriter json;
    std::uint64_t na = 0, nb = 0, nlate = 0;
    std::uint16_t late = 0;  // a channel added halfway, while a chunk is open
    for (int i = 0; i < count; ++i) {
      const std::uint64_t t = 1'000'000'000ull + 10'000'000ull * static_cast<std::uint64_t>(i);
      json.clear();
      if (i == count / 2) {
        late = add_json_channel(mcap, "/late", "test.Late", flat_number_schema("test.Late", {"z"}));
      }
      if (late && i % 10 == 0) {
        json.begin_object().number("z", -1.0 * i).end_object();
        mcap.write_message(late, t, json.view());
        if (nlate == 3) e.values.push_back({"/late", nlate, "z", number_json(-1.0 * i)});
        ++nlate;
        ++e.message_count;
        json.clear();
      }
      if (i % 4 == 3) {
        json.begin_object().number("y", std::sin(0.01 * i)).end_object();
        mcap.write_message(b, t, json.view());
        if (nb == 100) e.values.push_back({"/b", nb, "y", number_json(std::sin(0.01 * i))});
        ++nb;
      } else {
        json.begin_object().integer("i", i).number("x", 0.5 * i).end_object();
        mcap.write_message(a, t, json.view());
        if (na == 7) e.values.push_back({"/a", na, "x", number_json(0.5 * i)});
        ++na;
      }
    }
    mcap.finish();
    out.commit();
    e.channels = {{"/a", "test.A", na},
                  {"/b", "test.B", nb},
                  {"/unused", "test.B", 0},
                  {"/late", "test.Late", nlate}};
    e.message_count += static_cast<std::uint64_t>(count);
    e.start_ns = 1'000'000'000ull;
    e.end_ns = 1'000'000'000ull + 10'000'000ull * (count - 1);
    e.min_chunks = mcap.statistics().chunk_count;
  }
  e.values.push_back({"/a", 0, "i", "0"});
  write_expectation(dir, e);
}

// Empty logs: no channels at all, and channels without messages.
void empty(const std::string& dir, McapCompression compression, bool with_channels) {
  Expectation e;
  e.file = fmt::format("empty{}_{}.mcap", with_channels ? "_channels" : "",
                       mcap_compression_name(compression));
  e.compression = compression;
  McapOptions options;
  options.compression = compression;
  OutputFile out(dir + "/" + e.file);
  McapWriter mcap(out, options);
  if (with_channels) {
    add_json_channel(mcap, "/a", "test.A", flat_number_schema("test.A", {"x"}));
    add_json_channel(mcap, kPathSceneTopic, foxglove::kSceneUpdate,
                     foxglove::scene_update_schema());
    e.channels = {{"/a", "test.A", 0},
                  {std::string(kPathSceneTopic), std::string(foxglove::kSceneUpdate), 0}};
  }
  mcap.finish();
  out.commit();
  write_expectation(dir, e);
}

void race_track(const std::string& dir, const Path& path, McapCompression compression,
                MessageEncoding encoding) {
  const bool cdr = encoding == MessageEncoding::cdr;
  Expectation e;
  e.file = fmt::format("race_track_{}_{}.mcap", message_encoding_name(encoding),
                       mcap_compression_name(compression));
  e.compression = compression;
  McapOptions options;
  options.compression = compression;
  options.message_encoding = encoding;
  options.chunk_size_bytes = 256 * 1024;
  {
    OutputFile out(dir + "/" + e.file);
    write_path_mcap(path, out, options);
    out.commit();
  }
  const std::size_t n = path.samples.size(), stride = path_pose_stride(path);
  const std::size_t poses = (n - 1) / stride + 1 + ((n - 1) % stride != 0 ? 1 : 0);
  const auto schema = [cdr](std::string_view ros2, std::string_view json) {
    return std::string(cdr ? ros2 : json);
  };
  e.channels = {
      {std::string(kPathSamplesTopic), schema(kRos2PathSampleSchema, kPathSampleSchema), n, cdr},
      {std::string(kPathPoseTopic), schema(foxglove::kRos2PoseInFrame, foxglove::kPoseInFrame),
       poses, cdr},
      {std::string(kPathSceneTopic), schema(foxglove::kRos2SceneUpdate, foxglove::kSceneUpdate), 1,
       cdr},
      {std::string(kTransformTopic), schema(ros2::kTfMessage, foxglove::kFrameTransform), 1, cdr}};
  e.message_count = n + poses + 2;
  e.start_ns = 0;
  e.end_ns = path_log_time_ns(path.length_m());
  e.min_chunks = 2;
  const PathSample& mid = path.samples[n / 2];
  const std::string samples(kPathSamplesTopic);
  e.values = {{samples, 0, "z_m", number_json(path.samples[0].r_N.z())},
              {samples, n / 2, "l_m", number_json(mid.l_m)},
              {samples, n / 2, "x_m", number_json(mid.r_N.x())},
              {samples, n / 2, "y_m", number_json(mid.r_N.y())},
              {samples, n / 2, "k1_1pm", number_json(mid.k1)},
              {samples, n / 2, "command", fmt::format("{}", mid.command)},
              {samples, n - 1, "l_m", number_json(path.samples.back().l_m)},
              {std::string(kPathSceneTopic), 0, "entities.0.frame_id", "\"ned\""},
              {std::string(kPathSceneTopic), 0, "entities.0.lines.0.type", "0"},
              {std::string(kPathSceneTopic), 0, "entities.0.lines.0.points.length",
               fmt::format("{}", poses)},
              {std::string(kPathPoseTopic), 1, "pose.position.x",
               number_json(path.samples[stride].r_N.x())},
              {std::string(kTransformTopic), 0,
               cdr ? "transforms.0.child_frame_id" : "child_frame_id", "\"ned\""},
              {std::string(kTransformTopic), 0,
               cdr ? "transforms.0.header.frame_id" : "parent_frame_id", "\"enu\""}};
  if (cdr) {
    e.values.push_back({std::string(kTransformTopic), 0, "transforms.0.transform.rotation.x",
                        number_json(std::sqrt(0.5))});
    e.values.push_back(
        {std::string(kPathPoseTopic), 1, "timestamp.nanosec",
         fmt::format("{}", path_log_time_ns(path.samples[stride].l_m) % 1'000'000'000u)});
  }
  write_expectation(dir, e);
}

// A short pathsim flight of the race track (12 m/s: thrust saturates; wind and a gust).
sim::SimConfig short_flight() {
  sim::SimConfig config;
  config.speed = sim::ConstantSpeed{12.0};
  config.duration_s = 3.5;
  config.wind.constant_N_mps = Eigen::Vector3d(0.5, -1.5, 0.0);
  config.wind.gusts.push_back({0.5, 2.0, Eigen::Vector3d(0.0, 3.0, 0.0)});
  return config;
}

// The column's value in a log row.
double column_value(const sim::SimSample& s, std::string_view column) {
  const auto& columns = sim_log_columns();
  const std::size_t i =
      static_cast<std::size_t>(std::find(columns.begin(), columns.end(), column) - columns.begin());
  return sim_log_row(s).at(i);
}

// Flies the short flight logging it with Writer into file; returns its samples and notes the
// chunk count in e.
template <class Writer>
std::vector<sim::SimSample> fly_short_flight(const std::string& file, const Path& path,
                                             const McapOptions& options, Expectation& e) {
  std::vector<sim::SimSample> samples;
  OutputFile out(file);
  Writer log(out, path, options);
  sim::simulate(path, Vehicle{}, short_flight(), [&](const sim::SimSample& s) {
    samples.push_back(s);
    log.write(s);
  });
  log.finish();
  out.commit();
  e.min_chunks = log.statistics().chunk_count;
  return samples;
}

// The JSON log of the short flight (--encoding json).
void sim_flight(const std::string& dir, const Path& path, McapCompression compression) {
  Expectation e;
  e.file = fmt::format("sim_race_track_json_{}.mcap", mcap_compression_name(compression));
  e.compression = compression;
  McapOptions options;
  options.compression = compression;
  options.chunk_size_bytes = 64 * 1024;
  options.message_encoding = MessageEncoding::json;
  const std::vector<sim::SimSample> samples =
      fly_short_flight<SimLogMcapWriter>(dir + "/" + e.file, path, options, e);
  const std::uint64_t n = samples.size();
  const std::uint64_t updates = 4;  // track at 1, 2, 3 s and at the last row (3.5 s)
  for (const SimLogTopic& t : sim_log_topics()) {
    e.channels.push_back({std::string(t.topic), std::string(t.schema), n});
  }
  e.channels.push_back({std::string(kSimVehiclePoseTopic), std::string(foxglove::kPoseInFrame), n});
  e.channels.push_back(
      {std::string(kSimReferencePoseTopic), std::string(foxglove::kPoseInFrame), n});
  e.channels.push_back(
      {std::string(kTransformTopic), std::string(foxglove::kFrameTransform), 1 + n + updates});
  e.channels.push_back(
      {std::string(kSimSceneTopic), std::string(foxglove::kSceneUpdate), 1 + updates});
  e.message_count = 8 * n + (1 + n + updates) + (1 + updates);
  e.start_ns = 0;
  e.end_ns = sim_log_time_ns(samples.back().t_s);

  // Values: the CSV's text of a few columns (as JSON numbers), poses, frames, scene entities.
  const auto csv_number = [&](std::size_t row, std::string_view column) {
    fmt::memory_buffer b;
    append_log_number(b, column_value(samples.at(row), column));
    return fmt::to_string(b);
  };
  const std::size_t mid = n / 2, last = n - 1;
  e.values = {
      {"/sim/vehicle", mid, "x_m", csv_number(mid, "x_m")},
      {"/sim/vehicle", mid, "qz", csv_number(mid, "qz")},
      {"/sim/vehicle", last, "t_s", csv_number(last, "t_s")},
      {"/sim/reference", mid, "l_m", csv_number(mid, "l_m")},
      {"/sim/reference", mid, "lap", csv_number(mid, "lap")},
      {"/sim/errors", mid, "cross_track_m", csv_number(mid, "cross_track_m")},
      {"/sim/thrust", mid, "delta_T", csv_number(mid, "delta_T")},
      {"/sim/thrust", mid, "saturated", csv_number(mid, "saturated")},
      {"/sim/rates", mid, "q_cmd_radps", csv_number(mid, "q_cmd_radps")},
      {"/sim/wind", mid, "wind_y_mps", csv_number(mid, "wind_y_mps")},
      {std::string(kSimVehiclePoseTopic), mid, "pose.position.y", csv_number(mid, "y_m")},
      {std::string(kSimVehiclePoseTopic), mid, "frame_id", "\"ned\""},
      {std::string(kSimReferencePoseTopic), mid, "pose.position.x", csv_number(mid, "x_ref_m")},
      {std::string(kTransformTopic), 0, "child_frame_id", "\"ned\""},
      {std::string(kTransformTopic), 1, "child_frame_id", "\"vehicle\""},
      {std::string(kTransformTopic), 1, "translation.z", csv_number(0, "z_m")},
      {std::string(kSimSceneTopic), 0, "entities.0.id", "\"path\""},
      {std::string(kSimSceneTopic), updates, "entities.0.id", "\"track\""},
      {std::string(kSimSceneTopic), updates, "entities.0.lines.0.type", "0"}};
  // The last track: a point every 0.1 m of the (rounded) flown positions, then the last one.
  std::vector<Eigen::Vector3d> track;
  Eigen::Vector3d p;
  for (const sim::SimSample& s : samples) {
    p = {log_rounded(s.r_N.x()), log_rounded(s.r_N.y()), log_rounded(s.r_N.z())};
    if (track.empty() || (p - track.back()).norm() >= kSimTrackSpacing_m) track.push_back(p);
  }
  const std::size_t points = track.size() + (track.back() != p ? 1 : 0);
  e.values.push_back({std::string(kSimSceneTopic), updates, "entities.0.lines.0.points.length",
                      fmt::format("{}", points)});
  write_expectation(dir, e);
}

// The default CDR log of the same flight: values as written (float32 or float64 of the number
// on the 2^-20 grid) and, independently, within the CSV's resolution of the CSV's numbers.
void sim_flight_cdr(const std::string& dir, const Path& path, McapCompression compression) {
  Expectation e;
  e.file = fmt::format("sim_race_track_cdr_{}.mcap", mcap_compression_name(compression));
  e.compression = compression;
  McapOptions options;
  options.compression = compression;
  options.chunk_size_bytes = 64 * 1024;
  const std::vector<sim::SimSample> samples =
      fly_short_flight<SimLogCdrWriter>(dir + "/" + e.file, path, options, e);
  const std::uint64_t n = samples.size();
  // Transforms: at the first row at or after every 100 ms, and at the last row.
  std::uint64_t transforms = 0, next_ns = 0;
  bool last_written = false;
  for (const sim::SimSample& s : samples) {
    const std::uint64_t t = sim_log_time_ns(s.t_s);
    last_written = t >= next_ns;
    if (last_written) {
      ++transforms;
      while (next_ns <= t) next_ns += kSimPosePeriodNs;
    }
  }
  if (!last_written) ++transforms;
  e.channels = {{std::string(kSimLogTopic), std::string(kSimLogSchema), n, true},
                {std::string(kTransformTopic), std::string(ros2::kTfMessage), transforms, true},
                {std::string(kSimSceneTopic), std::string(foxglove::kRos2SceneUpdate), 1, true}};
  e.message_count = n + transforms + 1;
  e.start_ns = 0;
  e.end_ns = sim_log_time_ns(samples.back().t_s);

  const std::size_t mid = n / 2, last = n - 1;
  const auto as_written = [&](std::size_t row, std::string_view column, bool f32) {
    const double v = sim_log_quantized(column_value(samples.at(row), column));
    return number_json(f32 ? static_cast<double>(static_cast<float>(v)) : v);
  };
  const auto near_csv = [&](std::size_t row, std::string_view column) {
    const double v = column_value(samples.at(row), column);
    fmt::memory_buffer b;
    append_log_number(b, v);
    return fmt::format("{{\"near\":{},\"tol\":{}}}", fmt::to_string(b),
                       1.5e-6 + 1.2e-7 * std::abs(v));
  };
  const std::string log(kSimLogTopic);
  e.values = {
      {log, mid, "t_s", as_written(mid, "t_s", false)},
      {log, last, "t_s", as_written(last, "t_s", false)},
      {log, mid, "vehicle.x_m", as_written(mid, "x_m", true)},
      {log, mid, "vehicle.qz", as_written(mid, "qz", true)},
      {log, mid, "vehicle.r_radps", as_written(mid, "r_radps", true)},
      {log, mid, "reference.l_m", as_written(mid, "l_m", false)},
      {log, mid, "reference.lap", fmt::format("{}", samples[mid].lap)},
      {log, mid, "errors.cross_track_m", as_written(mid, "cross_track_m", true)},
      {log, mid, "errors.l_closest_m", as_written(mid, "l_closest_m", false)},
      {log, mid, "thrust.delta_t", as_written(mid, "delta_T", true)},
      {log, mid, "thrust.saturated", samples[mid].saturated ? "true" : "false"},
      {log, mid, "rates.q_cmd_radps", as_written(mid, "q_cmd_radps", true)},
      {log, mid, "wind.wind_y_mps", as_written(mid, "wind_y_mps", true)},
      {log, mid, "vehicle.y_m", near_csv(mid, "y_m")},
      {log, mid, "vehicle.vx_mps", near_csv(mid, "vx_mps")},
      {log, mid, "reference.x_ref_m", near_csv(mid, "x_ref_m")},
      {log, mid, "errors.along_track_m", near_csv(mid, "along_track_m")},
      {log, mid, "thrust.rpm", near_csv(mid, "rpm")},
      {log, last, "reference.l_m", near_csv(last, "l_m")},
      {std::string(kTransformTopic), 0, "transforms.0.child_frame_id", "\"ned\""},
      {std::string(kTransformTopic), 0, "transforms.0.header.frame_id", "\"enu\""},
      {std::string(kTransformTopic), 1, "transforms.1.child_frame_id", "\"vehicle\""},
      {std::string(kTransformTopic), 1, "transforms.1.header.frame_id", "\"ned\""},
      {std::string(kTransformTopic), 1, "transforms.2.child_frame_id", "\"reference\""},
      {std::string(kTransformTopic), 0, "transforms.1.transform.translation.z", near_csv(0, "z_m")},
      {std::string(kSimSceneTopic), 0, "entities.0.id", "\"path\""},
      {std::string(kSimSceneTopic), 0, "entities.1.id", "\"track\""},
      {std::string(kSimSceneTopic), 0, "entities.1.lines.0.type", "0"},
      {std::string(kSimSceneTopic), 0, "entities.1.frame_id", "\"ned\""}};
  // The track: a point every 0.1 m of the written positions, then the last one.
  std::vector<Eigen::Vector3d> track;
  Eigen::Vector3d p;
  for (const sim::SimSample& s : samples) {
    p = {sim_log_quantized(s.r_N.x()), sim_log_quantized(s.r_N.y()), sim_log_quantized(s.r_N.z())};
    if (track.empty() || (p - track.back()).norm() >= kSimTrackSpacing_m) track.push_back(p);
  }
  const std::size_t points = track.size() + (track.back() != p ? 1 : 0);
  e.values.push_back({std::string(kSimSceneTopic), 0, "entities.1.lines.0.points.length",
                      fmt::format("{}", points)});
  write_expectation(dir, e);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: mcap_fixtures OUTPUT_DIR\n");
    return 2;
  }
  try {
    const std::string dir = argv[1];
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const Path path =
        generate_path(load_script(std::string(QPATH_SOURCE_DIR) + "/paths/race_track.yaml"));
    for (McapCompression c : {McapCompression::none, McapCompression::zstd, McapCompression::lz4}) {
      synthetic(dir, c);
      empty(dir, c, false);
      empty(dir, c, true);
      race_track(dir, path, c, MessageEncoding::cdr);
      race_track(dir, path, c, MessageEncoding::json);
      sim_flight(dir, path, c);
      sim_flight_cdr(dir, path, c);
    }
    std::printf("mcap_fixtures: wrote 21 files and their expectations to %s\n", dir.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mcap_fixtures: %s\n", e.what());
    return 1;
  }
  return 0;
}
