#pragma once
// pathsim --sweep: many flights of one path in parallel, a table of their summaries, the flight
// envelope and its plot; pathsim --envelope-of: the envelope of a (merged) sweep table.

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "../common/output_format.hpp"
#include "qpath/path/path.hpp"
#include "qpath/sim/simulator.hpp"
#include "qpath/sim/speed_preview.hpp"

namespace qpath::apps {

//! The sweep's flags.
struct SweepRequest {
  std::vector<std::string> axes;  //!< --sweep NAME=VALUES, in order
  unsigned jobs = 0;              //!< --jobs (0: every core)
  std::string shard;              //!< --shard I/N ("" = the whole sweep)
  std::string log_dir;            //!< --log-dir: one log per flight there
  std::string envelope;           //!< --envelope: the envelope table's file
  std::string envelope_of;        //!< --envelope-of: a sweep table to take the envelope of
  std::string plot_dir;           //!< --plot: the envelope's plot into this folder
  std::string output;             //!< -o: the sweep table ("" = standard output)
  bool quiet = false;
  std::optional<sim::PreviewConfig> preview;  //!< --preview: each flight's, as alone
  std::string flags_digest;  //!< sweep_flags_digest of the run, for a shard's last line
};

//! A digest (16 hex digits, FNV-1a 64) of the flags that define a sweep's flights, each as given
//! or as its default's text where not given: every flag except those that only say where or how its
//! results go (-o, --log-dir, logs' formats, --envelope, --plot, -q), --jobs and --shard; in the
//! order the tool declares them (the command line's order of other flags does not count, that of
//! --sweep and --gust does). The shards of one sweep carry the same digest; merge-sweep refuses a
//! shard with another.
std::string sweep_flags_digest(const CLI::App& app);

//! Whether the request has an axis called name ("speed", "turbulence", ...).
inline bool sweeps(const SweepRequest& request, const std::string& name) {
  return std::any_of(request.axes.begin(), request.axes.end(),
                     [&name](const std::string& a) { return a.rfind(name + "=", 0) == 0; });
}

//! Flies the sweep of path with base's settings (vehicle, read from vehicle_file, unless the
//! sweep has a vehicle axis); returns the exit code: 0 every flight flown, 130 interrupted (the
//! finished flights' rows written, marked incomplete). Throws InputError for bad flags and inputs.
int run_sweep_command(const SweepRequest& request, const Path& path, const std::string& path_file,
                      const std::string& vehicle_file, const Vehicle& vehicle,
                      const sim::SimConfig& base, const FormatOptions& format);

//! The envelope (--envelope, --plot) of the sweep table request.envelope_of; returns 0.
int run_envelope_of(const SweepRequest& request);

}  // namespace qpath::apps
