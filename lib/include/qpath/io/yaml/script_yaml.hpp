#pragma once
// Reading and writing path scripts as YAML (format: README, "Script format").

#include <cstddef>
#include <functional>
#include <string>

#include "qpath/path/script.hpp"

namespace qpath {

//! Parse a script from YAML text; file_name is used in messages. Throws InputError naming
//! file:line:column and what was expected for every malformed, unknown or out-of-range entry.
Script parse_script(const std::string& yaml_text, const std::string& file_name);

//! Read and parse a script file; "-" reads standard input.
Script load_script(const std::string& path);

//! The script as YAML that parse_script reads back to an identical Script (numbers are written
//! in their shortest exact form). Free values are written as the numbers they hold (a solved
//! script), or with with_free as `{free: [MIN, MAX], start: VALUE}` starting at that number.
std::string format_script(const Script& script, bool with_free = false);

//! One command as a YAML flow mapping, e.g. "turn: {angle_deg: 90, axis: [0, 0, 1]}"; with_free
//! as in format_script.
std::string format_command(const Command& command, bool with_free = false);

//! Parses one command given as YAML ("{straight: {length_m: 10}}"), checked like in a script.
Command parse_command_text(const std::string& yaml_text, const std::string& file_name);

//! Parses one gate given as YAML ("{position_m: [40, 0, -10], heading_deg: 90}"), checked like in
//! a script.
Gate parse_gate_text(const std::string& yaml_text, const std::string& file_name);

//! Parses an end pose given as YAML ("{position_m: [0, 0, 0], heading_deg: 90}"), checked like in
//! a script.
EndPose parse_end_text(const std::string& yaml_text, const std::string& file_name);

//! Applies a YAML mapping of default keys ("{radius_m: 15}") onto base, checked like in a script.
Defaults parse_defaults_text(const std::string& yaml_text, const std::string& file_name,
                             const Defaults& base);

//! Largest script, vehicle or speed-profile file read [bytes] (64 MiB).
inline constexpr std::size_t kMaxTextFileBytes = std::size_t{64} << 20;
//! Largest path CSV read [bytes] (4 GiB, about 30 million samples).
inline constexpr std::size_t kMaxPathCsvBytes = std::size_t{4} << 30;

//! The whole content of a file, or of standard input for "-". Throws InputError if it cannot be
//! read, is a folder or is larger than max_bytes (e.g. /dev/zero).
std::string read_text_file(const std::string& path, std::size_t max_bytes = kMaxTextFileBytes);

//! read_text_file whose limit is decided by what the file starts with: limit_for(head) is called
//! once on the first 64 KiB (or the whole text if shorter), e.g. a larger limit for a path CSV.
std::string read_text_file(const std::string& path,
                           const std::function<std::size_t(const std::string& head)>& limit_for);

//! Throws InputError when text read from name is an MCAP file where text was expected.
void reject_binary_input(const std::string& text, const std::string& name);

}  // namespace qpath
