#include "qpath/io/csv/sim_log_csv.hpp"

#include <algorithm>

#include "qpath/source_location.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <iterator>

namespace qpath {

namespace {

constexpr std::array<std::string_view, kSimLogColumnCount> kColumns = {"t_s",
                                                                       "lap",
                                                                       "l_m",
                                                                       "ldot_mps",
                                                                       "lddot_mps2",
                                                                       "ldddot_mps3",
                                                                       "p_h_mps3",
                                                                       "speed_cmd_mps",
                                                                       "x_ref_m",
                                                                       "y_ref_m",
                                                                       "z_ref_m",
                                                                       "vx_ref_mps",
                                                                       "vy_ref_mps",
                                                                       "vz_ref_mps",
                                                                       "ax_ref_mps2",
                                                                       "ay_ref_mps2",
                                                                       "az_ref_mps2",
                                                                       "x_m",
                                                                       "y_m",
                                                                       "z_m",
                                                                       "vx_mps",
                                                                       "vy_mps",
                                                                       "vz_mps",
                                                                       "ax_mps2",
                                                                       "ay_mps2",
                                                                       "az_mps2",
                                                                       "cross_track_m",
                                                                       "along_track_m",
                                                                       "l_closest_m",
                                                                       "delta_T_cmd",
                                                                       "delta_T",
                                                                       "delta_T_dot_cmd_1ps",
                                                                       "delta_T_dot_est_1ps",
                                                                       "saturated",
                                                                       "p_cmd_radps",
                                                                       "q_cmd_radps",
                                                                       "r_cmd_radps",
                                                                       "p_radps",
                                                                       "q_radps",
                                                                       "r_radps",
                                                                       "qw",
                                                                       "qx",
                                                                       "qy",
                                                                       "qz",
                                                                       "rpm",
                                                                       "wind_x_mps",
                                                                       "wind_y_mps",
                                                                       "wind_z_mps",
                                                                       "wind_est_x_mps",
                                                                       "wind_est_y_mps",
                                                                       "wind_est_z_mps"};
constexpr double kScale = 1e6;        // six decimals
constexpr double kMaxRounded = 9e12;  // |v| * kScale stays well inside int64

}  // namespace

const std::array<std::string_view, kSimLogColumnCount>& sim_log_columns() {
  return kColumns;
}

std::size_t sim_log_column(std::string_view name) {
  const auto it = std::find(kColumns.begin(), kColumns.end(), name);
  if (it == kColumns.end()) throw InputError(fmt::format("sim log: no column '{}'", name));
  return static_cast<std::size_t>(it - kColumns.begin());
}

SimLogRow sim_log_row(const sim::SimSample& s) {
  const sim::TrajectoryPoint& ref = s.reference;
  return {s.t_s,
          static_cast<double>(s.lap),
          s.l_m,
          s.l_dot_mps,
          s.l_ddot_mps2,
          s.l_dddot_mps3,
          s.p_h_mps3,
          s.speed_cmd_mps,
          ref.r_N.x(),
          ref.r_N.y(),
          ref.r_N.z(),
          ref.v_N.x(),
          ref.v_N.y(),
          ref.v_N.z(),
          ref.a_N.x(),
          ref.a_N.y(),
          ref.a_N.z(),
          s.r_N.x(),
          s.r_N.y(),
          s.r_N.z(),
          s.v_N.x(),
          s.v_N.y(),
          s.v_N.z(),
          s.a_N.x(),
          s.a_N.y(),
          s.a_N.z(),
          s.cross_track_m,
          s.along_track_m,
          s.l_closest_m,
          s.delta_T_cmd,
          s.delta_T,
          s.delta_T_dot_cmd_1ps,
          s.delta_T_dot_est_1ps,
          s.saturated ? 1.0 : 0.0,
          s.omega_cmd_B.x(),
          s.omega_cmd_B.y(),
          s.omega_cmd_B.z(),
          s.omega_B.x(),
          s.omega_B.y(),
          s.omega_B.z(),
          s.q_NB.w(),
          s.q_NB.x(),
          s.q_NB.y(),
          s.q_NB.z(),
          s.rpm,
          s.wind_N.x(),
          s.wind_N.y(),
          s.wind_N.z(),
          s.wind_estimate_N.x(),
          s.wind_estimate_N.y(),
          s.wind_estimate_N.z()};
}

// A number with (at most) six decimals, trailing zeros trimmed: micrometres, microseconds and
// 1e-6 of the other units, written by integer arithmetic (several times faster than the shortest
// round-trip form, and just as deterministic). Very large or non-finite values use "{}".
char* write_log_number(char* p, double v) {
  if (!std::isfinite(v) || std::abs(v) >= kMaxRounded) return fmt::format_to(p, "{}", v);
  std::int64_t n = std::llround(v * kScale);
  if (n < 0) {
    *p++ = '-';
    n = -n;
  }
  const std::int64_t whole = n / 1000000;
  std::int64_t frac = n % 1000000;
  p = std::to_chars(p, p + 20, whole).ptr;
  if (frac != 0) {
    char digits[6];
    for (int i = 5; i >= 0; --i) {
      digits[i] = static_cast<char>('0' + frac % 10);
      frac /= 10;
    }
    int last = 5;
    while (digits[last] == '0') --last;
    *p++ = '.';
    for (int i = 0; i <= last; ++i) *p++ = digits[i];
  }
  return p;
}

void append_log_number(fmt::memory_buffer& out, double v) {
  char text[kLongestLogNumber];
  out.append(text, write_log_number(text, v));
}

double log_rounded(double v) {
  if (!std::isfinite(v) || std::abs(v) >= kMaxRounded) return v;
  return static_cast<double>(std::llround(v * kScale)) / kScale;
}

std::string sim_log_csv_header() {
  std::string out;
  for (std::size_t i = 0; i < kColumns.size(); ++i) {
    if (i) out += ',';
    out += kColumns[i];
  }
  return out;
}

SimLogCsvWriter::SimLogCsvWriter(OutputFile& out) : out_(out) {
  buffer_.reserve(kOutputChunkBytes + 4096);
  fmt::format_to(std::back_inserter(buffer_), "{}\n", sim_log_csv_header());
}

void SimLogCsvWriter::write(const sim::SimSample& s) {
  const SimLogRow row = sim_log_row(s);
  // Written straight into room for the longest row (a copy per number was a tenth of a log).
  const std::size_t used = buffer_.size();
  buffer_.resize(used + row.size() * (kLongestLogNumber + 1) + 1);
  char* const begin = buffer_.data();
  char* p = write_log_number(begin + used, row[0]);
  for (std::size_t i = 1; i < row.size(); ++i) {
    *p++ = ',';
    p = write_log_number(p, row[i]);
  }
  *p++ = '\n';
  buffer_.resize(static_cast<std::size_t>(p - begin));
  if (buffer_.size() >= kOutputChunkBytes) {
    out_.write({buffer_.data(), buffer_.size()});
    buffer_.clear();
  }
}

void SimLogCsvWriter::finish() {
  out_.write({buffer_.data(), buffer_.size()});
  buffer_.clear();
}

}  // namespace qpath
