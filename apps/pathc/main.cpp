// pathc: compile a path script into a sampled, arclength-parameterized C3 path (CSV), interactively
// or every time the script is saved.
#include <filesystem>
#include <optional>
#include <string>

#include "../common/flag_checks.hpp"
#include "../common/inputs.hpp"
#include "../common/messages.hpp"
#include "../common/output_format.hpp"
#include "../common/plot.hpp"
#include "../common/tool_main.hpp"
#include "../common/unused_flags.hpp"
#include "interactive.hpp"
#include "qpath/feasibility/curvature_fit.hpp"
#include "qpath/feasibility/design_velocity.hpp"
#include "qpath/feasibility/feasibility.hpp"
#include "qpath/feasibility/path_design.hpp"
#include "qpath/io/csv/path_csv.hpp"
#include "qpath/io/mcap/path_mcap.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/io/yaml/vehicle_yaml.hpp"
#include "qpath/path/design_session.hpp"
#include "qpath/path/path_generator.hpp"
#include "qpath/path/path_summary.hpp"
#include "watch.hpp"

namespace {

struct Options {
  std::string script;
  std::string output;  //!< "" = not given: stdout, but none in --watch and --interactive
  std::optional<double> step_m;
  std::size_t max_samples = qpath::GenerateOptions{}.max_samples;
  bool quiet = false;
  bool no_output = false;
  bool interactive = false;
  bool watch = false;
  std::string vehicle;
  std::optional<double> speed_mps;
  std::string plot_dir;
  qpath::apps::FormatOptions format;
  double margin = qpath::FitOptions{}.margin;
  std::string fitted;
  std::string solved;
  bool verbose = false;
};

void setup(CLI::App& app, Options& o) {
  app.description(
      "Compile a path script (YAML turn commands) into a sampled path: desired curvature ->\n"
      "critically damped filter -> parallel-transport frame -> position. Writes one CSV row\n"
      "per sample (l_m, position, q_NF, T, N1, N2, curvatures and their derivatives) and a\n"
      "summary on stderr. The script format is in README.md (\"Script format\").\n\n"
      "Examples:\n"
      "  pathc paths/race_track.yaml -o race_track.csv\n"
      "  pathc paths/race_track.yaml -o race_track.mcap     (MCAP for Foxglove)\n"
      "  pathc paths/helix.yaml --step 0.05 | head\n"
      "  cat my.yaml | pathc - > my.csv\n"
      "  pathc paths/race_track.yaml --plot plots -o plots/race_track.csv\n"
      "  pathc paths/race_track.yaml --vehicle share/vehicles/hummingbird.yaml --speed 9 \\\n"
      "        --fitted race_track_9mps.yaml -o race_track_9mps.csv   (fit the turns)\n"
      "  pathc --interactive --vehicle share/vehicles/hummingbird.yaml --speed 8\n"
      "  pathc --watch my.yaml --plot plots      (recompile and replot on every save)\n\n"
      "Exit codes: 0 ok, 1 the fit could not make the path feasible or the free values could "
      "not meet the constraints (gates, closure, end), 2 usage or input error "
      "(message names file:line:column), 3 internal error.");
  app.add_option("script", o.script,
                 "Path script (YAML); '-' reads standard input. With --interactive: the script "
                 "to start from (optional)");
  auto* output =
      app.add_option(
             "-o,--output", o.output,
             "Write the path CSV here ('-' = standard output, the default; with --watch and "
             "--interactive only when given, and a file: after every compile, at the end of the "
             "session)."
             " A file is written under a temporary name and renamed when complete.")
          ->check(qpath::apps::non_empty_name());
  app.add_option("--step", o.step_m,
                 "Sample spacing in arclength [m] (default: script's step_m, "
                 "else 0.01)")
      ->transform(qpath::apps::within(qpath::kMinStepM, qpath::kMaxStepM, "m"));
  app.add_option(
         "--max-samples", o.max_samples,
         "Refuse paths with more samples than this (about 128 bytes each in memory where the "
         "whole path is held: MCAP, --plot, fits, solves, --interactive, a CSV to standard "
         "output or a FIFO; a CSV file is streamed)")
      ->check(qpath::apps::count_within(1, 1000000000))
      ->capture_default_str();
  qpath::apps::add_format_options(app, o.format);
  app.add_flag("--no-output", o.no_output, "Compile and summarize only; write no CSV")
      ->excludes(output);
  app.add_flag("-q,--quiet", o.quiet, "No summary on stderr");
  app.add_option("--plot", o.plot_dir,
                 "Also draw the path (top, side, 3D views, curvature) into this folder with "
                 "gnuplot: NAME_path_*.png and .svg, and NAME_path.csv, the path CSV they are "
                 "drawn from (in --interactive: the folder the 'plot' command draws into)")
      ->check(qpath::apps::non_empty_name());
  auto* interactive = app.add_flag(
      "-i,--interactive", o.interactive,
      "Design interactively: type commands ('straight 40', 'turn 90 radius 15', 'help') "
      "and see the path after each; reads a pipe too");
  app.add_flag("-w,--watch", o.watch,
               "Recompile (and replot with --plot, recheck with --vehicle/--speed) every time the "
               "script file changes; Ctrl-C stops")
      ->excludes(interactive);
  qpath::apps::add_vehicle_option(app, o.vehicle,
                                  "with --speed, fit the path for it (in --interactive and "
                                  "--watch: check the path against it)");
  app.add_option(
         "--speed", o.speed_mps,
         "Fit every turn's curvature limit (and omega_n, in [0.5, 5] 1/m, where the command "
         "gives none of its own: a defaults: value is the start) so that the vehicle's limits hold "
         "at this speed with --margin (Ceres); in "
         "--interactive and --watch: check at this speed [m/s]")
      ->transform(qpath::apps::within(1e-3, 1e3, "m/s"));
  qpath::apps::add_margin_option(app, o.margin, "in the fit and the checks");
  app.add_option("--fitted", o.fitted, "Fit: write the fitted script (YAML) here")
      ->check(qpath::apps::non_empty_name());
  app.add_option("--solved", o.solved,
                 "Write the script with its free values solved (YAML; it compiles to the very "
                 "path written) here")
      ->check(qpath::apps::non_empty_name());
  app.add_flag("-v,--verbose", o.verbose, "Fit: print the Ceres solver reports");
}

std::string display_name(const qpath::Script& script) {
  return script.name.empty() ? std::filesystem::path(script.where.file).stem().string()
                             : script.name;
}

// Where the path goes: -o; else standard output in one compile, nowhere in --watch and -i (or
// with --no-output).
std::string path_output(const Options& o) {
  if (o.no_output) return "";
  if (!o.output.empty()) return o.output;
  return o.watch || o.interactive ? "" : "-";
}

qpath::SessionCheck session_check(const Options& o) {
  qpath::SessionCheck check;
  check.vehicle = qpath::apps::vehicle_or_default(o.vehicle);
  check.vehicle_label = qpath::apps::vehicle_label(o.vehicle, *check.vehicle);
  check.speed_mps = o.speed_mps;
  check.margin = o.margin;
  check.max_samples = o.max_samples;
  return check;
}

// The script to compile: free values solved for the constraints and, in fit mode, curvature
// limits fitted; prints the reports. ok is false when a constraint or the fit's margin fails.
qpath::Script design(const Options& o, const qpath::Script& script,
                     const qpath::SessionCheck& check, bool fit_mode, bool& ok) {
  qpath::SolveOptions solve;
  solve.generate.step_m = o.step_m;
  solve.generate.max_samples = o.max_samples;
  std::optional<qpath::FitTarget> fit;
  if (fit_mode) {
    fit.emplace();
    fit->vehicle = *check.vehicle;
    fit->options.speed_mps = *o.speed_mps;
    fit->options.margin = o.margin;
  }
  qpath::DesignResult result = qpath::design_path(script, solve, fit);
  if (result.fit) result.fit->vehicle = qpath::apps::vehicle_label(o.vehicle, *check.vehicle);
  if (!o.quiet) qpath::apps::message("{}", qpath::format_design_report(result));
  if (o.verbose) {
    if (result.fit) qpath::apps::message("{}", result.fit->solver.brief_report);
    if (result.solve) qpath::apps::message("  ceres: {}", result.solve->brief_report);
  }
  ok = result.ok();
  return result.script;
}

// Writes the CSV (and plots); prints the summary. Returns the exit code; throws InputError on bad
// input. The outputs are committed together at the end, so a failure changes none of them.
int compile_once(const Options& o, const qpath::SessionCheck& check, bool fit_mode) {
  qpath::Script script = qpath::load_script(o.script);
  if (o.verbose && !fit_mode && !(script.has_constraints() && script.free_count() > 0)) {
    throw qpath::InputError(
        "--verbose prints the fit's and the solve's Ceres reports; this run has neither (no "
        "--speed, and the script has no free values to solve)");
  }
  const std::string output = path_output(o);
  qpath::refuse_overwriting_inputs({output, o.fitted, o.solved}, {o.script, o.vehicle});
  qpath::apps::check_one_dash({{"-o", output}, {"--fitted", o.fitted}, {"--solved", o.solved}},
                              "standard output");
  // The plot folder first: the outputs may go into it (--plot plots -o plots/track.csv). Making a
  // folder replaces nothing, and a run that fails removes it again.
  std::optional<qpath::apps::PlotFolder> plot_folder;
  if (!o.plot_dir.empty()) plot_folder.emplace(o.plot_dir);
  std::optional<qpath::OutputFile> out, fitted, solved;
  if (!output.empty()) out.emplace(output);
  if (!o.fitted.empty()) fitted.emplace(o.fitted);
  if (!o.solved.empty()) solved.emplace(o.solved);
  bool feasible = true;
  if (fit_mode || script.has_constraints()) script = design(o, script, check, fit_mode, feasible);
  if (o.step_m) script.defaults.step_m = *o.step_m;  // (--fitted and --solved compile to -o)
  if (fitted) fitted->write(qpath::format_script(script));
  if (solved) solved->write(qpath::format_script(script));
  qpath::GenerateOptions generate;
  generate.step_m = o.step_m;
  generate.max_samples = o.max_samples;
  qpath::PathCheckpoints checkpoints;  // for the state at the end (the summary's settled direction)
  generate.checkpoints = &checkpoints;
  const std::string name = display_name(script);
  const bool mcap = qpath::apps::resolve_format(o.format, output) == qpath::apps::Format::kMcap;
  // A CSV (or no output) needs one sample at a time: the path is streamed, never held whole, so
  // pathc's memory does not grow with it. MCAP, plots and checks take the whole path, and so
  // does standard output, a FIFO or a device: there a script that fails half-way would have
  // sent half a path to a reader.
  const bool whole = mcap || !o.plot_dir.empty() || (check.speed_mps && !fit_mode) ||
                     !qpath::apps::streams_safely(out ? &*out : nullptr);
  qpath::Path path;
  qpath::PathSummary summary;
  if (whole) {
    path = qpath::generate_path(script, generate);
    if (out && mcap) qpath::write_path_mcap(path, *out, qpath::apps::mcap_options(o.format));
    if (out && !mcap) qpath::write_path_csv(path, *out);
    summary = qpath::summarize(path);
  } else {
    qpath::PathSummarizer summarizer;
    std::optional<qpath::PathCsvWriter> csv;
    if (out) csv.emplace(*out);
    // (path then holds the commands only)
    path.commands = qpath::generate_path_streamed(script, generate,
                                                  [&](std::span<const qpath::PathSample> samples) {
                                                    summarizer.add(samples);
                                                    if (csv) csv->write(samples);
                                                  });
    if (csv) csv->finish();
    summary = summarizer.summary(path.commands.size(), script.closed);
  }
  if (checkpoints.at_end && !path.commands.empty()) {
    qpath::add_settled_end(summary, *checkpoints.at_end, path.commands.back().omega_n_1pm);
  }
  // The plots before the commits: a plot that fails replaces none of the outputs.
  if (!o.plot_dir.empty()) qpath::apps::plot_path(path, o.plot_dir, name);
  qpath::commit_together({qpath::opened(fitted), qpath::opened(solved), qpath::opened(out)});
  if (plot_folder) plot_folder->keep();
  if (!o.quiet) qpath::apps::message("{}", qpath::format_summary(summary, name));
  if (check.speed_mps && !fit_mode && !o.quiet) {  // (--watch's check)
    const qpath::CheckReport report =
        qpath::check_constant_speed(path, *check.vehicle, *check.speed_mps, {o.margin, false});
    qpath::apps::message("  at {:g} m/s on {}:\n{}", *check.speed_mps,
                         qpath::apps::vehicle_label(o.vehicle, *check.vehicle),
                         qpath::format_check_report(report, path, 3));
    qpath::DesignVelocityOptions velocity_options;
    velocity_options.margin = o.margin;
    const qpath::DesignVelocityReport velocity =
        qpath::design_velocity(path, *check.vehicle, velocity_options);
    qpath::apps::message("  max design velocity {:.2f} m/s; feasible speeds {}\n",
                         velocity.v_max_mps, qpath::format_intervals(velocity.intervals));
  }
  if (!o.plot_dir.empty() && !o.quiet) {
    qpath::apps::message("  plots: {}/{}_path_*.png, .svg\n", o.plot_dir, name);
  }
  return feasible ? qpath::apps::kOk : qpath::apps::kInfeasible;
}

// pathc -i: the design session; at its end the path goes to -o when one was given.
int interactive(const Options& o, const qpath::SessionCheck& check) {
  qpath::Script start;
  if (!o.script.empty()) start = qpath::load_script(o.script);
  if (o.step_m) start.defaults.step_m = *o.step_m;  // 'set step' can change it, 'save' keeps it
  qpath::DesignSession session(start, check);
  qpath::apps::InteractiveOutput output;
  output.plot_dir = o.plot_dir.empty() ? "plots" : o.plot_dir;
  output.path_file = o.output;
  output.mcap = qpath::apps::resolve_format(o.format, o.output) == qpath::apps::Format::kMcap;
  output.mcap_options = qpath::apps::mcap_options(o.format);
  output.quiet = o.quiet;
  return qpath::apps::run_interactive(session, output);
}

// Refuses the flags this run would ignore.
void refuse_unused_flags(const CLI::App& app, const Options& o) {
  qpath::apps::refuse_unless(app, o.speed_mps || o.interactive, {"--margin"},
                             "needs --speed (or --interactive, where 'set speed' gives it): the "
                             "speed to fit or check the path at");
  const std::string output = path_output(o);
  const bool mcap = !output.empty() &&
                    qpath::apps::resolve_format(o.format, output) == qpath::apps::Format::kMcap;
  qpath::apps::refuse_unused_format_flags(app, !output.empty(), mcap, "-o FILE",
                                          "-o FILE ending in .mcap, or --format mcap");
  if (o.interactive && (!o.fitted.empty() || !o.solved.empty() || o.verbose)) {
    throw qpath::InputError(
        "--fitted, --solved and --verbose are for one compile; in --interactive, 'fit' and "
        "'solve' print their reports and 'save FILE' writes the script");
  }
  if (o.watch && !o.fitted.empty()) {
    throw qpath::InputError(
        "--watch checks the path at --speed but does not fit it, so there is no fitted script "
        "for --fitted (fit with: pathc SCRIPT --speed V --fitted FILE)");
  }
}

int run(const Options& o) {
  if (!o.vehicle.empty() && !o.speed_mps && !o.interactive) {
    throw qpath::InputError("--vehicle needs --speed: the speed to fit (or check) the path at");
  }
  if (!o.fitted.empty() && !o.speed_mps) {
    throw qpath::InputError("--fitted needs --speed (fit mode)");
  }
  // (pathc -i reads its commands there.)
  std::vector<std::pair<std::string, std::string>> inputs = {{"SCRIPT", o.script},
                                                             {"--vehicle", o.vehicle}};
  if (o.interactive) inputs.emplace_back("-i (its commands)", "-");
  qpath::apps::check_one_dash(inputs, "standard input");
  const qpath::SessionCheck check = session_check(o);
  if (o.interactive) return interactive(o, check);
  if (o.script.empty()) throw qpath::InputError("a script is required (or use --interactive)");
  if (o.watch) {
    if (o.script == "-") throw qpath::InputError("--watch needs a script file, not '-'");
    if (qpath::is_standard_output(o.output)) {
      throw qpath::InputError(
          "--watch rewrites its output at every save, which standard output cannot take; "
          "expected -o FILE");
    }
    return qpath::apps::run_watch(o.script, [&] { compile_once(o, check, false); });
  }
  return compile_once(o, check, check.speed_mps.has_value());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"", "pathc"};
  Options options;
  setup(app, options);
  return qpath::apps::tool_main(app, argc, argv, [&] {
    refuse_unused_flags(app, options);
    return run(options);
  });
}
