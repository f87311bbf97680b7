#pragma once
// Checks for numeric flags. CLI11's Range and PositiveNumber let NaN through (every comparison
// with NaN is false) and print their bounds with all digits; these do neither.

#include <cmath>
#include <string>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

namespace qpath::apps {

//! A finite number within [lo, hi] (unit for the message, e.g. "m/s"). Give it to ->transform,
//! not ->check (which works on a copy): then a zero of either sign is also stored as "0", and no
//! report says "-0".
inline CLI::Validator within(double lo, double hi, const std::string& unit = "") {
  const std::string range =
      fmt::format("[{:g}, {:g}]{}", lo, hi, unit.empty() ? std::string() : " " + unit);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        std::size_t used = 0;
        double value = 0.0;
        try {
          value = std::stod(text, &used);
        } catch (const std::exception&) {
          return fmt::format("expected a number in {}, got '{}'", range, text);
        }
        // (std::stod also reads hexadecimal, "0x10": not a number anyone means here.)
        const bool decimal = text.find_first_not_of("0123456789+-.eE") == std::string::npos;
        if (!decimal || used != text.size() || !std::isfinite(value) || value < lo || value > hi) {
          return fmt::format("expected a number in {}, got '{}'", range, text);
        }
        if (value == 0.0) text = "0";  // (through ->transform: "-0" is stored as 0)
        return "";
      },
      "NUMBER in " + range);
}

//! A whole number within [lo, hi], written in decimal digits only: CLI11 alone also takes hex
//! ("0x10"), an empty string (as 0) and, for unsigned types, wraps negative numbers.
inline CLI::Validator count_within(unsigned long long lo, unsigned long long hi) {
  const std::string range = fmt::format("[{}, {}]", lo, hi);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        const bool digits = !text.empty() && text.size() <= 19 &&
                            text.find_first_not_of("0123456789") == std::string::npos;
        if (!digits || std::stoull(text) < lo || std::stoull(text) > hi) {
          return fmt::format("expected a whole number in {}, got '{}'", range, text);
        }
        return "";
      },
      "INTEGER in " + range);
}

//! A file or folder name that is not empty ('' would otherwise mean "not given").
inline CLI::Validator non_empty_name() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        return text.empty() ? std::string("expected a file name, got ''") : std::string();
      },
      "");
}

}  // namespace qpath::apps
