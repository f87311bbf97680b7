#pragma once
// CSVs of the feasibility module: per-sample requirements and margins (pathcheck -o), and speed
// profiles (pathcheck --profile, read back by --profile-in and by pathsim as a speed schedule).

#include <string>

#include <fmt/format.h>

#include "qpath/feasibility/feasibility.hpp"
#include "qpath/feasibility/speed_profile.hpp"
#include "qpath/io/output_file.hpp"

namespace qpath {

//! Header of the requirements CSV: l_m, command, speed_mps, accel_mps2, delta_T,
//! tilt_rate_radps, thrust_rate_1ps, margin_<limit> for each limit, worst_limit.
std::string requirements_csv_header();

//! Writes the header and one row per sample of a check (needs keep_samples).
void write_requirements_csv(const CheckReport& report, OutputFile& out);

//! write_requirements_csv one requirement at a time (a streamed check): the header on
//! construction, the rows as they come, the rest at finish(). The same bytes.
class RequirementsCsvWriter {
 public:
  explicit RequirementsCsvWriter(OutputFile& out);
  //! Adds one row, writing the buffer out whenever it passes 1 MiB.
  void write(const Requirement& r);
  //! Writes what the buffer still holds.
  void finish();

 private:
  OutputFile& out_;
  fmt::memory_buffer buffer_;
};

//! Header of a speed profile CSV: "l_m,speed_mps".
std::string speed_profile_csv_header();

//! Writes a speed profile, numbers in their shortest exact form.
void write_speed_profile_csv(const SpeedProfile& profile, OutputFile& out);

//! Reads a speed profile CSV (columns l_m and speed_mps found by name; others ignored; l_m
//! increasing, speeds finite and >= 0). Throws InputError with file:line:column.
SpeedProfile parse_speed_profile_csv(const std::string& csv_text, const std::string& file_name);

//! Reads and parses a speed profile CSV file ('-' = standard input).
SpeedProfile load_speed_profile(const std::string& path);

}  // namespace qpath
