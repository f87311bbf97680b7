#include "qpath/io/csv/sweep_csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "qpath/rounding.hpp"
#include "qpath/source_location.hpp"

namespace qpath {

namespace {

using sim::SweepKind;

// The summary's columns, after the swept values and vmax_mps.
constexpr const char* kSummaryColumns =
    "reached_end,stopped,short_of_end,max_cross_track_m,rms_cross_track_m,max_along_track_m,"
    "time_of_flight_s,duration_s,distance_m,flown_m,mean_speed_mps,max_speed_mps,"
    "max_reference_speed_mps,saturated_share,rate_limited_share,max_tilt_rate_radps,max_tilt_deg,"
    "final_distance_m,final_speed_mps,plant_steps";

// A field as CSV: quoted when it holds a comma, a quote or a line break.
std::string field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

// The axes other than speed and pch, which always have columns.
bool own_column(SweepKind kind) {
  return kind != SweepKind::speed && kind != SweepKind::pch;
}

// The fields of a CSV line (quotes as field() writes them) and the column each starts at (from
// 1); false for a malformed line.
bool split_fields(const std::string& line, std::vector<std::string>& fields,
                  std::vector<int>& starts) {
  fields.clear();
  starts.assign(1, 1);
  std::string current;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        current += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        current += c;
      }
    } else if (c == '"' && current.empty()) {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(current);
      current.clear();
      starts.push_back(static_cast<int>(i) + 2);
    } else {
      current += c;
    }
  }
  fields.push_back(current);
  return !quoted;
}

// The constant speed of a config, or nothing for a schedule.
std::string speed_text(const sim::SimConfig& config) {
  if (const auto* c = std::get_if<sim::ConstantSpeed>(&config.speed)) {
    return fmt::format("{}", unsigned_zero(c->speed_mps));
  }
  return "";
}

}  // namespace

std::string sweep_csv_header(const sim::Sweep& sweep) {
  std::string header = "flight,speed_mps,pch";
  for (const sim::SweepAxis& axis : sweep.axes()) {
    if (!own_column(axis.kind)) continue;
    header += ',';
    header += axis.column();
  }
  return header + ",vmax_mps," + kSummaryColumns + "\n";
}

std::string sweep_csv_row(const sim::Sweep& sweep, const sim::SweepFlight& flight,
                          const sim::SimSummary& s, double vmax_mps) {
  const std::vector<std::size_t> values = sweep.values_of(flight.index);
  std::string row = fmt::format("{},{},{}", flight.index, speed_text(flight.config),
                                flight.config.pch ? "on" : "off");
  for (std::size_t i = 0; i < sweep.axes().size(); ++i) {
    const sim::SweepAxis& axis = sweep.axes()[i];
    if (!own_column(axis.kind)) continue;
    row += ',';
    row += field(axis.texts[values[i]]);
  }
  row += fmt::format(",{},{},{},{}", unsigned_zero(vmax_mps), s.reached_end ? 1 : 0,
                     field(s.stopped), field(s.short_of_end));
  for (const double v :
       {s.max_cross_track_m, s.rms_cross_track_m, s.max_along_track_m, s.time_of_flight_s,
        s.duration_s, s.distance_m, s.flown_m, s.mean_speed_mps, s.max_speed_mps,
        s.max_reference_speed_mps, s.saturated_share, s.rate_limited_share, s.max_tilt_rate_radps,
        s.max_tilt_deg, s.final_distance_m, s.final_speed_mps}) {
    row += fmt::format(",{}", unsigned_zero(v));
  }
  return row + fmt::format(",{}\n", s.plant_steps);
}

std::string sweep_csv_incomplete_note(std::size_t flown, std::size_t flights) {
  return fmt::format(
      "# incomplete: {} of {} flights; the sweep was interrupted, the rows are the flights that "
      "finished\n",
      flown, flights);
}

std::string sweep_csv_shard_note(const sim::Shard& shard, std::size_t flights, const Path& path,
                                 const std::string& flags_digest) {
  const std::size_t begin = shard.begin(flights), end = shard.end(flights);
  return fmt::format("# shard {}/{} of {} flights ({}); {}path {}, {} samples, {:.17g} m\n",
                     shard.index, shard.count, flights,
                     begin < end ? fmt::format("{} to {}", begin, end - 1) : std::string("none"),
                     flags_digest.empty() ? std::string() : "flags " + flags_digest + "; ",
                     path.name, path.samples.size(), path.length_m());
}

void write_sweep_csv(const sim::Sweep& sweep, const sim::SweepResult& result,
                     const sim::SimConfig& base, const std::vector<double>& vmax_mps,
                     OutputFile& out) {
  out.write(sweep_csv_header(sweep));
  for (std::size_t i = 0; i < result.summaries.size(); ++i) {
    if (!result.summaries[i]) continue;
    const sim::SweepFlight flight = sim::sweep_flight(sweep, result.begin + i, base);
    out.write(sweep_csv_row(sweep, flight, *result.summaries[i], vmax_mps.at(flight.vehicle)));
  }
  if (!result.complete()) {
    out.write(sweep_csv_incomplete_note(result.flown(), result.summaries.size()));
  }
}

std::vector<sim::EnvelopeFlight> envelope_flights(const sim::Sweep& sweep,
                                                  const sim::SweepResult& result,
                                                  const sim::SimConfig& base,
                                                  const std::vector<double>& vmax_mps) {
  std::vector<sim::EnvelopeFlight> flights;
  const sim::SweepAxis* vehicles = sweep.axis(SweepKind::vehicle);
  for (std::size_t i = 0; i < result.summaries.size(); ++i) {
    if (!result.summaries[i]) continue;
    const sim::SweepFlight flight = sim::sweep_flight(sweep, result.begin + i, base);
    const auto* speed = std::get_if<sim::ConstantSpeed>(&flight.config.speed);
    if (!speed) throw InputError("the envelope needs a constant speed (--speed or a speed axis)");
    flights.push_back({vehicles ? vehicles->texts[flight.vehicle] : "", flight.config.pch,
                       speed->speed_mps, result.summaries[i]->max_cross_track_m,
                       result.summaries[i]->reached_end, vmax_mps.at(flight.vehicle)});
  }
  return flights;
}

namespace {

// A row of a sweep table is a few hundred bytes; longer ones are no table's.
constexpr std::size_t kMaxSweepRowBytes = std::size_t{1} << 20;

// std::getline that refuses a line longer than kMaxSweepRowBytes or a NUL byte (e.g. /dev/zero,
// which has neither an end nor a newline). False at the end of the input.
bool read_table_line(std::istream& in, std::string& line, const std::string& name,
                     int line_number) {
  line.clear();
  std::streambuf& buffer = *in.rdbuf();
  for (int c = buffer.sbumpc(); c != std::char_traits<char>::eof(); c = buffer.sbumpc()) {
    if (c == '\n') return true;
    if (c == '\0' || line.size() >= kMaxSweepRowBytes) {
      throw InputError(SourceLocation{name, line_number, 1},
                       c == '\0' ? "a NUL byte: expected a sweep table (text, pathsim --sweep -o)"
                                 : "a line longer than 1 MiB: expected a sweep table (pathsim "
                                   "--sweep -o)");
    }
    line.push_back(static_cast<char>(c));
  }
  return !line.empty();
}

// The shards of a table made of shard tables back to back ("# shard I/N of F flights ..."):
// every one of the N exactly once, and as many rows as the F flights, or an error (an envelope
// from part of a sweep, or from a shard twice, would be wrong without saying so).
class ShardSet {
 public:
  void note(const std::string& line, const SourceLocation& where) {
    std::size_t index = 0, count = 0, flights = 0;
    if (std::sscanf(line.c_str(), "# shard %zu/%zu of %zu flights", &index, &count, &flights) !=
            3 ||
        index >= count) {
      throw InputError(where, "expected '# shard I/N of F flights ...' (pathsim --shard)");
    }
    const std::string flags = flags_of(line);
    if (!seen_.empty() && (count != seen_.size() || flights != flights_)) {
      throw InputError(where, fmt::format("a shard of another sweep ({} of {} flights, the "
                                          "first shard's {} of {})",
                                          count, flights, seen_.size(), flights_));
    }
    if (!seen_.empty() && flags != flags_) {
      const auto shown = [](const std::string& f) {
        return f.empty() ? std::string("none (a table of a pathsim before the digest)") : f;
      };
      throw InputError(where, fmt::format("a shard of another sweep (flags {}, the first "
                                          "shard's {}: flown with other flags or inputs)",
                                          shown(flags), shown(flags_)));
    }
    if (seen_.empty()) seen_.assign(count, false), flights_ = flights, flags_ = flags;
    if (seen_[index]) throw InputError(where, fmt::format("shard {}/{} twice", index, count));
    seen_[index] = true;
  }
  // Every shard there (where the table has shard lines), or an error naming how many are.
  void check_shards(std::size_t rows, const std::string& name) const {
    const auto missing = std::count(seen_.begin(), seen_.end(), false);
    if (missing > 0) {
      throw InputError(fmt::format(
          "{}: {} of its {} shards, {} of {} flights; expected every shard once (merge-sweep "
          "checks a set of shards)",
          name, seen_.size() - static_cast<std::size_t>(missing), seen_.size(), rows, flights_));
    }
  }
  // As many rows as the shards' flights (a last row deleted leaves no gap in the flights).
  void check_rows(std::size_t rows, const std::string& name) const {
    if (seen_.empty() || rows == flights_) return;
    throw InputError(
        fmt::format("{}: every one of its {} shards, but {} of their {} flights; "
                    "expected each flight's row once (a row deleted?)",
                    name, seen_.size(), rows, flights_));
  }

 private:
  // The digest of a shard line's "; flags HEX;" ("" where it has none).
  static std::string flags_of(const std::string& line) {
    const std::size_t at = line.find("; flags ");
    if (at == std::string::npos) return "";
    const std::size_t from = at + 8, to = line.find(';', from);
    return line.substr(from, to == std::string::npos ? std::string::npos : to - from);
  }
  std::vector<bool> seen_;
  std::size_t flights_ = 0;
  std::string flags_;
};

// The number of a flight in column flight (a whole number), or an error at where.
std::size_t flight_number(const std::string& text, const SourceLocation& where) {
  if (text.empty() || text.size() > 15 ||
      text.find_first_not_of("0123456789") != std::string::npos) {
    throw InputError(where,
                     fmt::format("expected a flight's number in column flight, got '{}'", text));
  }
  return std::stoull(text);
}

// Each of the flights 0 to n - 1 once, of the (flight number, line) of the table's n rows, or an
// error naming a flight missing (a row deleted between others) or repeated.
void check_each_flight_once(std::vector<std::pair<std::size_t, int>> rows,
                            const std::string& name) {
  std::sort(rows.begin(), rows.end());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].first == i) continue;
    if (i > 0 && rows[i].first == rows[i - 1].first) {
      throw InputError(SourceLocation{name, rows[i].second, 1},
                       fmt::format("flight {} twice (its row is at line {} too); expected each "
                                   "flight's row once",
                                   rows[i].first, rows[i - 1].second));
    }
    throw InputError(
        fmt::format("{}: no row of flight {}, though flight {} is there (line {}); "
                    "expected each flight's row once (a row deleted?)",
                    name, i, rows[i].first, rows[i].second));
  }
}

}  // namespace

std::vector<sim::EnvelopeFlight> read_sweep_table(std::istream& in, const std::string& name) {
  std::string line, header;
  std::vector<std::string> fields;
  std::map<std::string, std::size_t> column;
  std::vector<sim::EnvelopeFlight> flights;
  const auto need = [&](const char* key, int line_number) {
    const auto found = column.find(key);
    if (found == column.end()) {
      throw InputError(
          SourceLocation{name, line_number, 1},
          fmt::format("expected a sweep table (pathsim --sweep -o) with a column {}", key));
    }
    return found->second;
  };
  std::vector<int> starts;
  ShardSet shards;
  // (flight number, line) of each row that has a column flight.
  std::vector<std::pair<std::size_t, int>> flight_rows;
  // The number in column key, at least 0 and finite unless infinite (a diverged flight's error
  // may be inf; NaN, a negative error or speed is no flight's).
  const auto number = [&](int line_number, const char* key, bool infinite) {
    const std::size_t i = need(key, line_number);
    const std::string& text = fields[i];
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (text.empty() || used != text.size() || !(v >= 0.0) || (!infinite && !std::isfinite(v))) {
      throw InputError(SourceLocation{name, line_number, starts[i]},
                       fmt::format("expected a {}number >= 0 in column {}, got '{}'",
                                   infinite ? "" : "finite ", key, text));
    }
    return v;
  };
  // Whether column key says yes (one of the two words the table writes, else an error).
  const auto choice = [&](int line_number, const char* key, const char* yes, const char* no) {
    const std::size_t i = need(key, line_number);
    if (fields[i] != yes && fields[i] != no) {
      throw InputError(
          SourceLocation{name, line_number, starts[i]},
          fmt::format("expected {} or {} in column {}, got '{}'", yes, no, key, fields[i]));
    }
    return fields[i] == yes;
  };
  for (int line_number = 1; read_table_line(in, line, name, line_number); ++line_number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line.rfind("# incomplete", 0) == 0) {
      throw InputError(SourceLocation{name, line_number, 1},
                       "the sweep table is incomplete (an interrupted sweep); expected every "
                       "flight: run the sweep or the missing shard again");
    }
    if (line.rfind("# shard ", 0) == 0) {
      shards.note(line, SourceLocation{name, line_number, 1});
      continue;
    }
    if (line[0] == '#') continue;
    if (!split_fields(line, fields, starts)) {
      throw InputError(SourceLocation{name, line_number, 1}, "unterminated quote");
    }
    if (header.empty() || line == header) {
      if (header.empty()) {
        header = line;
        for (std::size_t i = 0; i < fields.size(); ++i) column[fields[i]] = i;
      }
      continue;
    }
    if (fields.size() != column.size()) {
      throw InputError(
          SourceLocation{name, line_number, 1},
          fmt::format("expected {} fields as in the header, got {}", column.size(), fields.size()));
    }
    if (const auto flight = column.find("flight"); flight != column.end()) {
      const SourceLocation where{name, line_number, starts[flight->second]};
      flight_rows.emplace_back(flight_number(fields[flight->second], where), line_number);
    }
    sim::EnvelopeFlight f;
    const auto vehicle = column.find("vehicle");
    if (vehicle != column.end()) f.vehicle = fields[vehicle->second];
    f.pch = choice(line_number, "pch", "on", "off");
    // (A flight of a speed profile has no constant speed: its field is empty.)
    if (const std::size_t speed = need("speed_mps", line_number); fields[speed].empty()) {
      throw InputError(SourceLocation{name, line_number, starts[speed]},
                       "a flight without a constant speed (column speed_mps is empty: a flight "
                       "of a speed profile?); the envelope is over constant speeds, expected a "
                       "sweep of --speed or --sweep speed=...");
    }
    f.speed_mps = number(line_number, "speed_mps", false);
    f.max_cross_track_m = number(line_number, "max_cross_track_m", true);
    f.reached_end = choice(line_number, "reached_end", "1", "0");
    f.vmax_mps = number(line_number, "vmax_mps", false);
    flights.push_back(f);
  }
  if (header.empty()) throw InputError(fmt::format("{}: an empty sweep table", name));
  shards.check_shards(flights.size(), name);
  check_each_flight_once(std::move(flight_rows), name);
  shards.check_rows(flights.size(), name);
  if (flights.empty()) {
    throw InputError(fmt::format(
        "{}: a sweep table without flights (its header only); expected a row a flight", name));
  }
  return flights;
}

void write_envelope_csv(const std::vector<sim::EnvelopePoint>& points, OutputFile& out) {
  out.write(
      "vehicle,pch,speed_mps,flights,reached,median_cross_track_m,p95_cross_track_m,"
      "max_cross_track_m,vmax_mps\n");
  for (const sim::EnvelopePoint& p : points) {
    out.write(fmt::format("{},{},{},{},{},{},{},{},{}\n", field(p.vehicle), p.pch ? "on" : "off",
                          unsigned_zero(p.speed_mps), p.flights, p.reached,
                          unsigned_zero(p.median_cross_track_m), unsigned_zero(p.p95_cross_track_m),
                          unsigned_zero(p.max_cross_track_m), unsigned_zero(p.vmax_mps)));
  }
}

}  // namespace qpath
