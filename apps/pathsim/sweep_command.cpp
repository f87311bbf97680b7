#include "sweep_command.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <string_view>

#include <fmt/format.h>

#include "../common/inputs.hpp"
#include "../common/messages.hpp"
#include "../common/plot.hpp"
#include "../common/progress.hpp"
#include "qpath/feasibility/design_velocity.hpp"
#include "qpath/io/csv/sweep_csv.hpp"
#include "qpath/io/mcap/sim_log_mcap.hpp"
#include "qpath/io/output_file.hpp"
#include "qpath/parallel_for.hpp"
#include "qpath/sim/envelope.hpp"
#include "qpath/sim/sweep.hpp"

namespace qpath::apps {

namespace {

// Thrown by a logged flight's observer to stop it when the sweep is interrupted.
struct FlightInterrupted {};

// While it lives, the first SIGINT or SIGTERM sets the flag instead of ending the process (see
// defer_interrupts); after it, signals end the process again, and never reach a flag gone out of
// scope.
class DeferredInterrupts {
 public:
  explicit DeferredInterrupts(std::atomic<bool>& flag) { defer_interrupts(&flag); }
  ~DeferredInterrupts() { defer_interrupts(nullptr); }
  DeferredInterrupts(const DeferredInterrupts&) = delete;
  DeferredInterrupts& operator=(const DeferredInterrupts&) = delete;
};

// The vehicles of the sweep: one per value of its vehicle axis, or the one of --vehicle.
std::vector<Vehicle> sweep_vehicles(const sim::Sweep& sweep, const std::string& vehicle_file,
                                    const Vehicle& vehicle) {
  const sim::SweepAxis* axis = sweep.axis(sim::SweepKind::vehicle);
  if (!axis) return {vehicle};  // (read once: --vehicle may be standard input)
  if (!vehicle_file.empty()) {
    throw InputError("--vehicle and --sweep vehicle=... both name the vehicle; expected one");
  }
  std::vector<Vehicle> vehicles;
  for (const std::string& file : axis->texts) vehicles.push_back(load_vehicle(file));
  return vehicles;
}

// The file name of flight i's log: flight_<i>.csv (or .mcap), numbered with as many digits as
// the sweep's last flight so that the names sort.
std::string log_file_name(std::size_t flight, std::size_t flights, bool mcap) {
  const std::size_t digits = std::max<std::size_t>(4, fmt::format("{}", flights - 1).size());
  return fmt::format("flight_{:0{}}.{}", flight, digits, mcap ? "mcap" : "csv");
}

// Where flight i's log goes: DIR/log_file_name.
std::string log_name(const std::string& dir, std::size_t flight, std::size_t flights, bool mcap) {
  return fmt::format("{}/{}", dir, log_file_name(flight, flights, mcap));
}

// The flight a log's file name is of, if it is one ("flight_0042.csv" or ".mcap": 42).
std::optional<std::size_t> flight_of_log(std::string_view name) {
  constexpr std::string_view prefix = "flight_";
  const std::size_t dot = name.rfind('.');
  if (!name.starts_with(prefix) || dot == std::string_view::npos || dot <= prefix.size() ||
      (name.substr(dot) != ".csv" && name.substr(dot) != ".mcap")) {
    return std::nullopt;
  }
  const std::string_view digits = name.substr(prefix.size(), dot - prefix.size());
  std::size_t index = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
  if (error != std::errc{} || end != digits.data() + digits.size()) return std::nullopt;
  return index;
}

// Whether file is the log of one of the flights [begin, end) in dir (log_name's).
bool is_flight_log(const std::string& file, const std::string& dir, std::size_t begin,
                   std::size_t end, std::size_t flights, bool mcap) {
  // (Absolute first: a relative path none of which exists yet stays relative otherwise.)
  std::error_code file_error, dir_error;
  const auto f = std::filesystem::weakly_canonical(std::filesystem::absolute(file), file_error);
  const auto d = std::filesystem::weakly_canonical(std::filesystem::absolute(dir), dir_error);
  if (file_error || dir_error || f.parent_path() != (d / "").parent_path()) return false;
  const std::string name = f.filename().string();
  const std::optional<std::size_t> index = flight_of_log(name);
  return index && *index >= begin && *index < end && log_file_name(*index, flights, mcap) == name;
}

// The flight logs in dir that are not this sweep's (of a larger sweep, numbered with other
// digits, or in the other format), sorted: no shard of this sweep replaces them, and they would
// lie beside its logs as if they were flights of it.
std::vector<std::string> other_sweeps_logs(const std::string& dir, std::size_t flights, bool mcap) {
  std::vector<std::string> others;
  std::error_code error;  // (a folder that does not exist yet holds none)
  for (const auto& entry : std::filesystem::directory_iterator(dir, error)) {
    const std::string name = entry.path().filename().string();
    const std::optional<std::size_t> index = flight_of_log(name);
    if (index && !(*index < flights && log_file_name(*index, flights, mcap) == name)) {
      others.push_back(name);
    }
  }
  std::sort(others.begin(), others.end());
  return others;
}

// A name for plot files from a path's name (a script's name, or a CSV's file name): the file
// name without folder and extension, with any character other than letters, digits, '_', '-'
// and '.' as '_'.
std::string file_stem(const std::string& name) {
  std::string stem = std::filesystem::path(name).stem().string();
  for (char& c : stem) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.') c = '_';
  }
  return stem.empty() ? "sweep" : stem;
}

// The suffixes of the envelope plots of these vehicles (files, or "" for the one vehicle of a
// sweep without a vehicle axis): none for one vehicle; else "_STEM" of each vehicle file
// (NAME_envelope_racer), or "_1", "_2", ... in the sweep's order where two files share a stem.
std::vector<std::string> envelope_suffixes(const std::vector<std::string>& vehicles) {
  if (vehicles.size() == 1) return {""};
  std::vector<std::string> suffixes;
  for (const std::string& vehicle : vehicles) suffixes.push_back("_" + file_stem(vehicle));
  std::vector<std::string> sorted = suffixes;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
    for (std::size_t v = 0; v < vehicles.size(); ++v) suffixes[v] = fmt::format("_{}", v + 1);
  }
  return suffixes;
}

// Draws the envelope (--plot), one plot per vehicle, each from its own CSV in the plot folder.
// default_vehicle names the vehicle of points without one (a sweep without a vehicle axis).
void plot_envelope(const SweepRequest& request, const std::vector<sim::EnvelopePoint>& points,
                   const std::string& name, const std::string& default_vehicle) {
  if (request.plot_dir.empty()) return;
  std::vector<std::string> vehicles;
  for (const sim::EnvelopePoint& p : points) {
    if (std::find(vehicles.begin(), vehicles.end(), p.vehicle) == vehicles.end()) {
      vehicles.push_back(p.vehicle);
    }
  }
  const std::vector<std::string> suffixes = envelope_suffixes(vehicles);
  for (std::size_t v = 0; v < vehicles.size(); ++v) {
    const std::string stem =
        fmt::format("{}/{}_envelope{}", request.plot_dir, file_stem(name), suffixes[v]);
    std::vector<sim::EnvelopePoint> own;
    for (const sim::EnvelopePoint& p : points) {
      if (p.vehicle == vehicles[v]) own.push_back(p);
    }
    {
      OutputFile out(stem + ".csv");
      write_envelope_csv(own, out);
      out.commit();
    }
    const std::string vehicle = vehicles[v].empty() ? default_vehicle : vehicles[v];
    const std::string title =
        vehicle.empty() ? file_stem(name) : fmt::format("{}, {}", file_stem(name), vehicle);
    if (plot_csv("envelope", stem + ".csv", stem, title) != 0) {
      throw plot_failure(stem + ".csv");
    }
  }
}

// "median 0.31 m, 95th percentile 0.52 m" of the maximum cross-track over the flights flown.
std::string cross_track_spread(const sim::SweepResult& result) {
  std::vector<double> values;
  for (const auto& s : result.summaries) {
    if (s) values.push_back(s->max_cross_track_m);
  }
  return fmt::format("max cross-track over the flights: median {:.3f} m, 95th percentile {:.3f} m",
                     sim::quantile(values, 0.5), sim::quantile(values, 0.95));
}

// A 64-bit FNV-1a digest of texts, written as 16 hex digits.
class Digest {
 public:
  void add(std::string_view text) {
    for (const unsigned char c : text) hash_ = (hash_ ^ c) * 1099511628211ULL;
  }
  std::string hex() const { return fmt::format("{:016x}", hash_); }

 private:
  std::uint64_t hash_ = 14695981039346656037ULL;
};

// The digest on a shard's line: the flags' (flags_digest) and the inputs as read: the path (the
// positions and frames of up to 4097 samples along it: a path of the same name, samples and
// length with another heading merged), the vehicles and a profile (one from standard input has
// no name that tells it apart).
std::string shard_digest(const std::string& flags_digest, const Path& path,
                         const std::vector<Vehicle>& vehicles, const sim::SimConfig& base) {
  if (flags_digest.empty()) return "";
  Digest d;
  d.add(flags_digest);
  const auto add_sample = [&d](const PathSample& p) {
    const Eigen::Vector4d& q = p.q_NF.coeffs();
    d.add(fmt::format("{:a},{:a},{:a},{:a},{:a},{:a},{:a};", p.r_N.x(), p.r_N.y(), p.r_N.z(), q.x(),
                      q.y(), q.z(), q.w()));
  };
  // (Every stride-th sample, and the last.)
  const std::size_t n = path.samples.size(), stride = std::max<std::size_t>(1, n / 4096);
  for (std::size_t i = 0; i < n; i += stride) add_sample(path.samples[i]);
  if (n > 0 && (n - 1) % stride != 0) add_sample(path.samples.back());
  for (const Vehicle& v : vehicles) d.add(format_vehicle(v));
  if (const auto* p = std::get_if<SpeedProfile>(&base.speed)) {
    for (const std::vector<double>* column :
         {&p->l_m, &p->speed_mps, &p->accel_mps2, &p->jerk_mps3}) {
      for (const double v : *column) d.add(fmt::format("{:a},", v));
      d.add(";");
    }
  }
  return d.hex();
}

// A flag's value as the digest takes it: made of numbers alone (separated by , : or ;), each
// number by its value (4 and 4.0, 1,0,0 and 1.0,0,0 are one; -0 as 0; whole numbers from 2^53
// on, seeds, by their digits); else as written.
std::string by_value(const std::string& text) {
  std::string out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find_first_of(",:;", start), text.size());
    const std::string_view piece(text.data() + start, end - start);
    double number = 0.0;
    const auto [ptr, error] = std::from_chars(piece.data(), piece.data() + piece.size(), number);
    if (piece.empty() || error != std::errc() || ptr != piece.data() + piece.size()) return text;
    if (piece.find_first_not_of("0123456789") == std::string_view::npos && number >= 0x1p53) {
      const std::size_t digits = std::min(piece.find_first_not_of('0'), piece.size() - 1);
      out += piece.substr(digits);
    } else {
      out += fmt::format("{:a}", number + 0.0);
    }
    if (end == text.size()) break;
    out += text[end];
    start = end + 1;
  }
  return out;
}

}  // namespace

std::string sweep_flags_digest(const CLI::App& app) {
  // The flags whose values only say where or how results go, or how fast they come.
  static const std::set<std::string> kNotTheFlights = {
      "output", "output-off", "format", "encoding", "compression", "chunk-size",  "log-rate",
      "quiet",  "jobs",       "shard",  "log-dir",  "envelope",    "envelope-of", "plot"};
  Digest digest;
  for (const CLI::Option* option : app.get_options()) {
    // (The path is compared on its own, by name, samples and length.)
    if (option->get_lnames().empty() || kNotTheFlights.count(option->get_lnames().front())) {
      continue;
    }
    // A flag not given counts as its default, so that `--pch on` is the sweep without it.
    const std::vector<std::string> values =
        option->count() > 0 ? option->results()
                            : std::vector<std::string>{option->get_default_str()};
    if (values.size() == 1 && values.front().empty()) continue;  // (not given, no default)
    digest.add(option->get_name());
    digest.add("=");
    for (const std::string& value : values) {
      digest.add(by_value(value));
      digest.add(std::string_view("\0", 1));
    }
    digest.add("\n");
  }
  return digest.hex();
}

int run_sweep_command(const SweepRequest& request, const Path& path, const std::string& path_file,
                      const std::string& vehicle_file, const Vehicle& vehicle,
                      const sim::SimConfig& base, const FormatOptions& format) {
  std::vector<sim::SweepAxis> axes;
  for (const std::string& text : request.axes) axes.push_back(sim::parse_sweep_axis(text));
  const sim::Sweep sweep(std::move(axes));
  const sim::Shard shard = request.shard.empty() ? sim::Shard{} : sim::parse_shard(request.shard);
  const std::vector<Vehicle> vehicles = sweep_vehicles(sweep, vehicle_file, vehicle);
  // (run_sweep checks it too, but only after the banner, the folders and the design velocities.)
  sim::check_sweep(path, vehicles, sweep, shard, base);
  if (!request.output.empty() && resolve_format({}, request.output) == Format::kMcap) {
    throw InputError(fmt::format(
        "{}: the sweep's table is CSV; expected a .csv name (per-flight MCAP logs: --log-dir with "
        "--format mcap)",
        request.output));
  }
  const bool wants_envelope = !request.envelope.empty() || !request.plot_dir.empty();
  if (wants_envelope && !sweep.axis(sim::SweepKind::speed) &&
      !std::holds_alternative<sim::ConstantSpeed>(base.speed)) {
    throw InputError(
        "the envelope is over constant speeds; expected --speed or --sweep speed=... with "
        "--envelope or --plot");
  }
  std::vector<std::string> inputs = {path_file, vehicle_file};
  if (const sim::SweepAxis* v = sweep.axis(sim::SweepKind::vehicle)) {
    inputs.insert(inputs.end(), v->texts.begin(), v->texts.end());
  }
  refuse_overwriting_inputs({request.output.empty() ? "-" : request.output, request.envelope},
                            inputs);
  check_one_dash({{"the table (-o)", request.output.empty() ? "-" : request.output},
                  {"--envelope", request.envelope}},
                 "standard output");
  const std::size_t begin = shard.begin(sweep.flights()), end = shard.end(sweep.flights());
  const bool mcap_logs = format.format == "mcap";
  for (const std::string& out : {request.output, request.envelope}) {
    if (!out.empty() && !request.log_dir.empty() &&
        is_flight_log(out, request.log_dir, begin, end, sweep.flights(), mcap_logs)) {
      throw InputError(
          fmt::format("{}: is also a flight's log in --log-dir {}; expected another "
                      "name for it",
                      out, request.log_dir));
    }
  }
  if (!request.log_dir.empty()) {
    const std::vector<std::string> others =
        other_sweeps_logs(request.log_dir, sweep.flights(), mcap_logs);
    if (!others.empty()) {
      const std::size_t flights = sweep.flights();
      throw InputError(fmt::format(
          "--log-dir {}: holds {} flight log{} of another sweep ({}{}; this sweep's {}); expected "
          "a folder without them (remove them, or choose another folder)",
          request.log_dir, others.size(), others.size() == 1 ? "" : "s", others.front(),
          others.size() == 1 ? "" : fmt::format(" to {}", others.back()),
          flights == 1 ? fmt::format("is {}", log_file_name(0, flights, mcap_logs))
                       : fmt::format("are {} to {}", log_file_name(0, flights, mcap_logs),
                                     log_file_name(flights - 1, flights, mcap_logs))));
    }
  }
  // The folders are made and the outputs opened before the first flight (the folders first: the
  // outputs may go into them), and the outputs committed together after the last: a failure
  // replaces none of them.
  std::optional<PlotFolder> log_folder, plot_folder;  // (removed again if the sweep fails)
  if (!request.log_dir.empty()) log_folder.emplace(request.log_dir, "log folder");
  if (!request.plot_dir.empty()) plot_folder.emplace(request.plot_dir);
  OutputFile table(request.output.empty() ? "-" : request.output);
  std::optional<OutputFile> envelope;
  if (!request.envelope.empty()) envelope.emplace(request.envelope);
  // The design velocity of each vehicle on the path, for the table and the envelope.
  std::vector<double> vmax_mps;
  for (const Vehicle& v : vehicles) vmax_mps.push_back(design_velocity(path, v).v_max_mps);

  std::atomic<bool> stop{false};
  const DeferredInterrupts deferred(stop);  // Ctrl-C: finish cleanly with the flights done so far
  Progress progress(fmt::format("pathsim sweep {}", path.name), !request.quiet);
  const unsigned threads = thread_count(request.jobs);
  if (!request.quiet) {
    message("pathsim: sweep of {} ({:.2f} m): {} flight{}{} on {} thread{}\n", path.name,
            path.length_m(), end - begin, end - begin == 1 ? "" : "s",
            request.shard.empty()
                ? ""
                : fmt::format(" (shard {}: flights {} to {} of {})", request.shard, begin,
                              end == begin ? begin : end - 1, sweep.flights()),
            threads, threads == 1 ? "" : "s");
  }
  sim::SweepOptions options;
  options.threads = threads;
  options.stop = &stop;
  options.preview = request.preview;
  options.on_flight = [&](std::size_t done, std::size_t total) {
    const double elapsed = progress.elapsed_s();
    const double left = elapsed / static_cast<double>(done) * static_cast<double>(total - done);
    progress.update(static_cast<double>(done) / static_cast<double>(total),
                    fmt::format("{}/{} flights, {:.0f} s left", done, total, std::ceil(left)));
  };
  if (!request.log_dir.empty()) {
    options.fly = [&](const sim::SweepFlight& flight, const Vehicle& vehicle,
                      const std::atomic<bool>* interrupted) -> std::optional<sim::SimSummary> {
      OutputFile out(log_name(request.log_dir, flight.index, sweep.flights(), mcap_logs),
                     Durability::unsynced);
      SimLogFormat log;
      if (mcap_logs) log.mcap = mcap_options(format);
      std::size_t rows = 0;
      const auto observe = [&](const sim::SimSample&) {
        if (++rows % 100 == 0 && interrupted->load()) throw FlightInterrupted{};
      };
      try {
        const sim::SimSummary summary =
            simulate_with_log(path, vehicle, flight.config, out, log, observe);
        out.commit();
        return summary;
      } catch (const FlightInterrupted&) {
        return std::nullopt;  // (the unfinished log is removed with its OutputFile)
      }
    };
  }
  const sim::SweepResult result = sim::run_sweep(path, vehicles, sweep, shard, base, options);
  const double seconds = progress.elapsed_s();
  progress.erase();  // (before the summary, which would share its line)
  // The logs reach the disk before the table that lists them.
  if (!request.log_dir.empty()) sync_file_system(request.log_dir);
  write_sweep_csv(sweep, result, base, vmax_mps, table);
  if (!request.shard.empty()) {
    table.write(sweep_csv_shard_note(shard, sweep.flights(), path,
                                     shard_digest(request.flags_digest, path, vehicles, base)));
  }
  // An interrupted sweep has no envelope: its file is left as it was.
  std::vector<sim::EnvelopePoint> points;
  if (result.complete() && wants_envelope) {
    points = sim::flight_envelope(envelope_flights(sweep, result, base, vmax_mps));
    if (envelope) write_envelope_csv(points, *envelope);
  }
  // The plots before the commits: a plot that fails replaces none of the outputs. (An
  // interrupted sweep's envelope is not written: its file stays as it was.)
  if (result.complete() && wants_envelope) {
    plot_envelope(request, points, path.name, vehicle_label(vehicle_file, vehicles.front()));
  }
  commit_together({&table, result.complete() ? opened(envelope) : nullptr});
  if (log_folder) log_folder->keep();
  if (plot_folder) plot_folder->keep();
  if (!request.quiet) {
    std::size_t reached = 0;
    for (const auto& s : result.summaries) reached += s && s->reached_end ? 1 : 0;
    message(
        "pathsim: {} of {} flights flown in {:.2f} s ({:.1f} flights/s), {} reached the end; "
        "{}\n",
        result.flown(), result.summaries.size(), seconds,
        static_cast<double>(result.flown()) / std::max(seconds, 1e-9), reached,
        result.flown() > 0 ? cross_track_spread(result) : "no flights");
  }
  if (!result.complete()) {
    message(
        "pathsim: interrupted: the table has the {} finished flights and says it is "
        "incomplete{}\n",
        result.flown(),
        request.envelope.empty() && request.plot_dir.empty() ? "" : "; no envelope");
    return 130;
  }
  return 0;
}

int run_envelope_of(const SweepRequest& request) {
  if (request.envelope.empty() && request.plot_dir.empty()) {
    throw InputError("--envelope-of needs --envelope FILE.csv or --plot DIR for its output");
  }
  refuse_overwriting_inputs({request.envelope}, {request.envelope_of});
  if (!request.plot_dir.empty()) make_plot_folder(request.plot_dir);
  std::vector<sim::EnvelopeFlight> flights;
  if (request.envelope_of == "-") {
    flights = read_sweep_table(std::cin, "<stdin>");
  } else {
    std::ifstream in(request.envelope_of);
    if (!in || std::filesystem::is_directory(request.envelope_of)) {
      throw InputError(fmt::format("{}: cannot read the sweep table{}", request.envelope_of,
                                   in ? " (a folder)" : ""));
    }
    flights = read_sweep_table(in, request.envelope_of);
  }
  const std::vector<sim::EnvelopePoint> points = sim::flight_envelope(flights);
  if (!request.envelope.empty()) {
    OutputFile out(request.envelope);
    write_envelope_csv(points, out);
    out.commit();
  }
  plot_envelope(request, points, request.envelope_of == "-" ? "sweep" : request.envelope_of, "");
  if (!request.quiet) {
    message("pathsim: envelope of {} flights of {}\n", flights.size(),
            request.envelope_of == "-" ? "<stdin>" : request.envelope_of);
  }
  return 0;
}

}  // namespace qpath::apps
