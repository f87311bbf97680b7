// The pathsim log as MCAP, JSON and CDR: read back by the tests' own strict readers
// (mcap_test_reader.hpp, cdr_test_reader.hpp) and compared field by field with the CSV log of
// the same flight (JSON: as text; CDR: within the resolution); and pathsim's --format/--encoding.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <unistd.h>

#include <fmt/format.h>

#include "cdr_test_reader.hpp"
#include "mcap_test_reader.hpp"
#include "qpath/io/csv/sim_log_csv.hpp"
#include "qpath/io/mcap/foxglove.hpp"
#include "qpath/io/mcap/path_mcap.hpp"
#include "qpath/io/mcap/sim_log_cdr.hpp"
#include "qpath/io/mcap/sim_log_mcap.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/path/path_generator.hpp"
#include "tool_runner.hpp"

using namespace qpath;
using qpath::test::McapFile;
using qpath::test::read_mcap;

namespace {

std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("qpath_sim_mcap_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::vector<std::string> split(std::string_view text, char sep) {
  std::vector<std::string> out;
  while (true) {
    const std::size_t at = text.find(sep);
    out.emplace_back(text.substr(0, at));
    if (at == std::string_view::npos) break;
    text.remove_prefix(at + 1);
  }
  return out;
}

// "k1":v1,"k2":v2 of a flat JSON object with number values -> keys and values as text.
void flat_members(std::string_view json, std::vector<std::string>& keys,
                  std::vector<std::string>& values) {
  REQUIRE(json.size() >= 2);
  REQUIRE(json.front() == '{');
  REQUIRE(json.back() == '}');
  for (const std::string& member : split(json.substr(1, json.size() - 2), ',')) {
    const std::size_t colon = member.find(':');
    REQUIRE(colon != std::string::npos);
    REQUIRE(member.front() == '"');
    REQUIRE(member[colon - 1] == '"');
    keys.push_back(member.substr(1, colon - 2));
    values.push_back(member.substr(colon + 1));
  }
}

// Occurrences of what in text.
std::size_t count_of(std::string_view text, std::string_view what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string_view::npos;
       at = text.find(what, at + 1)) {
    ++n;
  }
  return n;
}

// Points of the one line of a one-entity SceneUpdate: every {"x": but the line pose's two.
std::size_t line_points(std::string_view scene_update) {
  REQUIRE(count_of(scene_update, R"("lines":[{"type")") == 1);
  return count_of(scene_update, R"({"x":)") - 2;
}

const Path& race_track() {
  static const Path path =
      generate_path(load_script(std::string(QPATH_SOURCE_DIR) + "/paths/race_track.yaml"));
  return path;
}

// A short race-track flight at 12 m/s (thrust saturates) in gusty, turbulent wind.
sim::SimConfig short_flight() {
  sim::SimConfig config;
  config.speed = sim::ConstantSpeed{12.0};
  config.duration_s = 4.5;
  config.wind.constant_N_mps = Eigen::Vector3d(1.0, -2.0, 0.0);
  config.wind.gusts.push_back({1.0, 2.0, Eigen::Vector3d(0.0, 4.0, 0.0)});
  sim::Turbulence turbulence;
  turbulence.sigma_mps = 0.5;
  config.wind.turbulence = turbulence;
  return config;
}

struct Flight {
  std::vector<sim::SimSample> samples;
  std::string csv;
};

const Flight& flight() {
  static const Flight f = [] {
    Flight out;
    const std::string csv_path = temp("flight.csv");
    {
      OutputFile file(csv_path);
      SimLogCsvWriter log(file);
      sim::simulate(race_track(), Vehicle{}, short_flight(), [&](const sim::SimSample& s) {
        out.samples.push_back(s);
        log.write(s);
      });
      log.finish();
      file.commit();
    }
    out.csv = read_text_file(csv_path);
    std::filesystem::remove(csv_path);
    return out;
  }();
  return f;
}

// The flight's log written by Writer (SimLogMcapWriter: JSON; SimLogCdrWriter: CDR).
template <class Writer = SimLogMcapWriter>
std::string write_sim_mcap(const std::string& name, const McapOptions& options) {
  const std::string path = temp(name);
  {
    OutputFile out(path);
    Writer log(out, race_track(), options);
    for (const sim::SimSample& s : flight().samples) log.write(s);
    log.finish();
    out.commit();
  }
  std::string bytes = read_text_file(path);
  std::filesystem::remove(path);
  return bytes;
}

}  // namespace

TEST_CASE("sim log: one column list serves the CSV header and the MCAP topics", "[sim][mcap]") {
  const auto& columns = sim_log_columns();
  CHECK(fmt::format("{}", fmt::join(columns, ",")) == sim_log_csv_header());
  std::set<std::string_view> covered;
  for (const SimLogTopic& t : sim_log_topics()) {
    REQUIRE(!t.fields.empty());
    CHECK(t.fields.front() == "t_s");
    for (std::string_view f : t.fields) {
      CHECK(std::find(columns.begin(), columns.end(), f) != columns.end());
      covered.insert(f);
    }
  }
  CHECK(covered.size() == columns.size());
  // The row holds the sample's values in column order.
  sim::SimSample s;
  s.t_s = 1.25;
  s.r_N = {1.0, 2.0, 3.0};
  s.wind_N = {-4.0, 5.0, 6.5};
  s.saturated = true;
  const SimLogRow row = sim_log_row(s);
  const auto at = [&](std::string_view name) {
    return row[static_cast<std::size_t>(std::find(columns.begin(), columns.end(), name) -
                                        columns.begin())];
  };
  CHECK(at("t_s") == 1.25);
  CHECK(at("y_m") == 2.0);
  CHECK(at("wind_z_mps") == 6.5);
  CHECK(at("saturated") == 1.0);
  CHECK(at("qw") == 1.0);
}

TEST_CASE("append_log_number: six decimals, trailing zeros trimmed", "[sim][mcap]") {
  const auto text = [](double v) {
    fmt::memory_buffer b;
    append_log_number(b, v);
    return fmt::to_string(b);
  };
  CHECK(text(0.0) == "0");
  CHECK(text(1.5) == "1.5");
  CHECK(text(-0.0000004) == "0");
  CHECK(text(-2.1234567) == "-2.123457");
  CHECK(text(12.0000001) == "12");
  CHECK(text(100.25) == "100.25");
  // Every count of trailing zeros, 0 to 5, and zeros inside the decimals.
  CHECK(text(0.1) == "0.1");
  CHECK(text(0.05) == "0.05");
  CHECK(text(-0.001) == "-0.001");
  CHECK(text(0.0001) == "0.0001");
  CHECK(text(7.00001) == "7.00001");
  CHECK(text(0.000001) == "0.000001");
  CHECK(text(0.100001) == "0.100001");
  CHECK(text(3.10203) == "3.10203");
  CHECK(text(0.120000) == "0.12");
  CHECK(text(0.001200) == "0.0012");
}

namespace {

// The log's number by an oracle: the C library's llround of v * 1e6, written as
// whole.fraction, zeros trimmed.
std::string expected_log_number(double v) {
  const long long n = std::llround(v * 1e6);
  const unsigned long long a = n < 0 ? 0ull - static_cast<unsigned long long>(n) : n;
  std::string text = fmt::format("{}{}.{:06d}", n < 0 ? "-" : "", a / 1000000, a % 1000000);
  while (text.back() == '0') text.pop_back();
  if (text.back() == '.') text.pop_back();
  return text;
}

}  // namespace

TEST_CASE("write_log_number: every six-digit fraction, with whole parts of 0 to 6 digits",
          "[sim][mcap]") {
  // The fraction's digit pairs come from one fixed-point product: checked for all 10^6 of them.
  std::size_t wrong = 0;
  for (const long long whole : {0LL, 7LL, 42LL, 100LL, 123456LL}) {
    for (long long frac = 0; frac < 1'000'000; ++frac) {
      const double v = static_cast<double>(whole * 1'000'000 + frac) / 1e6;
      for (const double signed_v : {v, -v}) {
        char text[kLongestLogNumber];
        const std::string written(text, write_log_number(text, signed_v));
        if (written != expected_log_number(signed_v) && wrong++ < 5) {
          FAIL_CHECK(fmt::format("{}: {} (expected {})", signed_v, written,
                                 expected_log_number(signed_v)));
        }
      }
    }
  }
  CHECK(wrong == 0);
}

TEST_CASE("append_log_number: llround's micro-units of seeded random numbers of every size",
          "[sim][mcap]") {
  const auto expected = expected_log_number;
  std::mt19937_64 random(20261217);
  std::uniform_real_distribution<double> exponent(-9.0, 12.9), unit(-1.0, 1.0);
  std::uniform_int_distribution<long long> micro(-5'000'000'000, 5'000'000'000);
  for (int i = 0; i < 200'000; ++i) {
    double v = unit(random) * std::pow(10.0, exponent(random));
    if (i % 4 == 1) v = (static_cast<double>(micro(random)) + 0.5) / 1e6;  // halves of 1e-6
    if (i % 4 == 2) v = std::nextafter(static_cast<double>(micro(random)) / 1e6 + 5e-7, 0.0);
    fmt::memory_buffer b;
    append_log_number(b, v);
    INFO(fmt::format("{}", v));
    REQUIRE(fmt::to_string(b) == expected(v));
    REQUIRE(log_rounded(v) == static_cast<double>(std::llround(v * 1e6)) / 1e6);
  }
  // Zeros, halves, the edges of 2^52 micro-units (where the fraction ends) and of 9e12.
  for (const double v : {0.0, -0.0, 5e-7, -5e-7, 1.5e-6, -1.5e-6, 2.5e-6, -2.5e-6, 1e-300, -1e-300,
                         4503599627.3704955, -4503599627.3704955, 4503599627.370497,
                         4503599627.3704965, 8999999999999.999, -8999999999999.999}) {
    fmt::memory_buffer b;
    append_log_number(b, v);
    INFO(fmt::format("{}", v));
    CHECK(fmt::to_string(b) == expected(v));
    CHECK(log_rounded(v) == static_cast<double>(std::llround(v * 1e6)) / 1e6);
  }
  // From 9e12 on, and not finite: fmt's shortest form, at most kLongestLogNumber characters.
  for (const double v :
       {9e12, -9.000000000000002e12, 1.2345678901234567e200, -std::numeric_limits<double>::max(),
        -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
    char text[kLongestLogNumber];
    const std::string written(text, write_log_number(text, v));
    CHECK(written == fmt::format("{}", v));
    CHECK(written.size() <= 24);
  }
}

TEST_CASE("SimLogMcapWriter: every field of the flat topics equals the CSV of the same flight",
          "[sim][mcap]") {
  const Flight& fl = flight();
  REQUIRE(fl.samples.size() == 451);  // 4.5 s at 100 Hz, t = 0 included
  const McapCompression c =
      GENERATE(McapCompression::none, McapCompression::zstd, McapCompression::lz4);
  McapOptions options;
  options.compression = c;
  options.chunk_size_bytes = 64 * 1024;
  const McapFile f =
      read_mcap(write_sim_mcap(fmt::format("flight_{}.mcap", mcap_compression_name(c)), options));
  CHECK(f.chunks.size() > 3);
  for (const auto& chunk : f.chunks) {
    CHECK(chunk.compression == (c == McapCompression::none ? "" : mcap_compression_name(c)));
  }

  std::map<std::string, std::uint16_t> topic;
  for (const auto& [id, ch] : f.channels) {
    CHECK(ch.message_encoding == "json");
    CHECK(f.schemas.at(ch.schema_id).encoding == "jsonschema");
    topic[ch.topic] = id;
  }
  const std::map<std::string, std::string> expected_schema = {
      {"/sim/vehicle", "qpath.SimVehicle"},
      {"/sim/reference", "qpath.SimReference"},
      {"/sim/errors", "qpath.SimErrors"},
      {"/sim/thrust", "qpath.SimThrust"},
      {"/sim/rates", "qpath.SimRates"},
      {"/sim/wind", "qpath.SimWind"},
      {"/sim/vehicle_pose", "foxglove.PoseInFrame"},
      {"/sim/reference_pose", "foxglove.PoseInFrame"},
      {"/tf", "foxglove.FrameTransform"},
      {"/sim/scene", "foxglove.SceneUpdate"}};
  REQUIRE(topic.size() == expected_schema.size());
  for (const auto& [name, schema] : expected_schema) {
    INFO(name);
    REQUIRE(topic.count(name) == 1);
    CHECK(f.schemas.at(f.channels.at(topic.at(name)).schema_id).name == schema);
  }

  // The CSV: header and rows, split into cells.
  const std::vector<std::string> lines = split(fl.csv, '\n');
  REQUIRE(lines.back().empty());  // the CSV ends with a line end
  const std::vector<std::string> header = split(lines.front(), ',');
  const std::size_t rows = lines.size() - 2;
  REQUIRE(rows == fl.samples.size());
  const auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    REQUIRE(it != header.end());
    return static_cast<std::size_t>(it - header.begin());
  };

  std::map<std::uint16_t, std::vector<const test::McapMessage*>> by_channel;
  for (const test::McapMessage& m : f.messages) by_channel[m.channel_id].push_back(&m);
  std::size_t fields_compared = 0;
  for (const SimLogTopic& t : sim_log_topics()) {
    INFO(t.topic);
    const auto& messages = by_channel[topic.at(std::string(t.topic))];
    REQUIRE(messages.size() == rows);
    CHECK(f.stats.channel_message_counts.at(topic.at(std::string(t.topic))) == rows);
    // The schema lists the fields.
    const std::string& schema =
        f.schemas.at(f.channels.at(topic.at(std::string(t.topic))).schema_id).data;
    for (std::string_view field : t.fields) {
      CHECK(schema.find(fmt::format("\"{}\":{{\"type\"", field)) != std::string::npos);
    }
    for (std::size_t r = 0; r < rows; ++r) {
      const std::vector<std::string> cells = split(lines[r + 1], ',');
      REQUIRE(cells.size() == header.size());
      std::vector<std::string> keys, values;
      flat_members(messages[r]->data, keys, values);
      REQUIRE(keys.size() == t.fields.size());
      for (std::size_t i = 0; i < keys.size(); ++i) {
        CHECK(keys[i] == t.fields[i]);
        if (values[i] != cells[column(keys[i])]) {
          FAIL_CHECK(fmt::format("row {} field {}: MCAP {} CSV {}", r, keys[i], values[i],
                                 cells[column(keys[i])]));
        }
        ++fields_compared;
      }
      CHECK(messages[r]->log_time ==
            static_cast<std::uint64_t>(std::llround(std::stod(cells[0]) * 1e9)));
      CHECK(messages[r]->sequence == r);
    }
  }
  CHECK(fields_compared == rows * (header.size() + 5 + 3));  // t_s on 6 topics, p q r twice

  // Time range: simulated time from 0.
  CHECK(f.stats.start == 0);
  CHECK(f.stats.end == sim_log_time_ns(fl.samples.back().t_s));
  CHECK(f.stats.end == 4'500'000'000u);

  // Poses and transforms: one per row, with the sample's pose (reference: path frame at l),
  // rounded as the CSV rounds: the same numbers.
  const auto& vehicle_poses = by_channel[topic.at("/sim/vehicle_pose")];
  const auto& reference_poses = by_channel[topic.at("/sim/reference_pose")];
  REQUIRE(vehicle_poses.size() == rows);
  REQUIRE(reference_poses.size() == rows);
  for (std::size_t r = 0; r < rows; r += 37) {
    const sim::SimSample& s = fl.samples[r];
    const std::uint64_t t = sim_log_time_ns(s.t_s);
    const auto v3 = [](const Eigen::Vector3d& v) {
      return Eigen::Vector3d(log_rounded(v.x()), log_rounded(v.y()), log_rounded(v.z()));
    };
    const auto q4 = [](const Eigen::Quaterniond& q) {
      return Eigen::Quaterniond(log_rounded(q.w()), log_rounded(q.x()), log_rounded(q.y()),
                                log_rounded(q.z()));
    };
    JsonWriter w;
    foxglove::write_pose_in_frame(w, t, "ned", v3(s.r_N), q4(s.q_NB));
    CHECK(vehicle_poses[r]->data == w.view());
    w.clear();
    foxglove::write_pose_in_frame(w, t, "ned", v3(s.reference.r_N),
                                  q4(race_track().at(s.l_m).q_NF));
    CHECK(reference_poses[r]->data == w.view());
    // The position's numbers are the CSV's.
    const std::vector<std::string> cells = split(lines[r + 1], ',');
    const std::string& pose = vehicle_poses[r]->data;
    const std::size_t x = pose.find(R"("position":{"x":)");
    REQUIRE(x != std::string::npos);
    CHECK(std::stod(pose.substr(x + 16)) == std::stod(cells[column("x_m")]));
    const std::size_t w_at = pose.find(R"("w":)");
    REQUIRE(w_at != std::string::npos);
    CHECK(std::stod(pose.substr(w_at + 4)) == std::stod(cells[column("qw")]));
  }
  // Not trivially the same orientation: the path frame turns, the vehicle tilts.
  CHECK(vehicle_poses[300]->data != reference_poses[300]->data);

  // /tf: ned in enu at 0 and with each track update, vehicle in ned per row.
  const std::uint64_t updates = 5;  // t = 1, 2, 3, 4 s and the last row (4.5 s)
  const auto& tf = by_channel[topic.at("/tf")];
  CHECK(tf.size() == 1 + rows + updates);
  std::size_t ned = 0, vehicle = 0;
  for (const auto* m : tf) {
    if (m->data.find(R"("parent_frame_id":"enu","child_frame_id":"ned")") != std::string::npos) {
      ++ned;
    }
    if (m->data.find(R"("parent_frame_id":"ned","child_frame_id":"vehicle")") !=
        std::string::npos) {
      ++vehicle;
    }
  }
  CHECK(ned == 1 + updates);
  CHECK(vehicle == rows);

  // Scene: the path at 0, then the track every second and at the end.
  const auto& scene = by_channel[topic.at("/sim/scene")];
  REQUIRE(scene.size() == 1 + updates);
  CHECK(scene[0]->log_time == 0);
  CHECK(scene[0]->data.find(R"("id":"path")") != std::string::npos);
  CHECK(line_points(scene[0]->data) == path_scene_entity(race_track()).lines[0].points.size());
  std::vector<std::uint64_t> times;
  for (std::size_t i = 1; i < scene.size(); ++i) {
    CHECK(scene[i]->data.find(R"("id":"track")") != std::string::npos);
    CHECK(scene[i]->data.find(R"("type":0)") != std::string::npos);
    times.push_back(scene[i]->log_time);
  }
  CHECK(times == std::vector<std::uint64_t>{1'000'000'000u, 2'000'000'000u, 3'000'000'000u,
                                            4'000'000'000u, 4'500'000'000u});
  // The last track: a point every 0.1 m of the flown positions, ending at the last one.
  std::vector<Eigen::Vector3d> track;
  for (const sim::SimSample& s : fl.samples) {
    const Eigen::Vector3d p(log_rounded(s.r_N.x()), log_rounded(s.r_N.y()), log_rounded(s.r_N.z()));
    if (track.empty() || (p - track.back()).norm() >= 0.1) track.push_back(p);
  }
  const Eigen::Vector3d end(log_rounded(fl.samples.back().r_N.x()),
                            log_rounded(fl.samples.back().r_N.y()),
                            log_rounded(fl.samples.back().r_N.z()));
  if (track.back() != end) track.push_back(end);
  REQUIRE(track.size() > 100);
  CHECK(line_points(scene.back()->data) == track.size());
  JsonWriter last;
  last.begin_object().number("x", track.back().x()).number("y", track.back().y());
  last.number("z", track.back().z()).end_object();
  CHECK(scene.back()->data.find(std::string(last.view()) + "]") != std::string::npos);
}

TEST_CASE("SimLogMcapWriter: the same flight gives the same bytes", "[sim][mcap]") {
  McapOptions options;
  options.chunk_size_bytes = 32 * 1024;
  const std::string a = write_sim_mcap("same_a.mcap", options);
  const std::string b = write_sim_mcap("same_b.mcap", options);
  CHECK(a.size() > 100'000);
  CHECK(a == b);
}

TEST_CASE("SimLogMcapWriter: a long track is thinned to a bounded number of points",
          "[sim][mcap]") {
  const std::string path = temp("long.mcap");
  const int rows = 12000;  // 0.15 m apart on a straight line: 1800 m
  {
    OutputFile out(path);
    SimLogMcapWriter log(out, race_track());
    for (int i = 0; i < rows; ++i) {
      sim::SimSample s;
      s.t_s = 0.01 * i;
      s.r_N = {0.15 * i, 0.0, -10.0};
      log.write(s);
    }
    log.finish();
    out.commit();
  }
  const McapFile f = read_mcap(read_text_file(path));
  std::filesystem::remove(path);
  std::string last_scene;
  std::size_t scenes = 0;
  for (const auto& m : f.messages) {
    if (f.channels.at(m.channel_id).topic == "/sim/scene") {
      last_scene = m.data;
      ++scenes;
    }
  }
  CHECK(scenes == 1 + 120);  // the path, then t = 1 ... 119 s and the last row (119.99 s)
  const std::size_t points = line_points(last_scene);
  CHECK(points <= kSimTrackMaxPoints + 1);
  CHECK(points >= kSimTrackMaxPoints / 2);
  CHECK(last_scene.find(R"("points":[{"x":0,"y":0,"z":-10})") != std::string::npos);
  CHECK(last_scene.find(R"({"x":1799.85,"y":0,"z":-10}])") != std::string::npos);
}

TEST_CASE("SimLogMcapWriter: a log without rows still has every channel", "[sim][mcap]") {
  const std::string path = temp("empty.mcap");
  {
    OutputFile out(path);
    SimLogMcapWriter log(out, race_track());
    log.finish();
    out.commit();
  }
  const McapFile f = read_mcap(read_text_file(path));
  std::filesystem::remove(path);
  CHECK(f.channels.size() == 10);
  CHECK(f.stats.message_count == 2);  // ned in enu and the path scene, at 0
  CHECK(f.stats.end == 0);
}

TEST_CASE("pathsim: MCAP by extension or --format, CSV otherwise, --output-off by its own name",
          "[sim][mcap]") {
  using qpath::test::run_tool;
  using qpath::test::tool;
  const std::string magic("\x89MCAP0\r\n", 8);
  const std::string track = std::string(QPATH_SOURCE_DIR) + "/paths/race_track.yaml";
  const std::string args = " " + track + " --speed 12 --duration 2 -q";
  const std::string by_name = temp("cli.mcap"), by_flag = temp("cli_flag.log"),
                    csv = temp("cli.csv"), forced_csv = temp("cli_forced.mcap"),
                    off = temp("cli_off.mcap");

  auto r = run_tool(tool("pathsim") + args + " -o " + by_name);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  std::string bytes = read_text_file(by_name);
  REQUIRE(bytes.size() > 16);
  CHECK(bytes.substr(0, 8) == magic);
  CHECK(bytes.substr(bytes.size() - 8) == magic);
  const McapFile f = read_mcap(bytes);
  CHECK(f.stats.end == 2'000'000'000u);
  CHECK(f.chunks.at(0).compression == "zstd");

  r = run_tool(tool("pathsim") + args + " --format mcap --compression lz4 -o " + by_flag);
  REQUIRE(r.exit_code == 0);
  bytes = read_text_file(by_flag);
  CHECK(bytes.substr(0, 8) == magic);
  CHECK(read_mcap(bytes).chunks.at(0).compression == "lz4");

  r = run_tool(tool("pathsim") + args + " --format csv -o " + forced_csv);
  REQUIRE(r.exit_code == 0);
  CHECK(read_text_file(forced_csv).rfind(sim_log_csv_header() + "\n", 0) == 0);

  r = run_tool(tool("pathsim") + args + " --compare -o " + csv + " --output-off " + off);
  REQUIRE(r.exit_code == 0);
  CHECK(read_text_file(csv).rfind(sim_log_csv_header() + "\n", 0) == 0);
  CHECK(read_text_file(off).substr(0, 8) == magic);

  r = run_tool(tool("pathsim") + args + " --compression brotli -o " + by_name);
  CHECK(r.exit_code == 2);
  for (const std::string& p : {by_name, by_flag, csv, forced_csv, off}) std::filesystem::remove(p);
}

namespace {

// The CSV cells of the flight, by row and column name.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  double at(std::size_t row, std::string_view column) const {
    const auto it = std::find(header.begin(), header.end(), column);
    REQUIRE(it != header.end());
    return std::stod(rows.at(row).at(static_cast<std::size_t>(it - header.begin())));
  }
};

CsvTable csv_table(const std::string& csv) {
  CsvTable t;
  std::vector<std::string> lines = split(csv, '\n');
  lines.pop_back();  // after the last line end
  t.header = split(lines.front(), ',');
  for (std::size_t i = 1; i < lines.size(); ++i) t.rows.push_back(split(lines[i], ','));
  return t;
}

}  // namespace

TEST_CASE("SimLogCdrWriter: every field of /sim/log is the CSV's number within the resolution",
          "[sim][mcap][cdr]") {
  const Flight& fl = flight();
  const CsvTable csv = csv_table(fl.csv);
  REQUIRE(csv.rows.size() == fl.samples.size());
  McapOptions options;
  options.compression = GENERATE(McapCompression::zstd, McapCompression::lz4);
  options.chunk_size_bytes = 16 * 1024;
  const McapFile f = read_mcap(write_sim_mcap<SimLogCdrWriter>("cdr.mcap", options));
  CHECK(f.chunks.size() > 3);

  std::map<std::string, std::uint16_t> topic;
  for (const auto& [id, ch] : f.channels) {
    CHECK(ch.message_encoding == "cdr");
    CHECK(f.schemas.at(ch.schema_id).encoding == "ros2msg");
    topic[ch.topic] = id;
  }
  REQUIRE(topic.size() == 3);
  CHECK(f.schemas.at(f.channels.at(topic.at("/sim/log")).schema_id).name ==
        "qpath_msgs/msg/SimLog");
  CHECK(f.schemas.at(f.channels.at(topic.at("/tf")).schema_id).name == "tf2_msgs/msg/TFMessage");
  CHECK(f.schemas.at(f.channels.at(topic.at("/sim/scene")).schema_id).name ==
        "foxglove_msgs/msg/SceneUpdate");

  // /sim/log: every row, every column but the measured rates' repetition in "rates".
  std::size_t row = 0, transforms = 0;
  double worst_f32 = 0.0, worst_f64 = 0.0;
  for (const test::McapMessage& m : f.messages) {
    const std::string& name = f.channels.at(m.channel_id).topic;
    if (name == "/tf") {
      // ned in enu, then vehicle and reference in ned, at the row's time.
      test::CdrReader r(m.data);
      REQUIRE(r.u32() == 3);
      for (const char* child : {"ned", "vehicle", "reference"}) {
        const std::uint64_t stamp = static_cast<std::uint64_t>(r.i32()) * 1'000'000'000u + r.u32();
        CHECK(stamp == m.log_time);
        CHECK(r.string() == (child == std::string("ned") ? "enu" : "ned"));
        CHECK(r.string() == child);
        for (int i = 0; i < 7; ++i) r.f64();
      }
      CHECK(r.left() == 0);
      ++transforms;
      continue;
    }
    if (name != "/sim/log") continue;
    REQUIRE(row < fl.samples.size());
    INFO("row " << row);
    const sim::SimSample& s = fl.samples[row];
    CHECK(m.log_time == sim_log_time_ns(s.t_s));
    test::CdrReader r(m.data);
    const double t = r.f64();
    CHECK(t == sim_log_quantized(s.t_s));
    worst_f64 = std::max(worst_f64, std::abs(t - csv.at(row, "t_s")));
    const SimLogRow values = sim_log_row(s);
    for (const SimLogTopic& group : sim_log_topics()) {
      for (std::string_view column : group.fields) {
        if (column == "t_s") continue;
        if (group.topic == "/sim/rates" && column.find("_cmd_") == std::string_view::npos) continue;
        INFO(column);
        const auto i = static_cast<std::size_t>(
            std::find(sim_log_columns().begin(), sim_log_columns().end(), column) -
            sim_log_columns().begin());
        const double exact = values[i];
        const double cell = csv.at(row, column);
        switch (sim_log_cdr_field_type(column)) {
          case ros2::FieldType::float64: {
            const double v = r.f64();
            CHECK(v == sim_log_quantized(exact));
            worst_f64 = std::max(worst_f64, std::abs(v - cell));
            break;
          }
          case ros2::FieldType::float32: {
            const double v = r.f32();
            CHECK(v == static_cast<float>(sim_log_quantized(exact)));
            worst_f32 = std::max(worst_f32, std::abs(v - cell) / (1.0 + std::abs(cell)));
            break;
          }
          case ros2::FieldType::int32:
            CHECK(r.i32() == static_cast<std::int32_t>(cell));
            break;
          case ros2::FieldType::boolean:
            CHECK(r.u8() == static_cast<std::uint8_t>(cell));
            break;
          case ros2::FieldType::string:
            FAIL("no string columns in the sim log");
        }
      }
    }
    CHECK(r.left() == 0);
    ++row;
  }
  CHECK(row == fl.samples.size());
  // CSV rounding (0.5e-6) plus the 2^-20 grid (0.48e-6), and float32's 6e-8 relative.
  CHECK(worst_f64 <= 1.0e-6);
  CHECK(worst_f32 <= 1.0e-6);
  CHECK(worst_f64 > 0.0);  // the comparison saw rounded numbers
  // 4.5 s: a transform at 0, 0.1, ..., 4.5 s.
  CHECK(transforms == 46);

  // The scene: one message, the last one written, at log time 0: path and flown track.
  const test::McapMessage& last = f.messages.back();
  REQUIRE(f.channels.at(last.channel_id).topic == "/sim/scene");
  CHECK(last.log_time == 0);
  CHECK(f.stats.channel_message_counts.at(topic.at("/sim/scene")) == 1);
  CHECK(f.stats.start == 0);
  CHECK(f.stats.end == sim_log_time_ns(fl.samples.back().t_s));
  CHECK(last.data.find(std::string("\x05\0\0\0path\0", 9)) != std::string::npos);
  CHECK(last.data.find(std::string("\x06\0\0\0track\0", 10)) != std::string::npos);
}

TEST_CASE("SimLogCdrWriter: the same flight gives the same bytes; no rows still has channels",
          "[sim][mcap][cdr]") {
  McapOptions options;
  options.chunk_size_bytes = 32 * 1024;
  const std::string a = write_sim_mcap<SimLogCdrWriter>("cdr_a.mcap", options);
  const std::string b = write_sim_mcap<SimLogCdrWriter>("cdr_b.mcap", options);
  CHECK(a.size() > 20'000);
  CHECK(a == b);

  const std::string path = temp("cdr_empty.mcap");
  {
    OutputFile out(path);
    SimLogCdrWriter log(out, race_track());
    log.finish();
    out.commit();
  }
  const McapFile f = read_mcap(read_text_file(path));
  std::filesystem::remove(path);
  CHECK(f.channels.size() == 3);
  CHECK(f.stats.message_count == 1);  // the scene with the path alone
  CHECK(f.messages.at(0).data.find(std::string("\x06\0\0\0track\0", 10)) == std::string::npos);
}

TEST_CASE("SimLogCdrWriter: a race-track lap takes at most half the CSV's bytes (zstd)",
          "[sim][mcap][cdr]") {
  // The figure of tests/bench/bench_mcap.cpp (BM_SimLapLog), as a byte count: deterministic.
  sim::SimConfig config;
  config.speed = sim::ConstantSpeed{12.0};
  const std::string csv_path = temp("lap.csv"), mcap_path = temp("lap.mcap");
  for (const bool mcap : {false, true}) {
    OutputFile out(mcap ? mcap_path : csv_path);
    SimLogFormat format;
    if (mcap) format.mcap = McapOptions{};
    simulate_with_log(race_track(), Vehicle{}, config, out, format);
    out.commit();
  }
  const auto csv = std::filesystem::file_size(csv_path);
  const auto mcap = std::filesystem::file_size(mcap_path);
  INFO("csv " << csv << " B, mcap " << mcap << " B");
  CHECK(read_mcap(read_text_file(mcap_path)).channels.at(1).message_encoding == "cdr");
  CHECK(static_cast<double>(mcap) <= 0.5 * static_cast<double>(csv));
  std::filesystem::remove(csv_path);
  std::filesystem::remove(mcap_path);
}

TEST_CASE("pathsim: CDR by default, JSON with --encoding json, other encodings rejected",
          "[sim][mcap][cdr]") {
  using qpath::test::run_tool;
  using qpath::test::tool;
  std::string args = " ";
  args += QPATH_SOURCE_DIR;
  args += "/paths/race_track.yaml --speed 12 --duration 1 -q -o ";
  const std::string file = temp("encoding.mcap");
  for (const std::string encoding : {"", "cdr", "json"}) {
    INFO(encoding);
    const auto r = run_tool(tool("pathsim") + args + file +
                            (encoding.empty() ? "" : " --encoding " + encoding));
    REQUIRE(r.exit_code == 0);
    const McapFile f = read_mcap(read_text_file(file));
    for (const auto& [id, ch] : f.channels) {
      CHECK(ch.message_encoding == (encoding == "json" ? "json" : "cdr"));
    }
  }
  const auto r = run_tool(tool("pathsim") + args + file + " --encoding xml");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("--encoding") != std::string::npos);
  std::filesystem::remove(file);
}
