#pragma once
// The path as CSV: one header row, then one row per sample (columns: README, "Path CSV").

#include <string>

#include "qpath/io/output_file.hpp"
#include "qpath/path.hpp"

namespace qpath {

//! The header row of a path CSV (without the line end).
std::string path_csv_header();

//! Writes the header and every sample, numbers in their shortest exact form.
void write_path_csv(const Path& path, OutputFile& out);

//! Reads a path CSV written by write_path_csv (columns matched by name). The path counts as
//! closed when its end pose equals its start pose (within 1e-6 m per km and 1e-6 rad).
//! Throws InputError with file:line:column for malformed input.
Path parse_path_csv(const std::string& csv_text, const std::string& file_name);

}  // namespace qpath
