#pragma once
// The path as CSV: one header row, then one row per sample (columns: README, "Path CSV").

#include <array>
#include <span>
#include <string>

#include "qpath/io/output_file.hpp"
#include "qpath/path/path.hpp"

namespace qpath {

//! Number of columns of a path CSV.
inline constexpr std::size_t kPathColumnCount = 24;

//! The column names in order: l_m, x_m, y_m, z_m, qw..qz, tx..tz, n1x..n1z, n2x..n2z, k1_1pm,
//! k2_1pm, dk1_1pm2, dk2_1pm2, ddk1_1pm3, ddk2_1pm3, command (README, "Path CSV").
const std::array<const char*, kPathColumnCount>& path_columns();

//! One sample's values in column order (T, N1, N2 from q; the command index as a number). Every
//! output format writes these values.
std::array<double, kPathColumnCount> path_row(const PathSample& sample);

//! The header row of a path CSV (without the line end).
std::string path_csv_header();

//! Writes the header and every sample, numbers in their shortest exact form.
void write_path_csv(const Path& path, OutputFile& out);

//! write_path_csv for samples that come in chunks (a streamed path): the header on
//! construction, rows as they come, the rest of the buffer at finish(). The same bytes.
class PathCsvWriter {
 public:
  explicit PathCsvWriter(OutputFile& out);
  //! Formats the samples' rows, writing the buffer out whenever it is nearly full.
  void write(std::span<const PathSample> samples);
  //! Writes what the buffer still holds.
  void finish();

 private:
  OutputFile& out_;
  std::string buffer_;
  std::size_t used_ = 0;
};

//! Reads a path CSV written by write_path_csv (columns matched by name). The path counts as
//! closed when its end pose equals its start pose (within 1e-6 m per km and 1e-6 rad).
//! Throws InputError with file:line:column for malformed input.
Path parse_path_csv(const std::string& csv_text, const std::string& file_name);

}  // namespace qpath
