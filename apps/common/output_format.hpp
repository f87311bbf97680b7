#pragma once
// The --format / --encoding / --compression / --chunk-size flags every tool shares: CSV or MCAP
// output, chosen by flag or by the .mcap extension of -o, and the MCAP's message encoding.

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "flag_checks.hpp"

#include "qpath/io/mcap/mcap_writer.hpp"
#include "qpath/io/output_file.hpp"
#include "qpath/source_location.hpp"

namespace qpath::apps {

enum class Format { kCsv, kMcap };

//! Whether a tool may stream into out (write it while the data is still being computed): no
//! output, a regular file (renamed into place only on commit) or /dev/null. Not standard
//! output, a FIFO or another device, whose reader would get half the data if the tool failed
//! half-way.
inline bool streams_safely(const OutputFile* out) {
  return !out || out->atomic() || out->discards();
}

struct FormatOptions {
  std::string format = "auto";       //!< "auto" (by extension), "csv" or "mcap"
  std::string encoding = "cdr";      //!< MCAP message encoding: "cdr" or "json"
  std::string compression = "zstd";  //!< MCAP chunk compression: "zstd", "lz4" or "none"
  std::size_t chunk_size_bytes = McapOptions{}.chunk_size_bytes;
};

//! Adds the flags to a tool.
inline void add_format_options(CLI::App& app, FormatOptions& o) {
  app.add_option("--format", o.format,
                 "Output format: csv, mcap (Foxglove, PlotJuggler), or auto: mcap when -o ends "
                 "in .mcap, else csv")
      ->check(CLI::IsMember({"auto", "csv", "mcap"}))
      ->capture_default_str();
  app.add_option("--encoding", o.encoding,
                 "MCAP message encoding: cdr (ROS 2 CDR: compact, read by Foxglove, PlotJuggler "
                 "and ROS 2) or json (text, the CSV's numbers; read by anything)")
      ->check(CLI::IsMember({"cdr", "json"}))
      ->capture_default_str();
  app.add_option("--compression", o.compression, "MCAP chunk compression: zstd, lz4 or none")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}))
      ->capture_default_str();
  app.add_option("--chunk-size", o.chunk_size_bytes, "MCAP chunk size [bytes]")
      ->check(count_within(1, 4294967296ULL))
      ->capture_default_str();
}

//! Whether file's name ends in extension (".mcap"), in any case (".MCAP" too), after a name.
inline bool has_extension(const std::string& file, std::string_view extension) {
  if (file.size() <= extension.size()) return false;
  const std::string_view end = std::string_view(file).substr(file.size() - extension.size());
  return std::equal(end.begin(), end.end(), extension.begin(), [](char a, char b) {
    return std::tolower(static_cast<unsigned char>(a)) ==
           std::tolower(static_cast<unsigned char>(b));
  });
}

//! The format to write to `output` ("-" is stdout), the value of flag. Throws InputError for
//! MCAP to a terminal, whose binary bytes it would garble (as gzip refuses to).
inline Format resolve_format(const FormatOptions& o, const std::string& output,
                             const std::string& flag = "-o") {
  const Format format = o.format == "csv"                ? Format::kCsv
                        : o.format == "mcap"             ? Format::kMcap
                        : has_extension(output, ".mcap") ? Format::kMcap
                                                         : Format::kCsv;
  if (format == Format::kMcap && (output == "-" || is_standard_output(output)) &&
      ::isatty(STDOUT_FILENO)) {
    throw InputError(fmt::format(
        "MCAP is binary and standard output is a terminal; expected {} FILE.mcap or a pipe", flag));
  }
  return format;
}

//! The MCAP writer settings the flags ask for.
inline McapOptions mcap_options(const FormatOptions& o) {
  McapOptions options;
  options.compression = *parse_mcap_compression(o.compression);
  options.chunk_size_bytes = o.chunk_size_bytes;
  options.message_encoding = o.encoding == "json" ? MessageEncoding::json : MessageEncoding::cdr;
  return options;
}

}  // namespace qpath::apps
