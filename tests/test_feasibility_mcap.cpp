// pathcheck's requirements as MCAP: the same numbers as the CSV, message by message, and a file
// the official reader (@mcap/core, under Node.js) accepts.
#include <catch2/catch.hpp>

#include <filesystem>
#include <sstream>

#include "cdr_test_reader.hpp"
#include "mcap_test_reader.hpp"
#include "path_test_support.hpp"
#include "qpath/io/csv/feasibility_csv.hpp"
#include "qpath/io/mcap/feasibility_mcap.hpp"
#include "qpath/io/mcap/path_mcap.hpp"
#include "tool_runner.hpp"

using namespace qpath;
namespace fs = std::filesystem;

namespace {

// A CSV row of the requirements as the JSON object the MCAP must carry (same number text).
std::string row_as_json(const std::string& header, const std::string& row) {
  std::vector<std::string> names, values;
  for (std::stringstream h(header); h.good();)
    names.emplace_back(), std::getline(h, names.back(), ',');
  for (std::stringstream r(row); r.good();)
    values.emplace_back(), std::getline(r, values.back(), ',');
  std::string json = "{";
  for (std::size_t i = 0; i < names.size(); ++i) {
    const bool text = names[i] == "worst_limit";
    json += (i ? ",\"" : "\"") + names[i] + "\":" + (text ? "\"" + values[i] + "\"" : values[i]);
  }
  return json + "}";
}

}  // namespace

TEST_CASE("write_requirements_mcap: every message carries its CSV row's numbers") {
  const fs::path dir =
      fs::temp_directory_path() / ("qpath_check_mcap_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const Path path = generate_path(load_script(test::source_path("paths/race_track.yaml")));
  const CheckReport report = check_constant_speed(path, Vehicle{}, 9.0);
  const std::string csv_file = (dir / "req.csv").string();
  const std::string mcap_file = (dir / "req_lz4.mcap").string();
  {
    OutputFile csv(csv_file);
    write_requirements_csv(report, csv);
    csv.commit();
    McapOptions options;
    options.compression = McapCompression::lz4;
    options.chunk_size_bytes = 64 * 1024;
    options.message_encoding = MessageEncoding::json;
    OutputFile mcap(mcap_file);
    write_requirements_mcap(path, report, mcap, options);
    mcap.commit();
  }
  std::stringstream csv(read_text_file(csv_file));
  std::string header, row;
  std::getline(csv, header);
  const test::McapFile file = test::read_mcap(read_text_file(mcap_file));  // checks CRCs, indexes
  std::uint16_t channel = 0;
  for (const auto& [id, c] : file.channels) {
    if (c.topic == "/check/requirements") channel = id;
  }
  REQUIRE(channel != 0);
  CHECK(file.schemas.at(file.channels.at(channel).schema_id).name == "qpath.Requirement");
  std::size_t count = 0;
  for (const test::McapMessage& m : file.messages) {
    if (m.channel_id != channel) continue;
    REQUIRE(std::getline(csv, row));
    REQUIRE(m.data == row_as_json(header, row));
    REQUIRE(m.log_time == path_log_time_ns(report.samples[count].l_m));
    ++count;
  }
  CHECK(count == path.samples.size());
  CHECK_FALSE(std::getline(csv, row));
  CHECK(file.chunks.size() > 2);

  // The official reader: indexed and streamed, CRCs, counts, time range, values.
  const std::string expect = fmt::format(
      R"({{"file":"req_lz4.mcap","compression":"lz4","library":"qpath 0.1","message_count":"{}",)"
      R"("start_ns":"0","end_ns":"{}","min_chunks":2,"channels":[)"
      R"({{"topic":"/check/requirements","schema":"qpath.Requirement","schema_encoding":"jsonschema","message_encoding":"json","count":"{}"}},)"
      R"({{"topic":"/path/scene","schema":"foxglove.SceneUpdate","schema_encoding":"jsonschema","message_encoding":"json","count":"1"}},)"
      R"({{"topic":"/tf","schema":"foxglove.FrameTransform","schema_encoding":"jsonschema","message_encoding":"json","count":"1"}}],)"
      R"("values":[{{"topic":"/check/requirements","index":50,"field":"delta_T","value":{}}},)"
      R"({{"topic":"/check/requirements","index":50,"field":"worst_limit","value":"thrust_max"}}]}})",
      path.samples.size() + 2, path_log_time_ns(path.length_m()), path.samples.size(),
      report.samples[50].delta_T);
  {
    OutputFile out((dir / "req_lz4.expect.json").string());
    out.write(expect);
    out.commit();
  }
  const test::ToolResult node =
      test::run_tool("node " + test::source_path("tests/mcap_check/check_mcap.mjs") + " " +
                     (dir / "req_lz4.expect.json").string());
  INFO(node.out << node.err);
  CHECK(node.exit_code == 0);
  fs::remove_all(dir);
}

TEST_CASE("write_requirements_mcap in CDR: every message decodes to its requirement", "[cdr]") {
  const Path path = generate_path(load_script(test::source_path("paths/race_track.yaml")));
  const CheckReport report = check_constant_speed(path, Vehicle{}, 9.0);
  const std::string file =
      (fs::temp_directory_path() / ("qpath_req_cdr_" + std::to_string(::getpid()) + ".mcap"))
          .string();
  {
    OutputFile out(file);
    write_requirements_mcap(path, report, out);  // CDR is the default
    out.commit();
  }
  const test::McapFile f = test::read_mcap(read_text_file(file));
  fs::remove(file);
  std::uint16_t channel = 0;
  for (const auto& [id, c] : f.channels) {
    CHECK(c.message_encoding == "cdr");
    if (c.topic == "/check/requirements") channel = id;
  }
  REQUIRE(channel != 0);
  const test::McapSchema& schema = f.schemas.at(f.channels.at(channel).schema_id);
  CHECK(schema.name == "qpath_msgs/msg/Requirement");
  CHECK(schema.data.find("float64 delta_t  # normalized thrust [-]\n") != std::string::npos);
  CHECK(schema.data.find("string worst_limit") != std::string::npos);
  std::size_t count = 0;
  for (const test::McapMessage& m : f.messages) {
    if (m.channel_id != channel) continue;
    const Requirement& want = report.samples.at(count++);
    test::CdrReader r(m.data);
    CHECK(r.f64() == want.l_m);
    CHECK(r.i32() == want.command);
    for (double v : {want.speed_mps, want.accel_mps2, want.delta_T, want.tilt_rate_radps,
                     want.thrust_rate_1ps}) {
      CHECK(r.f64() == v);
    }
    for (double margin : want.margins) CHECK(r.f64() == margin);
    CHECK(r.string() == limit_name(want.worst_limit()));
    CHECK(r.left() == 0);
  }
  CHECK(count == report.samples.size());
}

TEST_CASE("pathcheck -o FILE.mcap writes MCAP and the exit code still says feasible or not") {
  const fs::path out =
      fs::temp_directory_path() / ("qpath_check_" + std::to_string(::getpid()) + ".mcap");
  const std::string command =
      test::tool("pathcheck") + " " + test::source_path("paths/race_track.yaml") + " --vehicle " +
      test::source_path("share/vehicles/hummingbird.yaml") + " -o " + out.string() + " --speed ";
  CHECK(test::run_tool(command + "9").exit_code == 0);
  CHECK(read_text_file(out.string()).substr(0, 8) == "\x89MCAP0\r\n");
  CHECK(test::run_tool(command + "9.5").exit_code == 1);
  fs::remove(out);
}
