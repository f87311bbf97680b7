#include "qpath/io/csv/sim_log_csv.hpp"

#include <algorithm>

#include "qpath/rounding.hpp"
#include "qpath/source_location.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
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

// "00" to "99", for writing two digits at a time.
constexpr std::array<char, 200> kDigitPairs = [] {
  std::array<char, 200> pairs{};
  for (int i = 0; i < 100; ++i) {
    pairs[2 * i] = static_cast<char>('0' + i / 10);
    pairs[2 * i + 1] = static_cast<char>('0' + i % 10);
  }
  return pairs;
}();

// How many of the two digits of 0 <= n < 100 are trailing zeros ("00": 2, "50": 1, "05": 0).
constexpr std::array<std::uint8_t, 100> kTrailingZerosOfPair = [] {
  std::array<std::uint8_t, 100> zeros{};
  for (int i = 0; i < 100; ++i) zeros[i] = i == 0 ? 2 : i % 10 == 0 ? 1 : 0;
  return zeros;
}();

// Writes the two digits of 0 <= n < 100 at p.
void write_two_digits(char* p, std::int64_t n) {
  std::memcpy(p, &kDigitPairs[static_cast<std::size_t>(2 * n)], 2);
}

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
  std::int64_t n = round_half_away(v * kScale);
  if (n < 0) {
    *p++ = '-';
    n = -n;
  }
  const std::int64_t whole = n / 1000000;
  const std::int64_t frac = n % 1000000;
  if (whole < 10) {  // (most of a log's numbers: one or two digits before the point)
    *p++ = static_cast<char>('0' + whole);
  } else if (whole < 100) {
    write_two_digits(p, whole);
    p += 2;
  } else {
    p = std::to_chars(p, p + 20, whole).ptr;
  }
  if (frac == 0) return p;
  // All six decimals, then back over the trailing zeros (at most five, as frac != 0), without
  // a loop whose length the branch predictor would have to guess: they are counted from the
  // digit pairs by table, the last pair's, then, where it is "00", the middle one's, and so on
  // (the first pair is not "00", as frac != 0).
  //
  // The pairs come from one fixed-point number: frac * ceil(2^32 / 10^4) holds frac / 10^4 with
  // 32 bits after the point, too large by less than 6.3e-5 (frac < 10^6), which no floor below
  // can see: each pair is the integer part, then the fraction times 100 gives the next.
  constexpr std::uint64_t kLow32 = 0xFFFFFFFF;
  std::uint64_t fixed = static_cast<std::uint64_t>(frac) * 429497;  // ceil(2^32 / 10^4)
  const auto first = static_cast<std::int64_t>(fixed >> 32);
  fixed = (fixed & kLow32) * 100;
  const auto middle = static_cast<std::int64_t>(fixed >> 32);
  fixed = (fixed & kLow32) * 100;
  const auto last = static_cast<std::int64_t>(fixed >> 32);
  *p = '.';
  write_two_digits(p + 1, first);
  write_two_digits(p + 3, middle);
  write_two_digits(p + 5, last);
  const auto zeros_of = [](std::int64_t pair) {
    return static_cast<int>(kTrailingZerosOfPair[static_cast<std::size_t>(pair)]);
  };
  const int zeros =
      zeros_of(last) + (last == 0) * (zeros_of(middle) + (middle == 0) * zeros_of(first));
  return p + 7 - zeros;
}

void append_log_number(fmt::memory_buffer& out, double v) {
  char text[kLongestLogNumber];
  out.append(text, write_log_number(text, v));
}

double log_rounded(double v) {
  if (!std::isfinite(v) || std::abs(v) >= kMaxRounded) return v;
  return static_cast<double>(round_half_away(v * kScale)) / kScale;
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
