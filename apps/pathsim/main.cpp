// pathsim: fly a path in closed-loop simulation (NDI trajectory control, path reference model with
// pseudo control hedging) and write a CSV or MCAP log and a summary.
#include <algorithm>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "../common/flag_checks.hpp"
#include "../common/inputs.hpp"
#include "../common/messages.hpp"
#include "../common/output_format.hpp"
#include "../common/progress.hpp"
#include "../common/tool_main.hpp"
#include "../common/unused_flags.hpp"
#include "qpath/flight/trajectory.hpp"
#include "qpath/io/csv/feasibility_csv.hpp"
#include "qpath/io/mcap/sim_log_mcap.hpp"
#include "qpath/io/output_file.hpp"
#include "qpath/io/path_input.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/path/path_generator.hpp"
#include "qpath/sim/simulator.hpp"
#include "qpath/sim/speed_preview.hpp"
#include "qpath/sim/sweep.hpp"
#include "qpath/sim/wind_spec.hpp"
#include "qpath/vehicle.hpp"
#include "sweep_command.hpp"

namespace {

struct Options {
  std::string path;
  std::string vehicle;
  std::optional<double> speed_mps;
  std::string profile_in;
  std::optional<std::string> speed_steps;
  std::string pch = "on";
  bool compare = false;
  std::optional<std::string> wind;
  std::vector<std::string> gusts;
  std::optional<std::string> turbulence;
  std::uint64_t seed = 1;
  int laps = 1;
  std::string yaw = "zero";
  std::string output;
  std::string output_off;
  qpath::apps::FormatOptions format;
  double log_rate_hz = qpath::sim::SimConfig{}.log_rate_hz;
  double plant_rate_hz = qpath::sim::SimConfig{}.plant_rate_hz;
  double control_rate_hz = qpath::sim::SimConfig{}.control_rate_hz;
  double omega_v_radps = qpath::sim::ReferenceModelConfig{}.omega_v_radps;
  std::optional<double> duration_s;
  double max_duration_s = qpath::sim::SimConfig{}.max_duration_s;
  bool limit_thrust_rate = qpath::sim::SimConfig{}.limit_thrust_rate;
  std::string hedge = "thrust";
  double hedge_gain = qpath::sim::HedgingConfig{}.gain;
  bool two_sided = false;
  std::string wind_estimator = "on";
  bool paper_loop = false;
  bool preview = false;
  qpath::sim::PreviewConfig preview_config;
  bool quiet = false;
  qpath::apps::SweepRequest sweep;
};

void setup(CLI::App& app, Options& o) {
  app.description(
      "Fly a path in closed-loop simulation: path reference model (eq 18) with pseudo control\n"
      "hedging (eq 19) -> NDI trajectory controller (eq 13-17) -> rate loop -> multirotor with\n"
      "drag, motor lag and thrust saturation, in optional wind. The controller estimates the\n"
      "wind for eq 16, and hedging never speeds the reference past the commanded speed\n"
      "(--paper-loop: the paper's loop). Writes a CSV log (columns: see\n"
      "qpath/io/csv/sim_log_csv.hpp) or an MCAP log (Foxglove, PlotJuggler; share/doc/mcap.md)\n"
      "and a summary on stderr.\n\n"
      "Examples:\n"
      "  pathsim paths/race_track.yaml --vehicle share/vehicles/hummingbird.yaml --speed 12 "
      "--compare\n"
      "  pathsim track.csv --vehicle v.yaml --speed-steps 0:5,20:12 -o log.csv\n"
      "  pathsim paths/race_track.yaml --vehicle v.yaml --speed 8 --gust 5:2:0,5,0 --laps 2\n"
      "  pathsim paths/race_track.yaml --speed 12 -o flight.mcap     (MCAP for Foxglove)\n"
      "  pathsim paths/race_track.yaml --speed 12 --gust 10:3:0,5,0 --paper-loop   (the paper's\n"
      "      loop in a gust: 2.7 m off the path; with the defaults 0.23 m)\n"
      "  pathsim paths/race_track.yaml --speed 8 --turbulence dryden:moderate:20 --seed 3\n"
      "  pathsim paths/flip_loop.yaml --speed 6 --preview   (slow down before the\n"
      "      loop, which 6 m/s cannot fly: 0.03 m off the path; without --preview 0.97 m)\n"
      "  pathsim paths/race_track.yaml --turbulence 1 --sweep speed=6:13:0.5 --sweep seed=1:10 \\\n"
      "      --sweep pch=on,off -o sweep.csv --envelope envelope.csv --plot plots\n"
      "                                     (many flights in parallel; the flight envelope)\n"
      "  pathsim track.csv --sweep speed=4:12:1 --shard 2/8 -o shard2.csv   (a slice of it)\n\n"
      "Exit codes: 0 ok, 1 the flight did not reach the end (stopped at the time limit, diverged,\n"
      "or the vehicle ended more than 5 m from the end; a set --duration only has to be flown\n"
      "without a stop), 2 usage or input error, 3 internal error. A sweep exits 0 once every\n"
      "flight has flown (whatever each did: see its row), and 130 when Ctrl-C or SIGTERM\n"
      "stopped it: its table then has the finished flights and a last line\n"
      "\"# incomplete: ...\" (a second Ctrl-C ends it at once).");
  app.add_option("path", o.path, "Path script (YAML) or path CSV (from pathc); '-' = stdin");
  qpath::apps::add_vehicle_option(app, o.vehicle, "the vehicle to fly");
  auto* speed = app.add_option("--speed", o.speed_mps, "Constant commanded speed [m/s] (default 5)")
                    ->transform(qpath::apps::within(0.0, 1e3, "m/s"));
  auto* schedule =
      app.add_option("--profile-in,--schedule", o.profile_in,
                     "Fly this speed profile: speed vs arclength (CSV l_m,speed_mps, e.g. from "
                     "pathcheck --profile-out; '-' = stdin)")
          ->check(qpath::apps::input_file());
  auto* steps =
      app.add_option("--speed-steps", o.speed_steps,
                     "Speed steps in time \"t:v,t:v,...\" [s:m/s]; zero before the first");
  speed->excludes(schedule)->excludes(steps);
  schedule->excludes(steps);
  app.add_option("--pch", o.pch, "Pseudo control hedging")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  app.add_flag("--compare", o.compare,
               "Fly with and without PCH and print both summaries side by side");
  app.add_option("--wind", o.wind, "Constant wind \"N,E,D\" [m/s] (air velocity in NED)");
  app.add_option("--gust", o.gusts,
                 "Discrete 1-cos gust \"t0:duration:N,E,D\" [s:s:m/s] (peak air velocity); "
                 "repeatable");
  app.add_option("--turbulence", o.turbulence,
                 "Gauss-Markov \"SIGMA[:L]\" [m/s, m] or Dryden \"dryden:SEVERITY[:ALTITUDE_m]\"");
  app.add_option("--seed", o.seed, "Seed of the turbulence generator")
      ->check(qpath::apps::count_within(0, 9999999999999999999ULL))
      ->capture_default_str();
  app.add_option("--laps", o.laps, "Laps of a closed path")
      ->check(qpath::apps::count_within(1, qpath::sim::kMaxLaps))
      ->capture_default_str();
  app.add_option("--yaw", o.yaw, "Yaw mode: zero (zero yaw rate) or align (body x with path)")
      ->check(CLI::IsMember({"zero", "align"}))
      ->capture_default_str();
  app.add_option("-o,--output", o.output,
                 "Write the log here ('-' = stdout); with --compare: the PCH-on run")
      ->check(qpath::apps::non_empty_name());
  app.add_option("--output-off", o.output_off, "With --compare: write the PCH-off log here")
      ->check(qpath::apps::non_empty_name());
  qpath::apps::add_format_options(app, o.format);
  app.add_option("--log-rate", o.log_rate_hz, "Log rows per second; divides the plant rate [Hz]")
      ->transform(qpath::apps::within(1e-6, 1e6, "Hz"))
      ->capture_default_str();
  app.add_option("--plant-rate", o.plant_rate_hz, "Plant (RK4) rate [Hz]")
      ->transform(qpath::apps::within(1.0, 1e6, "Hz"))
      ->capture_default_str();
  app.add_option("--control-rate", o.control_rate_hz,
                 "Controller rate; divides the plant rate [Hz]")
      ->transform(qpath::apps::within(1e-3, 1e6, "Hz"))
      ->capture_default_str();
  app.add_option("--omega-v", o.omega_v_radps, "Reference model bandwidth w_v (eq 18) [rad/s]")
      ->transform(qpath::apps::within(1e-6, 1e3, "rad/s"))
      ->capture_default_str();
  auto* duration =
      app.add_option("--duration", o.duration_s,
                     "Fly this long [s] (default: until the end of the path or last lap + 1 s); "
                     "ok (exit 0) when flown without a stop, at the end or not")
          ->transform(qpath::apps::within(1e-6, 1e8, "s"));
  app.add_option("--max-duration", o.max_duration_s,
                 "Time limit [s]: a flight still under way then stops, and pathsim exits 1 (not "
                 "with --duration, which sets the time itself)")
      ->transform(qpath::apps::within(1e-6, 1e8, "s"))
      ->capture_default_str()
      ->excludes(duration);
  auto* limit_rate =
      app.add_flag("--limit-thrust-rate", o.limit_thrust_rate,
                   "The thrust model limits |d delta_T/dt| to the vehicle's thrust-rate limit, as "
                   "pathcheck checks it (the default)");
  app.add_flag_callback(
         "--no-limit-thrust-rate", [&o] { o.limit_thrust_rate = false; },
         "The thrust model limits the thrust's range only, not its rate (the paper's loop)")
      ->excludes(limit_rate);
  auto* hedge_option =
      app.add_option("--hedge", o.hedge,
                     "The limits PCH hedges, comma-separated: thrust (eq 19: range and rate), "
                     "rates (the body-rate limit), motor (the motor lag), or none")
          ->capture_default_str();
  auto* gain_option =
      app.add_option("--hedge-gain", o.hedge_gain,
                     "K: hedging slows K times harder than the limits' deficit (1: eq 19, the "
                     "paper's; a lasting saturation's path error shrinks about as 1/K)")
          ->transform(qpath::apps::within(1e-3, 1000.0))
          ->capture_default_str();
  auto* two_sided_option = app.add_flag(
      "--two-sided-hedging", o.two_sided,
      "Let PCH speed the reference up past the commanded speed when the thrust is held "
      "at its minimum; default: only up to the commanded speed");
  auto* estimator =
      app.add_option("--wind-estimator", o.wind_estimator,
                     "The controller estimates the wind (bandwidth: the vehicle's "
                     "wind_estimator_radps) and cancels the drag with the air velocity; off: the "
                     "paper's eq 16 with the ground velocity")
          ->check(CLI::IsMember({"on", "off"}))
          ->capture_default_str();
  app.add_flag("--paper-loop", o.paper_loop,
               "Fly the paper's closed loop: PCH of the thrust alone as eq 19 gives it; eq 16 "
               "with the ground velocity (no wind estimator); the thrust's range limited, not "
               "its rate")
      ->excludes(hedge_option)
      ->excludes(gain_option)
      ->excludes(two_sided_option)
      ->excludes(estimator)
      ->excludes(limit_rate);
  auto* preview =
      app.add_flag("--preview", o.preview,
                   "Look ahead: never command more than the path's flyable speed ahead (the "
                   "jerk-limited maximum-speed profile of the vehicle's limits, as pathcheck "
                   "--profile-out --jerk-max plans it), so the reference slows before a loop or "
                   "turn it could not fly, not in it");
  app.add_option("--preview-accel-max", o.preview_config.accel_max_mps2,
                 "Tangential acceleration limit of the preview's slowing [m/s^2]")
      ->transform(qpath::apps::within(1e-3, 1e3, "m/s^2"))
      ->capture_default_str()
      ->needs(preview);
  app.add_option("--preview-jerk-max", o.preview_config.jerk_max_mps3,
                 "Jerk limit of the preview's slowing [m/s^3]")
      ->transform(qpath::apps::within(1e-3, 1e6, "m/s^3"))
      ->capture_default_str()
      ->needs(preview);
  app.add_option("--preview-margin", o.preview_config.margin,
                 "Relative margin the preview keeps on every limit (0.1: at most 90 % of each)")
      ->transform(qpath::apps::within(0.0, qpath::kMaxMargin))
      ->capture_default_str()
      ->needs(preview);
  app.add_flag("-q,--quiet", o.quiet, "No summary and no progress on stderr");
  qpath::apps::SweepRequest& w = o.sweep;
  app.add_option(
      "--sweep", w.axes,
      "Fly the product of the swept values, one flight each, in parallel; -o gets one "
      "row per flight (columns: qpath/io/csv/sweep_csv.hpp). NAME=VALUES: "
      "speed=A:B:STEP or V,V,.. [m/s]; seed=A:B or S,S,.. (the turbulence's); "
      "pch=on,off; vehicle=FILE,FILE,..; turbulence=A:B:STEP or SIGMA,.. [m/s]; "
      "gust=t0:d:N,E,D;...|none; wind=N,E,D;... [m/s], each value once (numbers, winds and "
      "gusts by value, vehicles by file). Repeatable; the last varies fastest");
  app.add_option("--jobs,-j", w.jobs, "Threads for a sweep (0: every core)")
      ->check(qpath::apps::count_within(0, qpath::sim::kMaxSweepThreads))
      ->capture_default_str();
  app.add_option("--shard", w.shard,
                 "Fly only the I-th of N contiguous slices of the sweep, I from 0 (\"I/N\"): the "
                 "N tables, concatenated without their repeated headers, are the whole sweep's "
                 "(share/cluster/merge-sweep)")
      ->check(CLI::Validator(
          [](std::string& text) { return text.empty() ? "expected I/N, got ''" : std::string(); },
          "I/N"));
  app.add_option("--log-dir", w.log_dir,
                 "With --sweep: also write each flight's log into this folder, "
                 "flight_NNNN.csv (or .mcap with --format mcap), synced once at the end")
      ->check(qpath::apps::non_empty_name());
  app.add_option("--envelope", w.envelope,
                 "With --sweep or --envelope-of: write the flight envelope here (CSV: per "
                 "vehicle, PCH and speed, the median, 95th percentile and max of the max "
                 "cross-track over the other values, and v_max)")
      ->check(qpath::apps::non_empty_name());
  app.add_option("--envelope-of", w.envelope_of,
                 "Take the envelope of this sweep table (e.g. merged shards) instead of flying; "
                 "no path argument then; '-' = stdin")
      ->check(qpath::apps::non_empty_name());
  app.add_option("--plot", w.plot_dir,
                 "With --sweep or --envelope-of: draw the envelope into this folder with "
                 "gnuplot: NAME_envelope.png and .svg, and NAME_envelope.csv, the envelope they "
                 "are drawn from; with several vehicles one of each per vehicle, "
                 "NAME_envelope_VEHICLE.* (the vehicle file's name)")
      ->check(qpath::apps::non_empty_name());
}

// Whether the run writes logs: -o or --output-off for one flight, --log-dir for a sweep.
bool writes_logs(const Options& o) {
  if (!o.sweep.axes.empty()) return !o.sweep.log_dir.empty();
  return !o.output.empty() || !o.output_off.empty();
}

qpath::sim::SimConfig make_config(const Options& o) {
  qpath::sim::SimConfig c;
  if (o.speed_mps) c.speed = qpath::sim::ConstantSpeed{*o.speed_mps};
  if (!o.profile_in.empty()) c.speed = qpath::load_speed_profile(o.profile_in);
  if (o.speed_steps) c.speed = qpath::sim::parse_speed_steps(*o.speed_steps);
  c.pch = o.pch == "on";
  if (o.wind) c.wind.constant_N_mps = qpath::sim::parse_wind_vector(*o.wind, "--wind");
  for (const std::string& g : o.gusts) c.wind.gusts.push_back(qpath::sim::parse_gust(g));
  if (o.turbulence) c.wind.turbulence = qpath::sim::parse_turbulence(*o.turbulence, o.seed);
  c.laps = o.laps;
  c.yaw.mode = *qpath::sim::parse_yaw_mode(o.yaw);
  // (Without a log the log rate means nothing: the plant rate, which divides itself.)
  c.log_rate_hz = writes_logs(o) ? o.log_rate_hz : o.plant_rate_hz;
  c.plant_rate_hz = o.plant_rate_hz;
  c.control_rate_hz = o.control_rate_hz;
  c.reference.omega_v_radps = o.omega_v_radps;
  c.duration_s = o.duration_s;
  c.max_duration_s = o.max_duration_s;
  c.limit_thrust_rate = o.limit_thrust_rate;
  c.hedging = qpath::sim::parse_hedging(o.hedge);
  c.hedging.gain = o.hedge_gain;
  if (o.two_sided) c.reference.hedge_bounds = qpath::sim::HedgeBounds::forward;
  c.wind_estimator = o.wind_estimator == "on";
  return o.paper_loop ? qpath::sim::paper_loop_config(c) : c;
}

// How far a flight is, from a sample: laps and arclength flown, or time of a fixed duration.
double flight_fraction(const qpath::sim::SimSample& s, const qpath::Path& path,
                       const qpath::sim::SimConfig& config) {
  if (config.duration_s) return s.t_s / *config.duration_s;
  const int laps = path.closed ? config.laps : 1;
  return (s.lap + s.l_m / std::max(path.length_m(), 1e-9)) / laps;
}

// What the flight is commanded to fly, for the summary's first line (a profile's time: a lap's).
std::string describe_command(const Options& o, const qpath::sim::SimConfig& config,
                             const qpath::Path& path) {
  if (o.speed_steps) return fmt::format("speed steps {} [s:m/s]", *o.speed_steps);
  if (const auto* p = std::get_if<qpath::SpeedProfile>(&config.speed)) {
    return qpath::apps::profile_label(o.profile_in, *p, path);
  }
  return fmt::format("constant speed {:g} m/s",
                     std::get<qpath::sim::ConstantSpeed>(config.speed).speed_mps);
}

// The command and, with --preview, the range of its speed limit.
std::string describe_speed(const Options& o, const qpath::sim::SimConfig& config,
                           const qpath::Path& path) {
  if (!config.speed_limit) return describe_command(o, config, path);
  const std::vector<double>& v = config.speed_limit->speed_mps;
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return fmt::format("{}, previewed: at most {:.3f} to {:.3f} m/s along the path",
                     describe_command(o, config, path), *lo, *hi);
}

// One flight, logged into out when there is one (committed by the caller with the others).
qpath::sim::SimSummary fly(const qpath::Path& path, const qpath::Vehicle& vehicle,
                           const qpath::sim::SimConfig& config, qpath::OutputFile* out,
                           const Options& o) {
  const qpath::apps::FormatOptions& format = o.format;
  qpath::apps::Progress progress(config.pch ? "pathsim" : "pathsim (no PCH)", !o.quiet);
  const auto show = [&](const qpath::sim::SimSample& s) {
    progress.update(flight_fraction(s, path, config));
  };
  if (!out) return qpath::sim::simulate(path, vehicle, config, show);
  qpath::SimLogFormat log;
  if (qpath::apps::resolve_format(format, out->path()) == qpath::apps::Format::kMcap) {
    log.mcap = qpath::apps::mcap_options(format);
  }
  return qpath::simulate_with_log(path, vehicle, config, *out, log, show);
}

// Refuses the sweep flags without a sweep, and the single flight's flags with one.
void check_sweep_flags(const CLI::App& app, const Options& o) {
  const qpath::apps::SweepRequest& w = o.sweep;
  const bool sweep = !w.axes.empty();
  if (!sweep && !w.envelope_of.empty()) return;  // (refuse_unused_flags refused the rest)
  if (o.path.empty()) throw qpath::InputError("a path is required (see --help)");
  qpath::apps::refuse_unless(app, sweep, {"--shard", "--log-dir", "--envelope", "--plot", "--jobs"},
                             "is only meaningful with --sweep");
  if (!sweep) return;
  if (!w.envelope_of.empty()) {
    throw qpath::InputError("--envelope-of reads a table instead of flying; not with --sweep");
  }
  if (o.compare || !o.output_off.empty()) {
    throw qpath::InputError(fmt::format(
        "{} is for a single flight; in a sweep, use --sweep pch=on,off (and --log-dir for logs)",
        o.compare ? "--compare" : "--output-off"));
  }
  // An axis replaces its flag: both at once would leave one silently unused.
  using qpath::sim::SweepKind;
  std::vector<qpath::sim::GivenSetting> given;
  for (const auto& [kind, flag, is_given] :
       {std::tuple{SweepKind::speed, "--speed, --profile-in or --speed-steps",
                   o.speed_mps || !o.profile_in.empty() || o.speed_steps},
        {SweepKind::gust, "--gust", !o.gusts.empty()},
        {SweepKind::wind, "--wind", o.wind.has_value()},
        {SweepKind::pch, "--pch", app.count("--pch") > 0},
        {SweepKind::seed, "--seed", app.count("--seed") > 0}}) {
    if (is_given) given.push_back({kind, flag});
  }
  qpath::sim::refuse_replaced_settings(qpath::sim::parse_sweep(w.axes), given);
}

// Refuses the flags this run would ignore (check_sweep_flags refuses the sweep's own).
void refuse_unused_flags(const CLI::App& app, const Options& o) {
  using qpath::apps::refuse_unless;
  const qpath::apps::SweepRequest& w = o.sweep;
  const bool sweep = !w.axes.empty();
  if (!sweep && !w.envelope_of.empty()) {
    if (!o.path.empty()) throw qpath::InputError("--envelope-of takes no path; it reads a table");
    qpath::apps::refuse_all_but(
        app, {"--envelope-of", "--envelope", "--plot", "--quiet"},
        "is not used by --envelope-of, which reads a sweep table instead of flying; only "
        "--envelope, --plot and -q go with it");
    return;
  }
  refuse_unless(app, !o.compare, {"--pch"},
                "is set by --compare, which flies with PCH on and then off");
  refuse_unless(app, o.pch != "off", {"--hedge", "--hedge-gain", "--two-sided-hedging"},
                "shapes pseudo control hedging, which --pch off turns off");
  refuse_unless(app, o.turbulence || qpath::apps::sweeps(w, "turbulence"), {"--seed"},
                "seeds the turbulence; expected --turbulence or --sweep turbulence=...");
  const bool logs = writes_logs(o);
  const char* log_flags = sweep ? "--log-dir DIR" : "-o FILE (or --output-off with --compare)";
  refuse_unless(app, logs, {"--log-rate"},
                fmt::format("sets a log's rows per second; expected {}", log_flags));
  using qpath::apps::Format;
  using qpath::apps::resolve_format;
  const auto mcap = [&o](const std::string& out) {
    return !out.empty() && resolve_format(o.format, out) == Format::kMcap;
  };
  const bool mcap_logs =
      sweep ? logs && o.format.format == "mcap" : mcap(o.output) || mcap(o.output_off);
  qpath::apps::refuse_unused_format_flags(
      app, logs, mcap_logs, log_flags,
      sweep ? "--log-dir DIR with --format mcap"
            : "-o FILE (or --output-off) ending in .mcap, or --format mcap");
}

int run(const CLI::App& app, const Options& o) {
  check_sweep_flags(app, o);
  if (!o.sweep.envelope_of.empty()) {
    qpath::apps::SweepRequest request = o.sweep;
    request.quiet = o.quiet;
    return qpath::apps::run_envelope_of(request);
  }
  if (!o.output_off.empty() && !o.compare) {
    throw qpath::InputError("--output-off is only meaningful with --compare");
  }
  std::vector<std::pair<std::string, std::string>> inputs{
      {"PATH", o.path}, {"--vehicle", o.vehicle}, {"--profile-in", o.profile_in}};
  for (const std::string& text : o.sweep.axes) {  // (vehicle=a.yaml,-,... names files too)
    const qpath::sim::SweepAxis axis = qpath::sim::parse_sweep_axis(text);
    if (axis.kind != qpath::sim::SweepKind::vehicle) continue;
    for (const std::string& file : axis.texts) inputs.push_back({"--sweep vehicle=", file});
  }
  qpath::apps::check_one_dash(inputs, "standard input");
  const qpath::Path path = qpath::load_path_input(o.path);
  qpath::apps::check_one_dash({{"-o", o.output}, {"--output-off", o.output_off}},
                              "standard output");
  const qpath::Vehicle vehicle = qpath::apps::vehicle_or_default(o.vehicle);
  qpath::sim::SimConfig config = make_config(o);
  if (!o.quiet && qpath::sampled_coarser_than_checks(path)) {
    qpath::apps::message(
        "pathsim: note: the path is sampled every {:g} m; between its samples the reference and "
        "the cross-track are extrapolated from the nearest one (a path sampled every {:g} m "
        "resolves its curvature filter)\n",
        path.step_m, qpath::kResolveStepMax_m);
  }
  // A flight's settings are refused before the notes on them (a sweep's, flight by flight).
  if (o.sweep.axes.empty()) qpath::sim::check_config(config, vehicle, path);
  if (const auto* p = std::get_if<qpath::SpeedProfile>(&config.speed); p && !o.quiet) {
    for (const std::string& note :
         {qpath::profile_coverage_note(*p, path), qpath::plan_mismatch_note(*p),
          qpath::sim::profile_end_note(*p, config.reference.omega_v_radps)}) {
      if (!note.empty()) qpath::apps::message("pathsim: note: {}\n", note);
    }
  }
  if (!o.sweep.axes.empty()) {
    // A turbulence axis without --turbulence flies the default turbulence at its sigmas, with
    // --seed's seed.
    config = qpath::sim::sweep_base(qpath::sim::parse_sweep(o.sweep.axes), config, o.seed);
    qpath::apps::SweepRequest request = o.sweep;
    request.output = o.output;
    request.quiet = o.quiet;
    if (o.preview) request.preview = o.preview_config;
    request.flags_digest = qpath::apps::sweep_flags_digest(app);
    return qpath::apps::run_sweep_command(request, path, o.path, o.vehicle, vehicle, config,
                                          o.format);
  }
  if (o.preview) {
    config.speed_limit =
        std::make_shared<const qpath::SpeedProfile>(qpath::sim::preview_speed_limit(
            path, vehicle, o.preview_config, qpath::sim::fastest_commanded_speed(config.speed)));
  }
  qpath::sim::check_config(config, vehicle, path);
  const std::string& name = path.name;
  // Every output is opened before the first flight and committed after the last, so that a
  // failure (a missing folder for --output-off, a full disk) changes none of them.
  qpath::refuse_overwriting_inputs({o.output, o.output_off}, {o.path, o.vehicle, o.profile_in});
  std::optional<qpath::OutputFile> out, out_off;
  if (!o.output.empty()) out.emplace(o.output);
  if (!o.output_off.empty()) out_off.emplace(o.output_off);
  const auto log = [](std::optional<qpath::OutputFile>& f) { return qpath::opened(f); };
  if (!o.quiet) {
    qpath::apps::message(
        "pathsim: {} ({:.2f} m{}), vehicle {}, {}\n", name, path.length_m(),
        path.closed ? fmt::format(", closed, {} lap{}", config.laps, config.laps == 1 ? "" : "s")
                    : "",
        qpath::apps::vehicle_label(o.vehicle, vehicle), describe_speed(o, config, path));
  }
  const auto* profile = std::get_if<qpath::SpeedProfile>(&config.speed);
  if (!o.quiet && profile && !profile->planned() && !o.preview) {
    qpath::apps::message(
        "pathsim: note: the profile plans no acceleration and jerk, so eq 18 follows it about "
        "{:.3g} s late (2 / --omega-v); plan it with pathcheck --jerk-max, or add --preview\n",
        2.0 / config.reference.omega_v_radps);
  }
  // A fixed --duration only has to fly without a stop; otherwise the vehicle has to get there.
  const auto flown = [&](const qpath::sim::SimSummary& s) {
    return s.stopped.empty() && (config.duration_s || s.reached_end);
  };
  if (o.compare) {
    config.pch = true;
    const auto on = fly(path, vehicle, config, log(out), o);
    config.pch = false;
    const auto off = fly(path, vehicle, config, log(out_off), o);
    qpath::commit_together({qpath::opened(out), qpath::opened(out_off)});
    if (!o.quiet) qpath::apps::message("{}", qpath::sim::format_sim_comparison(on, off, name));
    return flown(on) && flown(off) ? qpath::apps::kOk : qpath::apps::kInfeasible;
  }
  const auto summary = fly(path, vehicle, config, log(out), o);
  if (out) out->commit();
  if (!o.quiet) qpath::apps::message("{}", qpath::sim::format_sim_summary(summary, name));
  return flown(summary) ? qpath::apps::kOk : qpath::apps::kInfeasible;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"", "pathsim"};
  Options options;
  setup(app, options);
  return qpath::apps::tool_main(
      app, argc, argv,
      [&] {
        refuse_unused_flags(app, options);
        return run(app, options);
      },
      "fewer flights per run need less: fewer --sweep values or --shard I/N; so does a coarser "
      "or shorter path");
}
