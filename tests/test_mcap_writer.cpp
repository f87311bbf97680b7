// The MCAP writer, checked byte by byte by a reader of the tests' own (mcap_test_reader.hpp), and
// the JSON messages, Foxglove encoders and path MCAP built on it.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cdr_test_reader.hpp"
#include "mcap_test_reader.hpp"
#include "qpath/io/csv/path_csv.hpp"
#include "qpath/io/mcap/cdr.hpp"
#include "qpath/io/mcap/foxglove.hpp"
#include "qpath/io/mcap/json_message.hpp"
#include "qpath/io/mcap/mcap_writer.hpp"
#include "qpath/io/mcap/path_mcap.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/path/path_generator.hpp"

using namespace qpath;
using qpath::test::McapFile;
using qpath::test::read_mcap;

namespace {

std::string temp_path(const std::string& name) {
  // (Not string + "..." + name: GCC 12's -Warray-bounds takes its inlined copy for an overflow.)
  return fmt::format("{}/test_mcap_writer_{}", QPATH_BINARY_DIR, name);
}

// Writes an MCAP file through OutputFile with body() between construction and finish(), and
// returns its bytes.
std::string write_mcap(const std::string& name, const McapOptions& options,
                       const std::function<void(McapWriter&)>& body) {
  const std::string path = temp_path(name + ".mcap");
  {
    OutputFile out(path);
    McapWriter writer(out, options);
    body(writer);
    writer.finish();
    REQUIRE(writer.bytes_written() > 0);
    out.commit();
  }
  return read_text_file(path);
}

McapOptions with_compression(McapCompression c, std::size_t chunk_size = 1 << 20) {
  McapOptions o;
  o.compression = c;
  o.chunk_size_bytes = chunk_size;
  return o;
}

std::uint64_t le_at(const std::string& bytes, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i)
    v |= std::uint64_t(static_cast<unsigned char>(bytes[at + i])) << 8 * i;
  return v;
}

// Three channels on two schemas, `count` messages spread over the first two (the third stays
// empty), log times 1 ms apart.
void write_three_channels(McapWriter& w, int count) {
  const std::uint16_t s1 = w.add_schema("test.A", "jsonschema", R"({"type":"object"})");
  const std::uint16_t s2 = w.add_schema("test.B", "jsonschema", R"({"type":"object"})");
  const std::uint16_t a = w.add_channel(s1, "/a", "json", {{"k", "v"}});
  const std::uint16_t b = w.add_channel(s2, "/b", "json");
  w.add_channel(s2, "/unused", "json");
  for (int i = 0; i < count; ++i) {
    const std::string data = fmt::format(R"({{"i":{},"x":{}}})", i, 0.1 * i);
    w.write_message(i % 3 == 2 ? b : a, 1'000'000u * static_cast<std::uint64_t>(i), data);
  }
}

const McapCompression kAll[] = {McapCompression::none, McapCompression::zstd, McapCompression::lz4};

}  // namespace

TEST_CASE("parse_mcap_compression: names round-trip, others are refused") {
  for (McapCompression c : kAll) CHECK(parse_mcap_compression(mcap_compression_name(c)) == c);
  CHECK_FALSE(parse_mcap_compression("gzip").has_value());
  CHECK_FALSE(parse_mcap_compression("").has_value());
  CHECK(McapOptions{}.compression == McapCompression::zstd);
}

TEST_CASE("McapWriter: an empty file has header, data end, statistics, offsets and footer") {
  for (McapCompression c : kAll) {
    const std::string bytes = write_mcap(fmt::format("empty_{}", mcap_compression_name(c)),
                                         with_compression(c), [](McapWriter&) {});
    // Exact layout: magic, Header(profile "", library "qpath 0.1"), DataEnd, Statistics,
    // SummaryOffset(0x0B), Footer, magic.
    const std::size_t header = 9 + 4 + 4 + 9, data_end = 9 + 4, stats = 9 + 46, offset = 9 + 17;
    REQUIRE(bytes.size() == 8 + header + data_end + stats + offset + 29 + 8);
    CHECK(bytes.substr(0, 8) == std::string("\x89MCAP0\r\n", 8));
    CHECK(bytes[8] == 0x01);
    CHECK(le_at(bytes, 9, 8) == 4 + 4 + 9);
    CHECK(bytes.substr(8 + 9 + 8, 9) == "qpath 0.1");
    CHECK(bytes[8 + header] == 0x0F);
    CHECK(le_at(bytes, 8 + header + 9, 4) == test::test_crc32(bytes.substr(0, 8 + header)));
    const std::size_t summary_start = 8 + header + data_end;
    CHECK(bytes[summary_start] == 0x0B);
    const std::size_t footer = bytes.size() - 8 - 29;
    CHECK(bytes[footer] == 0x02);
    CHECK(le_at(bytes, footer + 9, 8) == summary_start);
    CHECK(le_at(bytes, footer + 17, 8) == summary_start + stats);

    const McapFile f = read_mcap(bytes);
    CHECK(f.messages.empty());
    CHECK(f.chunks.empty());
    CHECK(f.stats.message_count == 0);
    CHECK(f.stats.start == 0);
    CHECK(f.stats.end == 0);
    CHECK(f.summary_opcodes == std::vector<std::uint8_t>{0x0B});
    CHECK(f.library == "qpath 0.1");
  }
}

TEST_CASE("McapWriter: channels without messages still appear in summary and statistics") {
  const std::string bytes = write_mcap("channels_only", {}, [](McapWriter& w) {
    w.add_channel(w.add_schema("s", "jsonschema", "{}"), "/x", "json");
  });
  const McapFile f = read_mcap(bytes);
  CHECK(f.chunks.empty());
  CHECK(f.stats.channel_count == 1);
  CHECK(f.stats.channel_message_counts.at(1) == 0);
  CHECK(f.summary_opcodes == std::vector<std::uint8_t>{0x03, 0x04, 0x0B});
}

TEST_CASE("McapWriter: messages go in chunks with CRCs, message indexes and a full summary") {
  const McapCompression c =
      GENERATE(McapCompression::none, McapCompression::zstd, McapCompression::lz4);
  const std::size_t chunk_size = 4096;
  const int count = 2000;
  const std::string bytes =
      write_mcap(fmt::format("chunks_{}", mcap_compression_name(c)),
                 with_compression(c, chunk_size), [&](McapWriter& w) {
                   write_three_channels(w, count);
                   CHECK(w.statistics().message_count == static_cast<std::uint64_t>(count));
                 });
  const McapFile f = read_mcap(bytes);  // throws on any CRC, index or offset mismatch
  INFO("compression " << mcap_compression_name(c));

  REQUIRE(f.messages.size() == static_cast<std::size_t>(count));
  std::map<std::uint16_t, std::uint32_t> next_sequence;
  for (int i = 0; i < count; ++i) {
    const test::McapMessage& m = f.messages[i];
    CHECK(m.channel_id == (i % 3 == 2 ? 2 : 1));
    CHECK(m.log_time == 1'000'000u * static_cast<std::uint64_t>(i));
    CHECK(m.publish_time == m.log_time);
    CHECK(m.sequence == next_sequence[m.channel_id]++);
    CHECK(m.data == fmt::format(R"({{"i":{},"x":{}}})", i, 0.1 * i));
  }
  REQUIRE(f.chunks.size() > 5);
  const std::string expected_compression =
      c == McapCompression::none ? "" : std::string(mcap_compression_name(c));
  std::size_t largest_record = 0;
  for (const test::McapMessage& m : f.messages) {
    largest_record = std::max(largest_record, 9 + 22 + m.data.size());
  }
  for (const test::McapChunkInfo& k : f.chunks) {
    CHECK(k.compression == expected_compression);
    CHECK(k.crc != 0);
    // Bounded: a chunk is closed as soon as it reaches the chunk size.
    CHECK(k.uncompressed_size < chunk_size + largest_record);
    if (c != McapCompression::none) CHECK(k.compressed_size < k.uncompressed_size);
  }
  CHECK(f.schemas.size() == 2);
  CHECK(f.schemas.at(1).name == "test.A");
  CHECK(f.schemas.at(2).encoding == "jsonschema");
  CHECK(f.channels.size() == 3);
  CHECK(f.channels.at(1).metadata.at("k") == "v");
  CHECK(f.channels.at(3).topic == "/unused");
  CHECK(f.stats.channel_message_counts.at(3) == 0);
  CHECK(f.stats.channel_message_counts.at(2) == count / 3);
  CHECK(f.stats.start == 0);
  CHECK(f.stats.end == 1'000'000u * (count - 1));
  CHECK(f.summary_opcodes.front() == 0x03);
  CHECK(f.summary_opcodes.back() == 0x08);
  CHECK(f.summary_offsets.size() == 4);
}

TEST_CASE("McapWriter: channels added between messages come before the chunks using them") {
  for (McapCompression c : kAll) {
    const std::string bytes = write_mcap("late", with_compression(c, 1000), [](McapWriter& w) {
      const std::uint16_t a = w.add_channel(0, "/a", "json");
      std::uint16_t late = 0;
      for (std::uint64_t i = 0; i < 300; ++i) {
        if (i == 150)
          late = w.add_channel(w.add_schema("late", "jsonschema", "{}"), "/late", "json");
        w.write_message(late && i % 2 ? late : a, i, fmt::format("{{\"i\":{}}}", i));
      }
    });
    const McapFile f = read_mcap(bytes);  // throws if a message precedes its channel
    CHECK(f.stats.channel_message_counts.at(2) == 75);
    CHECK(f.stats.channel_message_counts.at(1) == 225);
    CHECK(f.schemas.at(1).name == "late");
    CHECK(f.channels.at(2).schema_id == 1);
  }
}

TEST_CASE("McapWriter: log times out of order are indexed sorted, chunk ranges are min/max") {
  const std::string bytes = write_mcap("unordered", {}, [](McapWriter& w) {
    const std::uint16_t ch = w.add_channel(0, "/t", "json");
    for (std::uint64_t t : {5u, 3u, 9u, 3u, 1u}) w.write_message(ch, t, "{}");
  });
  const McapFile f = read_mcap(bytes);  // checks the index is sorted and points right
  REQUIRE(f.chunks.size() == 1);
  CHECK(f.chunks[0].start == 1);
  CHECK(f.chunks[0].end == 9);
  CHECK(f.stats.start == 1);
  CHECK(f.stats.end == 9);
  CHECK(f.messages[2].log_time == 9);  // file order is writing order
}

TEST_CASE("McapWriter: the same input gives the same bytes") {
  for (McapCompression c : kAll) {
    const auto body = [](McapWriter& w) { write_three_channels(w, 500); };
    const McapOptions o = with_compression(c, 2000);
    CHECK(write_mcap("same1", o, body) == write_mcap("same2", o, body));
  }
}

TEST_CASE("McapWriter: background compression gives the same bytes as compressing in line") {
  for (McapCompression c : kAll) {
    const auto body = [](McapWriter& w) { write_three_channels(w, 3000); };
    McapOptions background = with_compression(c, 3000), inline_ = background;
    background.background_compression = true;
    inline_.background_compression = false;
    const std::string a = write_mcap("background", background, body);
    CHECK(a == write_mcap("inline", inline_, body));
    CHECK(read_mcap(a).chunks.size() > 10);
  }
}

TEST_CASE("McapWriter: a flipped byte in a chunk is caught by the chunk CRC") {
  std::string bytes = write_mcap("flip", with_compression(McapCompression::none),
                                 [](McapWriter& w) { write_three_channels(w, 10); });
  const McapFile f = read_mcap(bytes);
  REQUIRE(f.chunks.size() == 1);
  // The chunk record ends with the last message's data, {"i":9,"x":0.9}: change its last digit.
  const std::size_t at = f.chunks[0].offset + f.chunks[0].length - 2;
  REQUIRE(bytes[at] == '9');
  bytes[at] = bytes[at] == '1' ? '2' : '1';
  CHECK_THROWS_WITH(read_mcap(bytes), Catch::Contains("CRC"));
}

TEST_CASE("McapWriter: misuse throws InputError") {
  const std::string path = temp_path("misuse.mcap");
  OutputFile out(path);
  McapOptions zero_chunk;
  zero_chunk.chunk_size_bytes = 0;
  CHECK_THROWS_AS(McapWriter(out, zero_chunk), InputError);
  McapOptions bad_level;
  bad_level.zstd_level = 1000;
  CHECK_THROWS_AS(McapWriter(out, bad_level), InputError);

  McapWriter w(out);
  CHECK_THROWS_AS(w.add_channel(7, "/x", "json"), InputError);
  const std::uint16_t ch = w.add_channel(0, "/x", "json");
  CHECK_THROWS_AS(w.add_channel(0, "/y", "json", {{"a", "1"}, {"a", "2"}}), InputError);
  CHECK_THROWS_AS(w.write_message(0, 0, "{}"), InputError);
  CHECK_THROWS_AS(w.write_message(static_cast<std::uint16_t>(ch + 5), 0, "{}"), InputError);
  w.write_message(ch, 0, "{}");
  w.finish();
  CHECK_THROWS_AS(w.write_message(ch, 1, "{}"), InputError);
  CHECK_THROWS_AS(w.finish(), InputError);
}

TEST_CASE("JsonWriter: objects, arrays, escaping, shortest numbers, non-finite as null") {
  JsonWriter w;
  w.begin_object()
      .number("a", 0.1)
      .number("b", 1.0)
      .number("c", -2.5e-300)
      .number("nan", std::nan(""))
      .number("inf", -std::numeric_limits<double>::infinity())
      .integer("i", -42)
      .boolean("t", true)
      .string("s", "q\"\\\n\x01")
      .begin_array("v")
      .number(1)
      .begin_object()
      .end_object()
      .begin_array()
      .end_array()
      .string("x")
      .end_array()
      .raw("r", "[1,2]")
      .end_object();
  CHECK(w.view() == R"({"a":0.1,"b":1,"c":-2.5e-300,"nan":null,"inf":null,"i":-42,"t":true,)"
                    R"("s":"q\"\\\n\u0001","v":[1,{},[],"x"],"r":[1,2]})");
  w.clear();
  w.begin_array().number(1.0 / 3.0).end_array();
  CHECK(w.view() == "[0.3333333333333333]");
}

TEST_CASE("flat_number_schema: an object schema with one number property per field") {
  CHECK(flat_number_schema("t", {"a", "b"}) ==
        R"({"title":"t","type":"object","properties":{"a":{"type":"number"},)"
        R"("b":{"type":"number"}},"required":["a","b"]})");
}

TEST_CASE("foxglove: messages carry every required field") {
  JsonWriter w;
  foxglove::write_pose_in_frame(w, 1'500'000'000, "ned", {1, 2, 3}, Eigen::Quaterniond::Identity());
  CHECK(w.view() == R"({"timestamp":{"sec":1,"nsec":500000000},"frame_id":"ned","pose":)"
                    R"({"position":{"x":1,"y":2,"z":3},"orientation":{"x":0,"y":0,"z":0,"w":1}}})");
  w.clear();
  foxglove::write_ned_in_enu(w, 0);
  CHECK(w.view().find(R"("parent_frame_id":"enu","child_frame_id":"ned")") != std::string::npos);
  // The transform maps north to y, east to x and down to -z of "enu".
  const double h = std::sqrt(0.5);
  const Eigen::Quaterniond q(0.0, h, h, 0.0);
  CHECK((q * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm() < 1e-15);
  CHECK((q * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitX()).norm() < 1e-15);
  CHECK((q * Eigen::Vector3d::UnitZ() + Eigen::Vector3d::UnitZ()).norm() < 1e-15);

  w.clear();
  foxglove::SceneEntity e;
  e.id = "p";
  foxglove::Line line;
  line.points = {{0, 0, 0}, {1, 0, 0}};
  e.lines.push_back(line);
  foxglove::write_scene_update(w, {e});
  const std::string_view s = w.view();
  for (const char* field : {"\"deletions\":[]",
                            "\"entities\":[{",
                            "\"timestamp\":",
                            "\"frame_id\":\"ned\"",
                            "\"id\":\"p\"",
                            "\"lifetime\":{\"sec\":0,\"nsec\":0}",
                            "\"frame_locked\":false",
                            "\"metadata\":[]",
                            "\"arrows\":[]",
                            "\"cubes\":[]",
                            "\"spheres\":[]",
                            "\"cylinders\":[]",
                            "\"triangles\":[]",
                            "\"texts\":[]",
                            "\"models\":[]",
                            "\"lines\":[{\"type\":0,",
                            "\"thickness\":2",
                            "\"scale_invariant\":true",
                            "\"points\":[{\"x\":0,\"y\":0,\"z\":0},{\"x\":1,\"y\":0,\"z\":0}]",
                            "\"colors\":[]",
                            "\"indices\":[]",
                            "\"color\":{\"r\":1,\"g\":1,\"b\":1,\"a\":1}"}) {
    INFO(field);
    CHECK(s.find(field) != std::string_view::npos);
  }
  for (const std::string& schema :
       {foxglove::pose_in_frame_schema(), foxglove::frame_transform_schema(),
        foxglove::scene_update_schema()}) {
    CHECK(schema.rfind(R"({"title":"foxglove.)", 0) == 0);
    CHECK(schema.find(R"("type":"object","properties":{)") != std::string::npos);
  }
}

namespace {

// "k1":v1,"k2":v2 of a flat JSON object -> {"v1","v2"} (no nesting, no strings with commas).
std::vector<std::string> flat_values(std::string_view json, std::vector<std::string>* keys) {
  REQUIRE(json.size() >= 2);
  REQUIRE(json.front() == '{');
  REQUIRE(json.back() == '}');
  json = json.substr(1, json.size() - 2);
  std::vector<std::string> values;
  while (!json.empty()) {
    const std::size_t comma = json.find(',');
    const std::string_view member = json.substr(0, comma);
    const std::size_t colon = member.find(':');
    REQUIRE(colon != std::string_view::npos);
    if (keys) keys->emplace_back(member.substr(1, colon - 2));
    values.emplace_back(member.substr(colon + 1));
    json = comma == std::string_view::npos ? std::string_view() : json.substr(comma + 1);
  }
  return values;
}

}  // namespace

TEST_CASE("write_path_mcap: the race track's samples carry the same numbers as its CSV") {
  GenerateOptions generate;
  generate.step_m = 0.05;
  const Path path = generate_path(
      load_script(std::string(QPATH_SOURCE_DIR) + "/paths/race_track.yaml"), generate);
  REQUIRE(path.samples.size() > 1000);
  const std::string csv_path = temp_path("race_track.csv");
  {
    OutputFile out(csv_path);
    write_path_csv(path, out);
    out.commit();
  }
  const std::string csv = read_text_file(csv_path);

  const McapCompression c =
      GENERATE(McapCompression::none, McapCompression::zstd, McapCompression::lz4);
  const std::string mcap_path =
      temp_path(fmt::format("race_track_{}.mcap", mcap_compression_name(c)));
  {
    OutputFile out(mcap_path);
    McapOptions options = with_compression(c);
    options.message_encoding = MessageEncoding::json;
    write_path_mcap(path, out, options);
    out.commit();
  }
  const McapFile f = read_mcap(read_text_file(mcap_path));

  std::map<std::string, std::uint16_t> topic;
  for (const auto& [id, ch] : f.channels) {
    topic[ch.topic] = id;
    CHECK(ch.message_encoding == "json");
    CHECK(f.schemas.at(ch.schema_id).encoding == "jsonschema");
  }
  REQUIRE(topic.size() == 4);
  CHECK(f.schemas.at(f.channels.at(topic.at("/path/samples")).schema_id).name ==
        "qpath.PathSample");
  CHECK(f.schemas.at(f.channels.at(topic.at("/path/scene")).schema_id).name ==
        "foxglove.SceneUpdate");
  CHECK(f.schemas.at(f.channels.at(topic.at("/path/pose")).schema_id).name ==
        "foxglove.PoseInFrame");
  CHECK(f.schemas.at(f.channels.at(topic.at("/tf")).schema_id).name == "foxglove.FrameTransform");
  CHECK(f.stats.channel_message_counts.at(topic.at("/path/samples")) == path.samples.size());
  CHECK(f.stats.channel_message_counts.at(topic.at("/path/scene")) == 1);
  CHECK(f.stats.channel_message_counts.at(topic.at("/tf")) == 1);
  const std::size_t stride = path_pose_stride(path);
  CHECK(stride == 2);
  CHECK(f.stats.channel_message_counts.at(topic.at("/path/pose")) ==
        (path.samples.size() - 1) / stride + 1 + ((path.samples.size() - 1) % stride != 0));
  // 1 m of arclength = 1 s of log time.
  CHECK(f.stats.start == 0);
  CHECK(f.stats.end == static_cast<std::uint64_t>(std::llround(path.length_m() * 1e9)));

  // Every sample message equals its CSV row, field by field, as text.
  std::size_t line_start = 0, row = 0;
  const auto next_line = [&] {
    const std::size_t end = csv.find('\n', line_start);
    const std::string line = csv.substr(line_start, end - line_start);
    line_start = end + 1;
    return line;
  };
  const std::string header = next_line();
  CHECK(header == path_csv_header());
  for (const test::McapMessage& m : f.messages) {
    if (m.channel_id != topic.at("/path/samples")) continue;
    std::vector<std::string> keys;
    const std::vector<std::string> values = flat_values(m.data, &keys);
    CHECK(fmt::format("{}", fmt::join(keys, ",")) == header);
    const std::string line = next_line();
    CHECK(fmt::format("{}", fmt::join(values, ",")) == line);
    CHECK(m.log_time == path_log_time_ns(path.samples[row].l_m));
    ++row;
  }
  CHECK(row == path.samples.size());
  // The schema lists the same fields.
  const std::string schema = f.schemas.at(f.channels.at(topic.at("/path/samples")).schema_id).data;
  for (const char* key : {"l_m", "ddk2_1pm3", "command"}) {
    CHECK(schema.find(fmt::format("\"{}\":{{\"type\"", key)) != std::string::npos);
  }
}

TEST_CASE("write_path_mcap in CDR: every sample is its CSV row's numbers, exactly", "[mcap][cdr]") {
  GenerateOptions generate;
  generate.step_m = 0.05;
  const Path path = generate_path(
      load_script(std::string(QPATH_SOURCE_DIR) + "/paths/race_track.yaml"), generate);
  const std::string mcap_path = temp_path("race_track_cdr.mcap");
  {
    OutputFile out(mcap_path);
    write_path_mcap(path, out, with_compression(McapCompression::zstd, 64 * 1024));
    out.commit();
  }
  const McapFile f = read_mcap(read_text_file(mcap_path));
  std::map<std::string, std::uint16_t> topic;
  for (const auto& [id, ch] : f.channels) {
    topic[ch.topic] = id;
    CHECK(ch.message_encoding == "cdr");
    CHECK(f.schemas.at(ch.schema_id).encoding == "ros2msg");
  }
  REQUIRE(topic.size() == 4);
  const std::string schema = f.schemas.at(f.channels.at(topic.at("/path/samples")).schema_id).data;
  CHECK(schema.rfind("float64 l_m  # arclength [m]\n", 0) == 0);
  CHECK(schema.find("\nint32 command  # ") != std::string::npos);
  std::size_t row = 0;
  for (const test::McapMessage& m : f.messages) {
    if (m.channel_id != topic.at("/path/samples")) continue;
    REQUIRE(row < path.samples.size());
    const auto want = path_row(path.samples[row]);
    test::CdrReader r(m.data);
    for (std::size_t i = 0; i + 1 < want.size(); ++i) CHECK(r.f64() == want[i]);
    CHECK(r.i32() == path.samples[row].command);
    CHECK(r.left() == 0);
    CHECK(m.log_time == path_log_time_ns(path.samples[row].l_m));
    ++row;
  }
  CHECK(row == path.samples.size());
  // /tf: one TFMessage with "ned" in "enu".
  for (const test::McapMessage& m : f.messages) {
    if (m.channel_id != topic.at("/tf")) continue;
    test::CdrReader r(m.data);
    CHECK(r.u32() == 1);
    CHECK(r.i32() == 0);
    CHECK(r.u32() == 0);
    CHECK(r.string() == "enu");
    CHECK(r.string() == "ned");
    for (double want : {0.0, 0.0, 0.0, std::sqrt(0.5), std::sqrt(0.5), 0.0, 0.0}) {
      CHECK(r.f64() == Approx(want).margin(1e-15));
    }
  }
}

TEST_CASE("CdrWriter: the CDR_LE header, alignment from after it, strings with their NUL",
          "[mcap]") {
  qpath::CdrWriter w;
  w.u8(7);            // at 0
  w.u32(0x01020304);  // padded to 4
  w.string("ab");     // length 3 (with the NUL) at 8, then 'a' 'b' '\0' at 12..14
  w.f64(1.0);         // padded to 16 (one byte)
  w.sequence(2);      // at 24
  w.f32(2.0f);        // at 28
  const std::string want = std::string("\0\x01\0\0", 4) + std::string("\x07\0\0\0", 4) +
                           std::string("\x04\x03\x02\x01", 4) + std::string("\x03\0\0\0", 4) +
                           std::string("ab\0\0", 4) + std::string("\0\0\0\0\0\0\xf0\x3f", 8) +
                           std::string("\x02\0\0\0", 4) + std::string("\0\0\0\x40", 4);
  CHECK(w.bytes() == want);
}
