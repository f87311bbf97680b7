#include "qpath/io/csv/path_csv.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <iterator>
#include <string>
#include <string_view>

#include <fmt/compile.h>
#include <fmt/format.h>

#include "qpath/rounding.hpp"

namespace qpath {

namespace {

constexpr std::array<const char*, kPathColumnCount> kColumns = {
    "l_m", "x_m",    "y_m",    "z_m",      "qw",       "qx",        "qy",        "qz",
    "tx",  "ty",     "tz",     "n1x",      "n1y",      "n1z",       "n2x",       "n2y",
    "n2z", "k1_1pm", "k2_1pm", "dk1_1pm2", "dk2_1pm2", "ddk1_1pm3", "ddk2_1pm3", "command"};

}  // namespace

const std::array<const char*, kPathColumnCount>& path_columns() {
  return kColumns;
}

std::array<double, kPathColumnCount> path_row(const PathSample& s) {
  const Eigen::Vector3d T = s.T(), N1 = s.N1(), N2 = s.N2();
  return {s.l_m,      s.r_N.x(),  s.r_N.y(), s.r_N.z(), s.q_NF.w(), s.q_NF.x(),
          s.q_NF.y(), s.q_NF.z(), T.x(),     T.y(),     T.z(),      N1.x(),
          N1.y(),     N1.z(),     N2.x(),    N2.y(),    N2.z(),     s.k1,
          s.k2,       s.dk1,      s.dk2,     s.ddk1,    s.ddk2,     static_cast<double>(s.command)};
}

std::string path_csv_header() {
  return fmt::format("{}", fmt::join(kColumns, ","));
}

void write_path_csv(const Path& path, OutputFile& out) {
  PathCsvWriter writer(out);
  writer.write(path.samples);
  writer.finish();
}

namespace {
// Rows are formatted straight into a buffer (fmt's compiled "{}": the shortest text that reads
// back as the same double, as fmt::join writes it), and the buffer goes out when nearly full.
constexpr std::size_t kCsvBuffer = kOutputChunkBytes, kLongestRow = kPathColumnCount * 32;
}  // namespace

PathCsvWriter::PathCsvWriter(OutputFile& out) : out_(out), buffer_(kCsvBuffer, '\0') {
  out_.write(path_csv_header() + "\n");
}

void PathCsvWriter::write(std::span<const PathSample> samples) {
  char* const begin = buffer_.data();
  char* p = begin + used_;
  for (const PathSample& s : samples) {
    const std::array<double, kPathColumnCount> row = path_row(s);
    for (std::size_t c = 0; c + 1 < kPathColumnCount; ++c) {
      p = fmt::format_to(p, FMT_COMPILE("{}"), unsigned_zero(row[c]));
      *p++ = ',';
    }
    // The command last, as the integer it is (the same text as the double's).
    p = fmt::format_to(p, FMT_COMPILE("{}"), s.command);
    *p++ = '\n';
    if (static_cast<std::size_t>(p - begin) > kCsvBuffer - kLongestRow) {
      out_.write({begin, static_cast<std::size_t>(p - begin)});
      p = begin;
    }
  }
  used_ = static_cast<std::size_t>(p - begin);
}

void PathCsvWriter::finish() {
  out_.write({buffer_.data(), used_});
  used_ = 0;
}

namespace {

// Splits text into lines and fields, remembering where each field starts for messages.
class CsvCursor {
 public:
  CsvCursor(const std::string& text, const std::string& file) : text_(text), file_(file) {}

  bool next_line() {
    if (pos_ >= text_.size()) return false;
    const std::size_t end = text_.find('\n', pos_);
    line_ = std::string_view(text_).substr(
        pos_, end == std::string::npos ? std::string::npos : end - pos_);
    if (!line_.empty() && line_.back() == '\r') line_.remove_suffix(1);
    pos_ = end == std::string::npos ? text_.size() : end + 1;
    ++line_number_;
    return true;
  }
  std::string_view line() const { return line_; }
  int line_number() const { return line_number_; }

  std::vector<std::string_view> fields() const {
    std::vector<std::string_view> out;
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = line_.find(',', start);
      out.push_back(line_.substr(start, comma == std::string_view::npos ? comma : comma - start));
      if (comma == std::string_view::npos) return out;
      start = comma + 1;
    }
  }
  SourceLocation at(std::string_view field) const {
    return {file_, line_number_, static_cast<int>(field.data() - line_.data()) + 1};
  }

 private:
  const std::string& text_;
  std::string file_;
  std::size_t pos_ = 0;
  std::string_view line_;
  int line_number_ = 0;
};

double parse_number(const CsvCursor& csv, std::string_view field, const char* column) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (error != std::errc() || end != field.data() + field.size() || !std::isfinite(value)) {
    throw InputError(csv.at(field),
                     fmt::format("expected a finite number in column {}, got '{}'", column, field));
  }
  return value;
}

}  // namespace

Path parse_path_csv(const std::string& csv_text, const std::string& file_name) {
  CsvCursor csv(csv_text, file_name);
  if (!csv.next_line()) throw InputError({file_name, 1, 1}, "empty file; expected a path CSV");
  const std::vector<std::string_view> header = csv.fields();
  std::array<int, kColumns.size()> index;
  for (std::size_t c = 0; c < kColumns.size(); ++c) {
    index[c] = -1;
    for (std::size_t h = 0; h < header.size(); ++h) {
      if (header[h] != kColumns[c]) continue;
      if (index[c] >= 0) {
        throw InputError(
            {file_name, 1, 1},
            fmt::format("column '{}' appears twice; expected each column once", kColumns[c]));
      }
      index[c] = static_cast<int>(h);
    }
    // T, N1 and N2 are derived from q; every other column is needed.
    const bool derived = c >= 8 && c <= 16;
    if (index[c] < 0 && !derived) {
      throw InputError({file_name, 1, 1},
                       fmt::format("missing column '{}'; expected a path CSV from pathc with "
                                   "header: {}",
                                   kColumns[c], path_csv_header()));
    }
  }

  Path path;
  path.name = file_name;
  while (csv.next_line()) {
    if (csv.line().empty()) continue;
    const std::vector<std::string_view> fields = csv.fields();
    if (fields.size() != header.size()) {
      throw InputError({file_name, csv.line_number(), 1},
                       fmt::format("expected {} fields, got {}", header.size(), fields.size()));
    }
    std::array<double, kColumns.size()> v{};
    for (std::size_t c = 0; c < kColumns.size(); ++c) {
      if (index[c] >= 0) v[c] = parse_number(csv, fields[index[c]], kColumns[c]);
    }
    PathSample s;
    s.l_m = v[0];
    s.r_N = {v[1], v[2], v[3]};
    s.q_NF = Eigen::Quaterniond(v[4], v[5], v[6], v[7]);
    if (std::abs(s.q_NF.norm() - 1.0) > 1e-9) {
      throw InputError(csv.at(fields[index[4]]), "expected a unit quaternion in qw, qx, qy, qz");
    }
    s.k1 = v[17], s.k2 = v[18], s.dk1 = v[19], s.dk2 = v[20], s.ddk1 = v[21], s.ddk2 = v[22];
    // Curvature and its derivatives within what a script can make (kmax <= 1e3 1/m, omega_n
    // <= 1e3 1/m, so k' <= 1e6, k'' <= 1e9): beyond, the checks' numbers overflow.
    for (std::size_t c = 17; c <= 22; ++c) {
      const double bound = c <= 18 ? 1e3 : c <= 20 ? 1e7 : 1e11;
      if (index[c] >= 0 && std::abs(v[c]) > bound) {
        throw InputError(csv.at(fields[index[c]]),
                         fmt::format("expected |{}| <= {:g}, got {:g}", kColumns[c], bound, v[c]));
      }
    }
    // Command indices count up from 0 (a command shorter than a step may have no sample).
    const int previous_command = path.samples.empty() ? 0 : path.samples.back().command;
    if (!(v[23] >= previous_command && v[23] <= previous_command + 1e6) ||
        v[23] != std::floor(v[23])) {
      throw InputError(csv.at(fields[index[23]]),
                       fmt::format("expected a command index counting up from 0 (at least {})",
                                   previous_command));
    }
    s.command = static_cast<int>(v[23]);
    if (path.samples.empty() && std::abs(s.l_m) > 1e-9) {
      throw InputError(csv.at(fields[index[0]]), "expected the first sample at l_m = 0");
    }
    if (!path.samples.empty()) {
      const PathSample& before = path.samples.back();
      const double dl = s.l_m - before.l_m;
      if (!(dl > 0.0)) {
        throw InputError(csv.at(fields[index[0]]), "expected l_m to increase from row to row");
      }
      // Arclength parameterized: the chord between samples is at most the arc between them. It
      // may be far shorter (a loop sampled coarsely comes back near where it started).
      const double chord = (s.r_N - before.r_N).norm();
      if (chord > dl * (1.0 + 1e-6) + 1e-9) {
        // (A chord beyond the doubles, between positions near 1e308, is named by its ends.)
        const std::string jump =
            std::isfinite(chord)
                ? fmt::format("by {:.6g} m", chord)
                : fmt::format("from ({:.6g}, {:.6g}, {:.6g}) m to ({:.6g}, {:.6g}, {:.6g}) m",
                              before.r_N.x(), before.r_N.y(), before.r_N.z(), s.r_N.x(), s.r_N.y(),
                              s.r_N.z());
        throw InputError(csv.at(fields[index[1]]),
                         fmt::format("position jumps {} over {:.6g} m of arclength; "
                                     "expected a continuous path sampled by arclength",
                                     jump, dl));
      }
    }
    path.samples.push_back(s);
  }
  if (path.samples.size() < 2) {
    throw InputError({file_name, csv.line_number(), 1}, "expected at least two samples");
  }
  path.step_m = path.samples[1].l_m - path.samples[0].l_m;
  for (std::size_t i = 1; i + 1 < path.samples.size(); ++i) {
    const double expected = path.samples[0].l_m + static_cast<double>(i) * path.step_m;
    if (std::abs(path.samples[i].l_m - expected) > 1e-6 * path.step_m) {
      throw InputError({file_name, static_cast<int>(i) + 2, 1},
                       fmt::format("expected uniformly spaced samples (step {} m)", path.step_m));
    }
  }
  // Rebuild the command spans from the command column (kinds and lines are not in the CSV).
  for (const PathSample& s : path.samples) {
    while (static_cast<int>(path.commands.size()) <= s.command) {
      path.commands.push_back({"", s.l_m, s.l_m, 0.0, 0.0, {}});
    }
    CommandSpan& span = path.commands[s.command];
    span.l_end_m = s.l_m;
    span.kmax_1pm = std::max(span.kmax_1pm, s.curvature());
  }
  // Closed: the ends meet (to 1e-6 m per km, or what the integrator's error at a coarse step
  // allows).
  path.closed = ends_meet(path);
  return path;
}

}  // namespace qpath
