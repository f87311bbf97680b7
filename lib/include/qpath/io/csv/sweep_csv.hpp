#pragma once
// A sweep as a table (pathsim --sweep -o): one header row, then one row per flight in the
// sweep's order. Numbers are written exactly (shortest text that reads back as the same double),
// so the same flight gives the same row alone, in any sweep and on any number of threads.
// Columns:
//
//   flight                     index of the flight in the whole sweep (from 0)
//   speed_mps, pch             commanded constant speed (empty for a schedule) and on/off
//   seed, vehicle, turbulence_mps, gust, wind_mps   the other swept values (only when swept)
//   vmax_mps                   the vehicle's design velocity on the path (pathcheck --vmax)
//   reached_end                1 when the flight reached the end (see SimSummary)
//   stopped                    why it stopped early (empty, "diverged ...", "time limit ...")
//   short_of_end               why it flew on but did not reach the end (empty, "flew the set
//                              duration ...", "... the vehicle ended 6.240 m from it ...")
//   max_cross_track_m, rms_cross_track_m, max_along_track_m, time_of_flight_s, duration_s,
//   distance_m, flown_m, mean_speed_mps, max_speed_mps, max_reference_speed_mps,
//   saturated_share, rate_limited_share, max_tilt_rate_radps, max_tilt_deg, final_distance_m,
//   final_speed_mps, plant_steps   the flight's summary
//
// A table that misses flights (an interrupted sweep) ends with the line
// "# incomplete: N of M flights ..."; pandas (comment='#') and gnuplot skip it. The shards' tables
// concatenated with their headers after the first dropped (share/cluster/merge-sweep) are the
// whole sweep's table, byte for byte.
//
// The envelope (flight_envelope) as a table, one row per point:
//   vehicle, pch, speed_mps, flights, reached, median_cross_track_m, p95_cross_track_m,
//   max_cross_track_m, vmax_mps

#include <istream>
#include <string>
#include <vector>

#include "qpath/io/output_file.hpp"
#include "qpath/sim/envelope.hpp"
#include "qpath/sim/sweep.hpp"

namespace qpath {

//! The header line (with its newline).
std::string sweep_csv_header(const sim::Sweep& sweep);

//! One flight's row (with its newline); vmax_mps of its vehicle.
std::string sweep_csv_row(const sim::Sweep& sweep, const sim::SweepFlight& flight,
                          const sim::SimSummary& summary, double vmax_mps);

//! The last line of a table that misses flights.
std::string sweep_csv_incomplete_note(std::size_t flown, std::size_t flights);

//! The last line of a shard's table (pathsim --shard), which merge-sweep checks: the shard, the
//! sweep's flights, the digest of the flags that define its flights (flags_digest, 16 hex
//! digits; omitted where empty) and the path, e.g. "# shard 2/5 of 240 flights (96 to 143);
//! flags 9c2a4f0e5b7d1386; path race_track, 21426 samples, 214.24777960769381 m". (A whole
//! sweep's table has none.)
std::string sweep_csv_shard_note(const sim::Shard& shard, std::size_t flights, const Path& path,
                                 const std::string& flags_digest = "");

//! Writes the shard's table: the header, the rows of the flights flown, and the note when some
//! were not. vmax_mps: one per vehicle.
void write_sweep_csv(const sim::Sweep& sweep, const sim::SweepResult& result,
                     const sim::SimConfig& base, const std::vector<double>& vmax_mps,
                     OutputFile& out);

//! The flights of a sweep table for the envelope; the tables of shards may follow each other
//! (a repeated header is skipped). name is for messages. Throws InputError for a table without
//! the columns the envelope needs, a malformed row, or an incomplete table.
std::vector<sim::EnvelopeFlight> read_sweep_table(std::istream& in, const std::string& name);

//! The envelope's flights of a sweep just flown (as read_sweep_table would read its table).
std::vector<sim::EnvelopeFlight> envelope_flights(const sim::Sweep& sweep,
                                                  const sim::SweepResult& result,
                                                  const sim::SimConfig& base,
                                                  const std::vector<double>& vmax_mps);

//! Writes the envelope table.
void write_envelope_csv(const std::vector<sim::EnvelopePoint>& points, OutputFile& out);

}  // namespace qpath
