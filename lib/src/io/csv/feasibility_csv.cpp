#include "qpath/io/csv/feasibility_csv.hpp"

#include <charconv>
#include <cmath>
#include <iterator>
#include <string_view>
#include <tuple>
#include <vector>

#include <fmt/format.h>

#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/rounding.hpp"

namespace qpath {

std::string requirements_csv_header() {
  std::string header = "l_m,command,speed_mps,accel_mps2,delta_T,tilt_rate_radps,thrust_rate_1ps";
  for (const Limit limit : kAllLimits) header += ",margin_" + limit_name(limit);
  return header + ",worst_limit";
}

void write_requirements_csv(const CheckReport& report, OutputFile& out) {
  RequirementsCsvWriter writer(out);
  for (const Requirement& r : report.samples) writer.write(r);
  writer.finish();
}

RequirementsCsvWriter::RequirementsCsvWriter(OutputFile& out) : out_(out) {
  fmt::format_to(std::back_inserter(buffer_), "{}\n", requirements_csv_header());
}

void RequirementsCsvWriter::write(const Requirement& r) {
  fmt::format_to(std::back_inserter(buffer_), "{},{},{},{},{},{},{}", unsigned_zero(r.l_m),
                 r.command, unsigned_zero(r.speed_mps), unsigned_zero(r.accel_mps2),
                 unsigned_zero(r.delta_T), unsigned_zero(r.tilt_rate_radps),
                 unsigned_zero(r.thrust_rate_1ps));
  for (const double m : r.margins) {
    fmt::format_to(std::back_inserter(buffer_), ",{}", unsigned_zero(m));
  }
  fmt::format_to(std::back_inserter(buffer_), ",{}\n", limit_name(r.worst_limit()));
  if (buffer_.size() > kOutputChunkBytes) {
    out_.write({buffer_.data(), buffer_.size()});
    buffer_.clear();
  }
}

void RequirementsCsvWriter::finish() {
  out_.write({buffer_.data(), buffer_.size()});
  buffer_.clear();
}

std::string speed_profile_csv_header() {
  return "l_m,speed_mps";
}

void write_speed_profile_csv(const SpeedProfile& profile, OutputFile& out) {
  fmt::memory_buffer buffer;
  const bool planned = profile.planned();
  fmt::format_to(std::back_inserter(buffer), "{}{}\n", speed_profile_csv_header(),
                 planned ? ",accel_mps2,jerk_mps3" : "");
  for (std::size_t i = 0; i < profile.l_m.size(); ++i) {
    fmt::format_to(std::back_inserter(buffer), "{},{}", unsigned_zero(profile.l_m[i]),
                   unsigned_zero(profile.speed_mps[i]));
    if (planned) {
      fmt::format_to(std::back_inserter(buffer), ",{},{}", unsigned_zero(profile.accel_mps2[i]),
                     unsigned_zero(profile.jerk_mps3[i]));
    }
    buffer.push_back('\n');
  }
  out.write({buffer.data(), buffer.size()});
}

namespace {

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

}  // namespace

SpeedProfile parse_speed_profile_csv(const std::string& text, const std::string& file) {
  SpeedProfile profile;
  std::size_t pos = 0;
  int line_number = 0;
  int l_column = -1, v_column = -1, a_column = -1, j_column = -1;
  std::size_t columns = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    std::string_view line = std::string_view(text).substr(
        pos, end == std::string::npos ? std::string::npos : end - pos);
    pos = end == std::string::npos ? text.size() : end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    const std::vector<std::string_view> fields = split(line);
    const auto column_of = [&](std::string_view f) {
      return static_cast<int>(f.data() - line.data()) + 1;
    };
    if (l_column < 0 && v_column < 0 && columns == 0) {
      columns = fields.size();
      for (std::size_t c = 0; c < fields.size(); ++c) {
        if (fields[c] == "l_m") l_column = static_cast<int>(c);
        if (fields[c] == "speed_mps") v_column = static_cast<int>(c);
        if (fields[c] == "accel_mps2") a_column = static_cast<int>(c);
        if (fields[c] == "jerk_mps3") j_column = static_cast<int>(c);
      }
      if (l_column < 0 || v_column < 0 || (a_column < 0) != (j_column < 0)) {
        throw InputError(
            {file, line_number, 1},
            fmt::format("expected a speed profile CSV with header {} (and, planned, both of "
                        "accel_mps2,jerk_mps3)",
                        speed_profile_csv_header()));
      }
      continue;
    }
    if (fields.size() != columns) {
      throw InputError({file, line_number, 1},
                       fmt::format("expected {} fields, got {}", columns, fields.size()));
    }
    double values[4] = {0.0, 0.0, 0.0, 0.0};
    const int which[4] = {l_column, v_column, a_column, j_column};
    const char* names[4] = {"l_m", "speed_mps", "accel_mps2", "jerk_mps3"};
    for (int k = 0; k < 4; ++k) {
      if (which[k] < 0) continue;
      const std::string_view f = fields[which[k]];
      const auto [ptr, error] = std::from_chars(f.data(), f.data() + f.size(), values[k]);
      if (error != std::errc() || ptr != f.data() + f.size() || !std::isfinite(values[k])) {
        throw InputError(
            {file, line_number, column_of(f)},
            fmt::format("expected a finite number in column {}, got '{}'", names[k], f));
      }
    }
    if (values[1] < 0.0 || values[1] > kMaxSpeedMps) {
      throw InputError(
          {file, line_number, column_of(fields[v_column])},
          fmt::format("expected speed_mps in [0, {:g}], got {}", kMaxSpeedMps, values[1]));
    }
    // A plan's acceleration and jerk within the ranges pathcheck plans them in, to rounding (a
    // jerk of 1e308 gave a trajectory of nan and a lap "flown" in no time).
    for (const auto& [k, most, unit] :
         {std::tuple{2, kMaxProfileAccelMps2, "m/s^2"}, std::tuple{3, kMaxJerkMps3, "m/s^3"}}) {
      if (which[k] >= 0 && !(std::abs(values[k]) <= most * (1.0 + 1e-9))) {
        throw InputError({file, line_number, column_of(fields[which[k]])},
                         fmt::format("expected {} in [-{:g}, {:g}] {}, got {}", names[k], most,
                                     most, unit, values[k]));
      }
    }
    if (!profile.l_m.empty() && !(values[0] > profile.l_m.back())) {
      throw InputError({file, line_number, column_of(fields[l_column])},
                       "expected l_m to increase from row to row");
    }
    profile.l_m.push_back(values[0]);
    profile.speed_mps.push_back(values[1]);
    if (a_column >= 0) {
      profile.accel_mps2.push_back(values[2]);
      profile.jerk_mps3.push_back(values[3]);
    }
  }
  if (l_column < 0) throw InputError({file, 1, 1}, "empty file; expected a speed profile CSV");
  if (profile.l_m.empty()) throw InputError({file, line_number, 1}, "expected at least one row");
  return profile;
}

SpeedProfile load_speed_profile(const std::string& path) {
  const std::string name = path == "-" ? "<stdin>" : path;
  const std::string text = read_text_file(path);
  reject_binary_input(text, name);
  return parse_speed_profile_csv(text, name);
}

}  // namespace qpath
