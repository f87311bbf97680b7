// pathcheck: can a vehicle fly a path? Requirements (thrust, tilt rate, thrust rate) along the
// path at a constant speed or a speed profile, the maximum design velocity (feasible speed
// intervals) and a flyable maximum-speed profile.
#include <algorithm>
#include <functional>
#include <optional>
#include <string>

#include "../common/flag_checks.hpp"
#include "../common/inputs.hpp"
#include "../common/messages.hpp"
#include "../common/output_format.hpp"
#include "../common/tool_main.hpp"
#include "../common/unused_flags.hpp"
#include "qpath/feasibility/design_velocity.hpp"
#include "qpath/feasibility/feasibility.hpp"
#include "qpath/feasibility/speed_profile.hpp"
#include "qpath/feasibility/streamed_check.hpp"
#include "qpath/flight/mission.hpp"
#include "qpath/flight/trajectory.hpp"
#include "qpath/io/csv/feasibility_csv.hpp"
#include "qpath/io/csv/trajectory_csv.hpp"
#include "qpath/io/mcap/feasibility_mcap.hpp"
#include "qpath/io/mcap/trajectory_ros2.hpp"
#include "qpath/io/mission_qgc.hpp"
#include "qpath/io/path_input.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/io/yaml/vehicle_yaml.hpp"
#include "qpath/path/path_generator.hpp"
#include "qpath/path/path_solver.hpp"

namespace {

struct Options {
  std::string input = "-";
  std::string vehicle;
  std::optional<double> speed_mps;
  std::string profile_in;
  bool vmax = false;
  std::string profile_out;
  double accel_max_mps2 = qpath::SpeedProfileOptions{}.accel_max_mps2;
  std::optional<double> start_speed_mps;
  std::optional<double> end_speed_mps;
  std::optional<double> jerk_max_mps3;
  std::string output;
  std::string trajectory;
  bool write_infeasible = false;
  double rate_hz = qpath::TrajectoryOptions{}.rate_hz;
  std::string yaw = "zero";
  std::string trajectory_format = "auto";
  std::optional<std::string> origin;  // (given empty: an error, not "none")
  std::string mission_projection = "wgs84";
  qpath::MissionOptions mission;
  double speed_step_mps = 0.5;
  double margin = 0.0;
  double speed_max_mps = qpath::DesignVelocityOptions{}.speed_max_mps;
  std::optional<double> step_m;
  std::size_t worst = 10;
  bool verbose = false;
  bool quiet = false;
  qpath::apps::FormatOptions format;
};

void setup(CLI::App& app, Options& o) {
  app.description(
      "Check a path against a vehicle's limits: the thrust delta_T, the tilt rate and the\n"
      "thrust rate that flying it needs (paper eq 5, 8, 12-15), at --margin (default 0).\n"
      "The input is a path script (YAML, compiled on the fly) or a path CSV from pathc.\n\n"
      "Examples:\n"
      "  pathcheck paths/race_track.yaml --vehicle share/vehicles/hummingbird.yaml --speed 8\n"
      "  pathcheck race_track.csv --vehicle share/vehicles/racer.yaml --vmax\n"
      "  pathcheck paths/race_track.yaml --profile-out prof.csv --accel-max 3 --start-speed 0\n"
      "  pathcheck paths/race_track.yaml --profile-out p.csv --start-speed 0 --end-speed 0 "
      "--jerk-max 4\n"
      "  pathcheck P.yaml --profile-out - | pathsim P.yaml --profile-in -   (fly the profile)\n"
      "  pathc paths/race_track.yaml | pathcheck - --vehicle V.yaml --speed 8 -o req.csv\n"
      "  pathcheck paths/race_track.yaml --speed 8 --trajectory traj.csv --rate 50 --yaw align\n"
      "  pathcheck paths/race_track.yaml --speed 8 --trajectory lap.plan --origin "
      "47.3977,8.5456,488\n\n"
      "Exit codes: 0 feasible, 1 infeasible, 2 usage or input error, 3 internal error.");
  app.add_option("path", o.input,
                 "Path script (.yaml) or path CSV (.csv, or detected by its header); '-' reads "
                 "standard input")
      ->required();
  qpath::apps::add_vehicle_option(app, o.vehicle, "the vehicle to check against");
  auto* speed = app.add_option("--speed", o.speed_mps, "Check at this constant speed [m/s]")
                    ->transform(qpath::apps::within(0.0, 1e3, "m/s"));
  auto* profile_in =
      app.add_option("--profile-in", o.profile_in,
                     "Check with this speed profile (CSV with columns l_m,speed_mps, e.g. from "
                     "--profile-out; '-' = stdin)")
          ->check(qpath::apps::input_file());
  speed->excludes(profile_in);
  app.add_flag("--vmax", o.vmax,
               "Maximum design velocity: feasible constant-speed intervals of the path and of "
               "each command, with the limit that binds");
  app.add_option("--profile-out,--profile", o.profile_out,
                 "Write the maximum speed vs arclength (CSV l_m,speed_mps; '-' = stdout), "
                 "with the tangential acceleration limit --accel-max; pathsim --profile-in "
                 "flies it")
      ->check(qpath::apps::non_empty_name());
  app.add_option("--accel-max", o.accel_max_mps2,
                 "Tangential acceleration limit of --profile-out [m/s^2]")
      ->transform(
          qpath::apps::within(qpath::kMinProfileAccelMps2, qpath::kMaxProfileAccelMps2, "m/s^2"))
      ->capture_default_str();
  app.add_option("--jerk-max", o.jerk_max_mps3,
                 "Jerk limit of --profile-out (third order: a profile from hover starts moving, "
                 "and the CSV gets its planned accel_mps2 and jerk_mps3, which pathsim follows) "
                 "[m/s^3], at least --accel-max / 50 s (an averaging window of at most 100 s); "
                 "default none")
      ->transform(qpath::apps::within(qpath::kMinJerkMps3, qpath::kMaxJerkMps3, "m/s^3"));
  app.add_option("--start-speed", o.start_speed_mps,
                 "Speed at l = 0 for --profile-out (e.g. 0 from hover), met (0 exactly, others to "
                 "1e-9 relative; beyond the limits there: an error) [m/s]; default free")
      ->transform(qpath::apps::within(0.0, qpath::kMaxSpeedMps, "m/s"));
  app.add_option("--end-speed", o.end_speed_mps,
                 "Speed at the end for --profile-out (e.g. 0 to end in hover), met (0 exactly, "
                 "others to 1e-9 relative; beyond the limits there: an error) [m/s]; default free")
      ->transform(qpath::apps::within(0.0, qpath::kMaxSpeedMps, "m/s"));
  app.add_option("-o,--output", o.output,
                 "Write per-sample requirements and margins (CSV, or MCAP for .mcap) of the "
                 "speed or profile checked ('-' = stdout)")
      ->check(qpath::apps::non_empty_name());
  app.add_option("--trajectory", o.trajectory,
                 "Write the path as a function of time (CSV: t, position, velocity, acceleration, "
                 "jerk in NED; yaw, attitude quaternion, normalized thrust and body rates, the "
                 "flatness feed-forward) for the motion checked: --speed, --profile-in or the "
                 "computed --profile-out ('-' = stdout); FILE.mcap: a ROS 2 bag of it; "
                 "FILE.plan or FILE.waypoints: a QGroundControl mission of it (with --origin)")
      ->check(qpath::apps::non_empty_name());
  app.add_flag("--write-infeasible", o.write_infeasible,
               "Write --trajectory even where this run is INFEASIBLE (exit 1 still), for "
               "inspection, never to fly. Without it an INFEASIBLE run writes no trajectory or "
               "mission and keeps the file already there");
  app.add_option("--rate", o.rate_hz, "Samples per second of --trajectory [Hz]")
      ->transform(
          qpath::apps::within(qpath::kMinTrajectoryRateHz, qpath::kMaxTrajectoryRateHz, "Hz"))
      ->capture_default_str();
  app.add_option(
         "--yaw", o.yaw,
         "Yaw of --trajectory: zero (body x from the start's direction, body yaw rate r = 0: "
         "not a fixed heading, which turns where the body tilts) or align (body x with "
         "the path), as pathsim's")
      ->check(CLI::IsMember({"zero", "align"}))
      ->capture_default_str();
  app.add_option("--trajectory-format", o.trajectory_format,
                 "Format of --trajectory: csv, ros2 (a ROS 2 bag: MCAP with CDR messages), plan "
                 "(QGroundControl mission, JSON), waypoints (QGC WPL 110, ArduPilot), or auto: "
                 "by the file's extension (.mcap, .plan, .waypoints; else csv)")
      ->check(CLI::IsMember({"auto", "csv", "ros2", "plan", "waypoints"}))
      ->capture_default_str();
  app.add_option("--origin", o.origin,
                 "Geodetic origin of local NED for a mission: LAT,LON,ALT (WGS-84 deg, deg; the "
                 "home altitude in m), e.g. 47.3977,8.5456,488");
  app.add_option("--mission-projection", o.mission_projection,
                 "How a mission's NED becomes lat/lon: wgs84 (exact on the ellipsoid) or px4 "
                 "(PX4's own projection, a 6371 km sphere: PX4 maps it back onto the local NED "
                 "of the offboard setpoints exactly; wgs84's lands 2.1 m off at 1 km)")
      ->check(CLI::IsMember({"wgs84", "px4"}))
      ->capture_default_str();
  app.add_option("--waypoint-spacing", o.mission.spacing_m, "Longest leg of a mission [m]")
      ->transform(qpath::apps::within(1e-3, 1e6, "m"))
      ->capture_default_str();
  app.add_option("--chord-tolerance", o.mission.chord_tolerance_m,
                 "Largest distance of the path from a mission's legs [m]")
      ->transform(qpath::apps::within(1e-4, 1e3, "m"))
      ->capture_default_str();
  app.add_option("--speed-step", o.speed_step_mps,
                 "A mission changes speed where a leg's differs by this much [m/s]")
      ->transform(qpath::apps::within(0.0, 1e3, "m/s"))
      ->capture_default_str();
  qpath::apps::add_format_options(app, o.format);
  qpath::apps::add_margin_option(app, o.margin, "in the check, --vmax and --profile-out");
  app.add_option("--speed-max", o.speed_max_mps,
                 "Largest speed searched by --vmax and --profile-out [m/s]")
      ->transform(qpath::apps::within(qpath::kMinSpeedCapMps, qpath::kMaxSpeedMps, "m/s"))
      ->capture_default_str();
  app.add_option("--step", o.step_m, "Sample spacing when compiling a script [m]")
      ->transform(qpath::apps::within(qpath::kMinStepM, qpath::kMaxStepM, "m"));
  app.add_option("--worst", o.worst, "Number of worst places to list")
      ->check(qpath::apps::count_within(0, 1000000))
      ->capture_default_str();
  app.add_flag("-v,--verbose", o.verbose, "Print the Ceres solver's report on stderr");
  app.add_flag("-q,--quiet", o.quiet,
               "No report on stderr: the exit code says feasible (0) or not (1); errors are "
               "still printed");
}

// The format of --trajectory: as given, or by the file's extension.
std::string resolved_trajectory_format(const Options& o) {
  if (o.trajectory_format != "auto") return o.trajectory_format;
  using qpath::apps::has_extension;
  if (has_extension(o.trajectory, ".mcap")) return "ros2";
  if (has_extension(o.trajectory, ".plan")) return "plan";
  if (has_extension(o.trajectory, ".waypoints")) return "waypoints";
  return "csv";
}

// Whether a check runs: at --speed, along --profile-in, or along --profile-out's profile for -o.
bool runs_check(const Options& o) {
  return o.speed_mps || !o.profile_in.empty() || (!o.output.empty() && !o.profile_out.empty());
}

// Refuses the flags this run would ignore.
void refuse_unused_flags(const CLI::App& app, const Options& o) {
  using qpath::apps::refuse_unless;
  refuse_unless(app, !o.profile_out.empty(),
                {"--accel-max", "--jerk-max", "--start-speed", "--end-speed"},
                "shapes the speed profile; expected --profile-out FILE");
  refuse_unless(app, !o.profile_out.empty() || o.vmax, {"--speed-max"},
                "caps the speed profile and the design velocity; expected --profile-out FILE "
                "or --vmax");
  refuse_unless(app, o.vmax, {"--verbose"},
                "prints the design velocity's solver report; expected --vmax");
  // (A jerk-limited plan is checked too, and its worst places listed where it falls short.)
  refuse_unless(app, runs_check(o) || (!o.profile_out.empty() && o.jerk_max_mps3), {"--worst"},
                "lists the worst places of a check; expected --speed, --profile-in, --profile-out "
                "with --jerk-max, or -o with --profile-out");
  refuse_unless(app, !o.quiet, {"--worst"}, "lists the worst places in the report, which -q drops");
  const bool trajectory = !o.trajectory.empty();
  const std::string format = resolved_trajectory_format(o);
  const bool mission = trajectory && (format == "plan" || format == "waypoints");
  refuse_unless(app, trajectory, {"--trajectory-format", "--write-infeasible"},
                "expected --trajectory FILE");
  refuse_unless(app, trajectory && !mission, {"--rate", "--yaw"},
                "shapes a sampled trajectory (CSV or ROS 2 bag); expected --trajectory FILE.csv "
                "or FILE.mcap (a mission's waypoints carry neither)");
  refuse_unless(app, mission,
                {"--waypoint-spacing", "--chord-tolerance", "--speed-step", "--mission-projection"},
                "shapes a mission; expected --trajectory FILE.plan or FILE.waypoints");
  const bool bag = trajectory && format == "ros2";
  using qpath::apps::Format;
  const bool mcap_requirements =
      !o.output.empty() && qpath::apps::resolve_format(o.format, o.output) == Format::kMcap;
  refuse_unless(app, !bag || mcap_requirements || o.format.encoding != "json", {"--encoding"},
                "json: a ROS 2 bag (--trajectory FILE.mcap) is CDR always; expected cdr, or -o "
                "FILE.mcap for the requirements in JSON");
  qpath::apps::refuse_unused_format_flags(
      app, !o.output.empty(), mcap_requirements || bag, "-o FILE (the requirements)",
      "-o FILE ending in .mcap or --format mcap, or --trajectory FILE.mcap (a ROS 2 bag)");
}

// The options of --profile-out's speed profile.
qpath::SpeedProfileOptions profile_options(const Options& o) {
  qpath::SpeedProfileOptions options;
  options.accel_max_mps2 = o.accel_max_mps2;
  options.margin = o.margin;
  options.speed_max_mps = o.speed_max_mps;
  options.start_speed_mps = o.start_speed_mps;
  options.end_speed_mps = o.end_speed_mps;
  options.jerk_max_mps3 = o.jerk_max_mps3;
  return options;
}

int run(const Options& o) {
  // (Ranges across flags, the jerk limit's window: refused before any input is read.)
  if (!o.profile_out.empty()) qpath::validate_speed_profile_options(profile_options(o));
  if (!o.speed_mps && o.profile_in.empty() && !o.vmax && o.profile_out.empty()) {
    throw qpath::InputError("nothing to do: give --speed, --profile-in, --vmax or --profile-out");
  }
  if (!o.output.empty() && !o.speed_mps && o.profile_in.empty() && o.profile_out.empty()) {
    throw qpath::InputError("-o needs a motion to check: --speed, --profile-in or --profile-out");
  }
  if (!o.trajectory.empty() && !o.speed_mps && o.profile_in.empty() && o.profile_out.empty()) {
    throw qpath::InputError("--trajectory needs a motion: --speed, --profile-in or --profile-out");
  }
  qpath::apps::check_one_dash(
      {{"PATH", o.input}, {"--vehicle", o.vehicle}, {"--profile-in", o.profile_in}},
      "standard input");
  qpath::apps::check_one_dash(
      {{"-o", o.output}, {"--profile-out", o.profile_out}, {"--trajectory", o.trajectory}},
      "standard output");
  const std::string trajectory_format = resolved_trajectory_format(o);
  if (trajectory_format == "ros2" && !o.trajectory.empty()) {
    // (A ROS 2 bag is MCAP: refused to a terminal as -o's MCAP is.)
    qpath::apps::FormatOptions bag;
    bag.format = "mcap";
    qpath::apps::resolve_format(bag, o.trajectory, "--trajectory");
  }
  std::optional<qpath::GeodeticOrigin> origin;
  if (o.origin) origin = qpath::parse_geodetic_origin(*o.origin);
  const bool mission = trajectory_format == "plan" || trajectory_format == "waypoints";
  if (origin && (!mission || o.trajectory.empty())) {
    throw qpath::InputError(
        "--origin places a mission; expected it with --trajectory FILE.plan or FILE.waypoints");
  }
  if (mission && !o.trajectory.empty() && !origin) {
    throw qpath::InputError(fmt::format(
        "--trajectory {} (a mission) needs --origin LAT,LON,ALT: where local NED (0, 0, 0) is",
        o.trajectory));
  }
  if (mission && !o.trajectory.empty() && o.mission.spacing_m < qpath::kMissionAcceptanceRadius_m) {
    throw qpath::InputError(fmt::format(
        "--waypoint-spacing {:g}: expected at least the waypoints' acceptance radius, {:g} m (a "
        "shorter leg's waypoint is reached before the leg is flown)",
        o.mission.spacing_m, qpath::kMissionAcceptanceRadius_m));
  }
  const qpath::Vehicle vehicle = qpath::apps::vehicle_or_default(o.vehicle);
  qpath::GenerateOptions generate;
  generate.step_m = o.step_m;
  qpath::PathInput input = qpath::read_path_input(o.input);
  if (!input.script && o.step_m) {
    throw qpath::InputError(
        fmt::format("--step spaces the samples of a script; {} is a path CSV with its own samples",
                    o.input == "-" ? "<stdin>" : o.input));
  }
  // Outputs are opened first and committed together at the end: a failure changes none of them.
  qpath::refuse_overwriting_inputs({o.output, o.profile_out, o.trajectory},
                                   {o.input, o.vehicle, o.profile_in});
  std::optional<qpath::OutputFile> profile_file, requirements_file, trajectory_file;
  if (!o.profile_out.empty()) profile_file.emplace(o.profile_out);
  if (!o.output.empty()) requirements_file.emplace(o.output);
  if (!o.trajectory.empty()) trajectory_file.emplace(o.trajectory);
  // A check of a script at one constant speed needs one sample at a time: its path is streamed,
  // never held whole (pathcheck's memory does not grow with it). The rest takes the whole path,
  // and so does a CSV -o to standard output, a FIFO or a device: a script that fails half-way
  // would have sent half the requirements to a reader.
  const bool stream =
      input.script && o.speed_mps && !o.vmax && o.profile_out.empty() && o.profile_in.empty() &&
      o.trajectory.empty() &&
      (o.output.empty() ||
       qpath::apps::resolve_format(o.format, o.output) != qpath::apps::Format::kMcap) &&
      qpath::apps::streams_safely(requirements_file ? &*requirements_file : nullptr);
  qpath::Path path = stream ? qpath::Path{} : qpath::path_of(std::move(input), generate);
  // Every input is read before the first line of the report, so a rejection is one line.
  std::optional<qpath::SpeedProfile> profile_in;
  std::string coverage_note, plan_note;  // (in the report, below)
  if (!o.profile_in.empty()) {
    profile_in = qpath::load_speed_profile(o.profile_in);
    coverage_note = qpath::profile_coverage_note(*profile_in, path);
    plan_note = qpath::plan_mismatch_note(*profile_in);
  }
  std::optional<qpath::CheckReport> streamed;
  if (stream) {
    qpath::CheckOptions options;
    options.margin = o.margin;
    options.keep_samples = false;
    // The requirements go to the CSV as they come.
    std::optional<qpath::RequirementsCsvWriter> csv;
    if (requirements_file) csv.emplace(*requirements_file);
    std::function<void(const qpath::Requirement&)> write;
    if (csv) write = [&csv](const qpath::Requirement& r) { csv->write(r); };
    qpath::StreamedCheck check =
        qpath::check_streamed(qpath::solved_script(*input.script, generate), generate, vehicle,
                              *o.speed_mps, options, write);
    if (csv) csv->finish();
    streamed = std::move(check.report);
    path = std::move(check.outline);
  }
  // The report is printed once every output is committed, so that a failure is the only line.
  std::string report_text;
  const auto say = [&report_text](const std::string& text) { report_text += text; };
  say(fmt::format("pathcheck: {} ({:.2f} m, {} command{}), vehicle {}\n", path.name,
                  path.length_m(), path.commands.size(), path.commands.size() == 1 ? "" : "s",
                  qpath::apps::vehicle_label(o.vehicle, vehicle)));
  for (const std::string* note : {&coverage_note, &plan_note}) {
    if (!note->empty()) say(fmt::format("  note: {}\n", *note));
  }
  int code = qpath::apps::kOk;

  if (o.vmax) {
    qpath::DesignVelocityOptions options;
    options.margin = o.margin;
    options.speed_max_mps = o.speed_max_mps;
    const qpath::DesignVelocityReport report = qpath::design_velocity(path, vehicle, options);
    say(qpath::format_design_velocity(report, path));
    if (o.verbose) {
      say(fmt::format(
          "  ceres: {} interval ends, {} iterations, {} bisection fallbacks\n  {}",
          report.solver.parameters, report.solver.iterations, report.solver.fallbacks,
          report.solver.brief_report.empty() ? "(no solve needed)\n" : report.solver.brief_report));
    }
    if (report.intervals.empty()) code = qpath::apps::kInfeasible;
  }

  std::optional<qpath::SpeedProfile> profile;
  std::optional<qpath::SpeedProfile> computed;  // by --profile-out
  std::string motion;
  if (!o.profile_out.empty()) {
    const qpath::SpeedProfileResult result =
        qpath::speed_profile(path, vehicle, profile_options(o));
    qpath::write_speed_profile_csv(result.profile, *profile_file);
    say(fmt::format(
        "speed profile (accel <= {:.3g} m/s^2{}, margin {:.3g} %): min {:.3f} m/s, time {:.3f} "
        "s (at the largest constant speed: {:.3f} s); written to {}\n",
        o.accel_max_mps2,
        o.jerk_max_mps3 ? fmt::format(", jerk <= {:.3g} m/s^3", *o.jerk_max_mps3) : "",
        100.0 * o.margin, result.min_speed_mps, result.lap_time_s, result.constant_speed_time_s,
        o.profile_out == "-" ? "<stdout>" : o.profile_out));
    // (A profile that stops only where it was asked to, at its ends, is flyable.)
    const bool stops_inside = [&] {
      const std::vector<double>& v = result.profile.speed_mps;
      return v.size() > 2 && *std::min_element(v.begin() + 1, v.end() - 1) <= 0.0;
    }();
    if (stops_inside || (!(result.min_speed_mps > 0.0) && !o.start_speed_mps && !o.end_speed_mps)) {
      // Where it first stops (past its start when that is asked to be at rest): it said nothing.
      const std::vector<double>& v = result.profile.speed_mps;
      const auto from = v.begin() + (o.start_speed_mps && v.size() > 2 ? 1 : 0);
      const auto stop = std::find_if(from, v.end(), [](double s) { return !(s > 0.0); });
      if (stop != v.end()) {
        say(fmt::format(
            "  INFEASIBLE: the profile stops at l = {:.2f} m, where no speed keeps every "
            "limit{}\n",
            result.profile.l_m[static_cast<std::size_t>(stop - v.begin())],
            o.margin > 0.0 ? fmt::format(" with the margin of {:.3g} %", 100.0 * o.margin) : ""));
      }
      code = qpath::apps::kInfeasible;
    }
    // (A path of two samples from rest to rest: both speeds 0, time inf, and it said nothing.)
    if (!stops_inside && !std::isfinite(result.lap_time_s)) {
      say(fmt::format("  the profile never reaches the end{}\n",
                      result.profile.speed_mps.size() == 2
                          ? ": from rest to rest over one sample interval it cannot move; "
                            "expected a path of at least three samples (longer, or a smaller "
                            "--step)"
                          : ""));
      code = qpath::apps::kInfeasible;
    }
    // A jerk-limited plan that falls short of the limits is written (for inspection), never as
    // if feasible: its check says where and why, exit 1 (the check below, if it runs on this
    // profile, is the same motion's and says it too).
    if (result.check && result.check->feasible && result.repair_rounds > 0) {
      say(fmt::format(
          "  the plan keeps the limits after {} round{} of lowering its speed and acceleration "
          "near the places short of them\n",
          result.repair_rounds, result.repair_rounds == 1 ? "" : "s"));
    }
    if (result.check && !result.check->feasible) {
      say(fmt::format(
          "  the plan falls short of the limits after {} rounds of lowering its speed and "
          "acceleration near the places short of them (feasibility need not be monotone in "
          "speed); written anyway, for inspection\n",
          result.repair_rounds));
      if (!runs_check(o) || o.speed_mps || !o.profile_in.empty()) {
        say(fmt::format("check of the speed profile's planned motion:\n{}",
                        qpath::format_check_report(*result.check, path, o.worst)));
      }
      code = qpath::apps::kInfeasible;
    }
    // A profile without a jerk limit switches its acceleration at once: flown exactly as
    // written its jerk can break the rate limits, which a check of it (--profile-in) shows.
    // Where this run does not check it, a note says so rather than nothing.
    if (!result.check && !runs_check(o) && !stops_inside) {
      const qpath::CheckReport as_flown = qpath::check_progression(
          path, vehicle, qpath::progression_along(path, result.profile), {o.margin, false});
      if (!as_flown.feasible && !as_flown.violations.empty()) {
        const qpath::WorstPlace& worst = as_flown.violations.front();
        // A trajectory flies it exactly as written, with no eq 18 to smooth it.
        if (!o.trajectory.empty()) code = qpath::apps::kInfeasible;
        say(fmt::format(
            "  note: without --jerk-max its acceleration switches at once; flown exactly as "
            "written (as --profile-in checks it) it is INFEASIBLE: {} over by {:.2f} % at l = "
            "{:.2f} m. pathsim's reference model (eq 18) smooths the switches; --jerk-max J "
            "plans a profile that keeps the limits as flown\n",
            qpath::limit_name(worst.limit), -100.0 * worst.margin, worst.l_m));
      }
    }
    computed = result.profile;
    if (!o.speed_mps && o.profile_in.empty()) {
      profile = result.profile;
      motion = "the speed profile above";
    }
  }
  if (!o.profile_in.empty()) {
    profile = profile_in;
    motion = qpath::apps::profile_label(o.profile_in, *profile_in, path);
  }

  if (runs_check(o)) {
    qpath::CheckOptions options;
    options.margin = o.margin;
    options.keep_samples = !o.output.empty();
    qpath::CheckReport report;
    if (streamed) {
      report = std::move(*streamed);  // (its requirements are written already)
      motion = fmt::format("constant speed {} m/s", *o.speed_mps);
    } else if (o.speed_mps) {
      report = qpath::check_constant_speed(path, vehicle, *o.speed_mps, options);
      motion = fmt::format("constant speed {} m/s", *o.speed_mps);
    } else {
      report = qpath::check_progression(path, vehicle, qpath::progression_along(path, *profile),
                                        options);
    }
    say(fmt::format("check at {}:\n{}", motion, qpath::format_check_report(report, path, o.worst)));
    if (requirements_file && !stream) {
      if (qpath::apps::resolve_format(o.format, o.output) == qpath::apps::Format::kMcap) {
        qpath::write_requirements_mcap(path, report, *requirements_file,
                                       qpath::apps::mcap_options(o.format));
      } else {
        qpath::write_requirements_csv(report, *requirements_file);
      }
    }
    if (!report.feasible) code = qpath::apps::kInfeasible;
  }
  // A trajectory or mission is handed to a vehicle: an INFEASIBLE run writes none (the file
  // already there stays), unless asked to, for inspection.
  if (trajectory_file && code == qpath::apps::kInfeasible && !o.write_infeasible) {
    say(fmt::format(
        "{}: NOT written to {}: this run is INFEASIBLE (above), and a vehicle "
        "would fly it; --write-infeasible writes it anyway, for inspection\n",
        mission ? "mission" : "trajectory", o.trajectory == "-" ? "<stdout>" : o.trajectory));
    trajectory_file.reset();  // (its temporary file removed; the target untouched)
  }
  if (trajectory_file) {
    const qpath::SpeedProfile flown = o.speed_mps
                                          ? qpath::constant_speed_profile(path, *o.speed_mps)
                                          : (profile_in ? *profile_in : *computed);
    const std::string where = o.trajectory == "-" ? "<stdout>" : o.trajectory;
    if (trajectory_format == "csv" || trajectory_format == "ros2") {
      qpath::TrajectoryOptions options;
      options.rate_hz = o.rate_hz;
      options.yaw = *qpath::sim::parse_yaw_mode(o.yaw);
      const std::vector<qpath::TrajectorySample> trajectory =
          qpath::time_parameterize(path, vehicle, flown, options);
      if (trajectory_format == "csv") {
        qpath::write_trajectory_csv(trajectory, *trajectory_file);
      } else {
        qpath::write_trajectory_ros2_bag(trajectory, qpath::apps::mcap_options(o.format),
                                         *trajectory_file);
      }
      say(fmt::format("trajectory{}: {} samples at {:g} Hz, {:.3f} s; written to {}\n{}",
                      trajectory_format == "ros2" ? " (ROS 2 bag)" : "", trajectory.size(),
                      o.rate_hz, trajectory.empty() ? 0.0 : trajectory.back().t_s, where,
                      qpath::format_align_note(trajectory)));
    } else {
      const std::vector<qpath::Waypoint> local = qpath::mission_waypoints(path, flown, o.mission);
      const std::vector<qpath::GeodeticWaypoint> waypoints =
          qpath::to_geodetic(local, *origin, qpath::parse_mission_projection(o.mission_projection));
      // (A takeoff below home is an error; waypoints below it later are flown, with a warning.)
      const std::vector<std::size_t> below = qpath::check_heights_above_home(waypoints);
      if (!below.empty()) {
        qpath::apps::message(
            "pathcheck: warning: {} of the mission's {} waypoints are below home (the lowest "
            "{:.3f} m, first at waypoint {}, l = {:.3f} m)\n",
            below.size(), waypoints.size(),
            std::min_element(waypoints.begin(), waypoints.end(),
                             [](const auto& a, const auto& b) { return a.height_m < b.height_m; })
                ->height_m,
            below.front(), local[below.front()].l_m);
      }
      std::size_t short_legs = 0;
      for (std::size_t i = 1; i < local.size(); ++i) {
        if ((local[i].r_N - local[i - 1].r_N).norm() < qpath::kMissionAcceptanceRadius_m) {
          ++short_legs;
        }
      }
      if (short_legs > 0) {
        qpath::apps::message(
            "pathcheck: warning: {} of the mission's legs are shorter than the {:g} m acceptance "
            "radius (the --chord-tolerance keeps them short in tight turns; a path shorter than "
            "that is one): their waypoints are reached before their legs are flown\n",
            short_legs, qpath::kMissionAcceptanceRadius_m);
      }
      const std::size_t after_takeoff = waypoints.empty() ? 0 : waypoints.size() - 1;
      if (trajectory_format == "plan") {
        qpath::write_qgc_plan(waypoints, *origin, o.speed_step_mps, *trajectory_file);
      } else {
        qpath::write_qgc_waypoints(waypoints, *origin, o.speed_step_mps, *trajectory_file);
      }
      say(fmt::format(
          "mission: a takeoff and {} waypoint{} (legs <= {:g} m, within {:g} m of the path), "
          "{:.3f} s at its set speeds (the trajectory: {:.3f} s); written to {}\n",
          after_takeoff, after_takeoff == 1 ? "" : "s", o.mission.spacing_m,
          o.mission.chord_tolerance_m, qpath::mission_time_s(local, o.speed_step_mps),
          qpath::flight_time_s(flown, path), where));
    }
  }
  qpath::commit_together({qpath::opened(profile_file), qpath::opened(requirements_file),
                          qpath::opened(trajectory_file)});
  if (!o.quiet) qpath::apps::message("{}", report_text);
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"", "pathcheck"};
  Options options;
  setup(app, options);
  return qpath::apps::tool_main(app, argc, argv, [&] {
    refuse_unused_flags(app, options);
    return run(options);
  });
}
