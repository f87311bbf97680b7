#include "qpath/io/csv/trajectory_csv.hpp"

#include <cmath>
#include <iterator>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "qpath/rounding.hpp"

namespace qpath {

namespace {

constexpr std::array<const char*, kTrajectoryColumnCount> kColumns = {
    "t_s",       "l_m",
    "l_dot_mps", "x_m",
    "y_m",       "z_m",
    "vx_mps",    "vy_mps",
    "vz_mps",    "ax_mps2",
    "ay_mps2",   "az_mps2",
    "jx_mps3",   "jy_mps3",
    "jz_mps3",   "yaw_deg",
    "qw",        "qx",
    "qy",        "qz",
    "delta_T",   "delta_T_dot_1ps",
    "p_radps",   "q_radps",
    "r_radps"};

}  // namespace

const std::array<const char*, kTrajectoryColumnCount>& trajectory_columns() {
  return kColumns;
}

std::array<double, kTrajectoryColumnCount> trajectory_row(const TrajectorySample& s) {
  return {s.t_s,
          s.l_m,
          s.l_dot_mps,
          s.r_N.x(),
          s.r_N.y(),
          s.r_N.z(),
          s.v_N.x(),
          s.v_N.y(),
          s.v_N.z(),
          s.a_N.x(),
          s.a_N.y(),
          s.a_N.z(),
          s.j_N.x(),
          s.j_N.y(),
          s.j_N.z(),
          s.yaw_rad * 180.0 / M_PI,
          s.q_NB.w(),
          s.q_NB.x(),
          s.q_NB.y(),
          s.q_NB.z(),
          s.delta_T,
          s.delta_T_dot_1ps,
          s.omega_B_radps.x(),
          s.omega_B_radps.y(),
          s.omega_B_radps.z()};
}

std::string trajectory_csv_header() {
  return fmt::format("{}", fmt::join(kColumns, ","));
}

void write_trajectory_csv(const std::vector<TrajectorySample>& samples, OutputFile& out) {
  fmt::memory_buffer buffer;
  fmt::format_to(std::back_inserter(buffer), "{}\n", trajectory_csv_header());
  for (const TrajectorySample& s : samples) {
    const std::array<double, kTrajectoryColumnCount> row = trajectory_row(s);
    for (std::size_t c = 0; c < row.size(); ++c) {
      fmt::format_to(std::back_inserter(buffer), "{}{}", c ? "," : "", unsigned_zero(row[c]));
    }
    buffer.push_back('\n');
    if (buffer.size() > kOutputChunkBytes) {
      out.write({buffer.data(), buffer.size()});
      buffer.clear();
    }
  }
  out.write({buffer.data(), buffer.size()});
}

}  // namespace qpath
