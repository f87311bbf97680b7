#pragma once
// The pathsim log as CSV: one header row, then one row per logged sample. Numbers are written
// with at most six decimals (trailing zeros trimmed: micrometres, microseconds, 1e-6 of the other
// units), so equal runs give byte-identical files. Columns (units in names):
//
//   t_s                         time
//   lap                         lap of the reference (from 0)
//   l_m, ldot_mps, lddot_mps2, ldddot_mps3   reference progression on the path (l wrapped), eq 18
//   p_h_mps3                    hedging signal eq 18 takes at this step (eq 19, bounded)
//   speed_cmd_mps               path speed l_dot_des eq 18 takes (capped by --preview, zero
//                               and the glide while the reference stops at the end)
//   x_ref_m ... z_ref_m         reference position r(l)
//   vx_ref_mps ... vz_ref_mps   reference velocity (eq 3)
//   ax_ref_mps2 ... az_ref_mps2 reference acceleration (eq 5)
//   x_m ... z_m, vx_mps ... vz_mps, ax_mps2 ... az_mps2   actual position, velocity, acceleration
//   cross_track_m               distance to the nearest path point near the vehicle's progress
//                               (PathProjector: not another stretch the path passes close by)
//   along_track_m               l_ref - l_closest (wrapped on closed paths)
//   l_closest_m                 arclength of that nearest point
//   delta_T_cmd, delta_T        thrust commanded (dynamic extension) and produced (after the lag)
//   delta_T_dot_cmd_1ps         thrust rate from eq 14
//   delta_T_dot_est_1ps         thrust rate the thrust model delivers (PCH estimate)
//   saturated                   1 while the thrust model cut the requested rate
//   p_cmd_radps, q_cmd_radps, r_cmd_radps   body rates commanded (after the limits)
//   p_radps, q_radps, r_radps   body rates
//   qw, qx, qy, qz              attitude q_NB (Hamilton, scalar first)
//   rpm                         rpm_max sqrt(delta_T)
//   wind_x_mps ... wind_z_mps   air velocity in N
//   wind_est_x_mps ... wind_est_z_mps   the controller's estimate of it (zero without estimator)
// All vectors are in N (NED), body rates in B.

#include <array>
#include <cstddef>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "qpath/io/output_file.hpp"
#include "qpath/sim/simulator.hpp"

namespace qpath {

//! Number of columns of the log.
inline constexpr std::size_t kSimLogColumnCount = 51;

//! The values of one log row, in column order.
using SimLogRow = std::array<double, kSimLogColumnCount>;

//! The column names, in order (the CSV header; the field names of the MCAP topics).
const std::array<std::string_view, kSimLogColumnCount>& sim_log_columns();

//! The index of a column in sim_log_columns(); throws InputError for an unknown name.
std::size_t sim_log_column(std::string_view name);

//! The values of one sample in column order (lap and saturated as 0, 1, ...).
SimLogRow sim_log_row(const sim::SimSample& sample);

//! The most characters write_log_number writes (fmt's "{}" of a double: 24).
inline constexpr std::size_t kLongestLogNumber = 32;

//! Writes v as the log writes numbers at p, which has kLongestLogNumber chars of room: at most six
//! decimals, trailing zeros trimmed (integer arithmetic); very large or non-finite values in fmt's
//! "{}" form. Returns the end of what it wrote.
char* write_log_number(char* p, double v);

//! Appends v as write_log_number writes it.
void append_log_number(fmt::memory_buffer& out, double v);

//! The number the log's text of v stands for: v rounded to six decimals (v itself when very
//! large or not finite).
double log_rounded(double v);

//! The header row of the log (without the line end).
std::string sim_log_csv_header();

//! Writes the header on construction and one row per write(); buffered, flushed by finish().
class SimLogCsvWriter {
 public:
  explicit SimLogCsvWriter(OutputFile& out);
  //! Appends one row.
  void write(const sim::SimSample& sample);
  //! Writes what is buffered (call before committing the file).
  void finish();

 private:
  OutputFile& out_;
  fmt::memory_buffer buffer_;
};

}  // namespace qpath
