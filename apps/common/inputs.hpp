#pragma once
// The input flags every tool shares, with one name and one meaning everywhere:
//   --vehicle FILE     the vehicle; optional, default the paper's vehicle (built in, the same as
//                      share/vehicles/hummingbird.yaml)
//   --margin M         relative margin every limit must keep; default 0 (the limits themselves)
//   --profile-in FILE  a speed profile to fly or check (CSV l_m,speed_mps)
// Every input file may be '-' (standard input); only one input of a run can be.

#include <algorithm>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "flag_checks.hpp"
#include "qpath/feasibility/feasibility.hpp"
#include "qpath/feasibility/speed_profile.hpp"
#include "qpath/flight/trajectory.hpp"
#include "qpath/io/output_file.hpp"
#include "qpath/io/yaml/vehicle_yaml.hpp"
#include "qpath/source_location.hpp"
#include "qpath/vehicle.hpp"

namespace qpath::apps {

//! An existing file, or '-' for standard input.
inline CLI::Validator input_file() {
  return CLI::Validator(
      [](std::string& name) -> std::string {
        return name == "-" ? std::string() : CLI::ExistingFile(name);
      },
      "FILE or -");
}

//! --vehicle FILE (optional; see vehicle_or_default).
inline CLI::Option* add_vehicle_option(CLI::App& app, std::string& file, const std::string& use) {
  return app
      .add_option("--vehicle", file,
                  "Vehicle file (YAML, share/vehicles/*.yaml; '-' = stdin): " + use +
                      ". Default: the paper's vehicle, built in (= hummingbird.yaml)")
      ->check(input_file());
}

//! --margin M, the same flag and default (0) in every tool.
inline CLI::Option* add_margin_option(CLI::App& app, double& margin, const std::string& use) {
  return app
      .add_option("--margin", margin,
                  "Relative margin every limit must keep, " + use +
                      " (0.1 = at most 90 % of each limit; default 0: the limits themselves)")
      ->transform(within(0.0, kMaxMargin))
      ->capture_default_str();
}

//! The vehicle of --vehicle, or the built-in paper's vehicle when the flag was not given.
inline Vehicle vehicle_or_default(const std::string& file) {
  return file.empty() ? Vehicle{} : load_vehicle(file);
}

//! How reports name the vehicle: its name, and "(built in)" when no file was given.
inline std::string vehicle_label(const std::string& file, const Vehicle& vehicle) {
  return file.empty() ? vehicle.name + " (built in)" : vehicle.name;
}

//! How reports name a --profile-in profile: its file, whether it is planned (a jerk-limited
//! plan's own motion) or flown v^2 linear between its points, its speeds and its time as flown
//! over the path (flight_time_s, as --trajectory flies it; "it stops before its end" where it
//! cannot).
inline std::string profile_label(const std::string& file, const SpeedProfile& profile,
                                 const Path& path) {
  if (profile.speed_mps.empty())
    return fmt::format("speed profile {}", file == "-" ? "<stdin>" : file);
  const auto [lo, hi] = std::minmax_element(profile.speed_mps.begin(), profile.speed_mps.end());
  std::string time;
  try {
    time = fmt::format("{:.3f} s as flown", flight_time_s(profile, path));
  } catch (const InputError&) {
    time = "it stops before its end";
  }
  return fmt::format(
      "speed profile {} ({}, {:.3f} to {:.3f} m/s, {})", file == "-" ? "<stdin>" : file,
      profile.planned() ? "planned" : "v^2 linear between its points", *lo, *hi, time);
}

//! Refuses a run in which more than one of files (flag, file name) is '-': standard input for
//! inputs, standard output for outputs (stream names the stream for the message). Every name of
//! the stream counts: for standard output '-', /dev/stdout, /dev/fd/1, the file stdout is
//! redirected to (is_standard_output), as two outputs there would write two tables into one
//! stream; for standard input '-', /dev/stdin, /dev/fd/0, the pipe stdin is (is_standard_input),
//! which the second reader would find drained.
inline void check_one_dash(const std::vector<std::pair<std::string, std::string>>& files,
                           const std::string& stream) {
  const bool output = stream == "standard output";
  const auto is_stream = [&](const std::string& file) {
    return file == "-" || (output ? is_standard_output(file) : is_standard_input(file));
  };
  const std::pair<std::string, std::string>* first = nullptr;
  for (const auto& named : files) {
    if (!is_stream(named.second)) continue;
    if (first) {
      const auto& [flag, file] = named;
      if (first->second == "-" && file == "-") {
        throw InputError(fmt::format("{} and {} are both {} ('-'); only one can be", first->first,
                                     flag, stream));
      }
      throw InputError(fmt::format("{} ({}) and {} ({}) are both {}; only one can be", first->first,
                                   first->second, flag, file, stream));
    }
    first = &named;
  }
}

}  // namespace qpath::apps
