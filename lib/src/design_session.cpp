#include "qpath/design_session.hpp"

#include <cmath>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "qpath/curvature_fit.hpp"
#include "qpath/design_velocity.hpp"
#include "qpath/feasibility.hpp"
#include "qpath/io/script_yaml.hpp"
#include "qpath/path_generator.hpp"
#include "qpath/path_summary.hpp"
#include "qpath/speed_profile.hpp"

namespace qpath {

namespace {

std::vector<std::string> split_words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// The value a command takes without a key ("straight 40", "turn 90", "helix 720").
const std::map<std::string, std::string> kPositionalKey = {
    {"straight", "length_m"}, {"turn", "angle_deg"}, {"helix", "angle_deg"}};

// Short key names and the script keys they stand for; "radius" of a helix is its cylinder.
std::string script_key(const std::string& command, const std::string& word) {
  static const std::map<std::string, std::string> aliases = {
      {"length", "length_m"},     {"angle", "angle_deg"},
      {"kmax", "kmax_1pm"},       {"radius", "radius_m"},
      {"omega_n", "omega_n_1pm"}, {"omega", "omega_n_1pm"},
      {"ramp", "ramp_m"},         {"by", "by_deg"},
      {"to", "to_deg"},           {"cylinder", "cylinder_radius_m"},
      {"step", "step_m"}};
  if (command == "helix" && (word == "radius" || word == "radius_m")) return "cylinder_radius_m";
  const auto alias = aliases.find(word);
  return alias == aliases.end() ? word : alias->second;
}

// "key value" pairs (axis takes three values) as the inside of a YAML flow mapping.
std::string key_values_to_yaml(const std::string& command, const std::vector<std::string>& words,
                               std::size_t first) {
  std::vector<std::string> entries;
  for (std::size_t i = first; i < words.size();) {
    const std::string key = script_key(command, words[i]);
    const std::size_t count = (key == "axis") ? 3 : 1;
    if (i + count >= words.size()) {
      throw InputError(fmt::format("'{}' needs {} value{}", words[i], count, count > 1 ? "s" : ""));
    }
    if (count == 3) {
      entries.push_back(
          fmt::format("axis: [{}, {}, {}]", words[i + 1], words[i + 2], words[i + 3]));
    } else {
      entries.push_back(fmt::format("{}: {}", key, words[i + 1]));
    }
    i += count + 1;
  }
  return fmt::format("{}", fmt::join(entries, ", "));
}

SessionReply answer(std::string text) {
  return {std::move(text), true, SessionAction::kNone, ""};
}
// A rejected line: the text says why, after "error: ".
SessionReply rejected(const std::string& why) {
  return {"error: " + why, false, SessionAction::kNone, ""};
}
SessionReply act(SessionAction action, std::string argument) {
  return {"", true, action, std::move(argument)};
}

}  // namespace

std::string command_line_to_yaml(const std::string& line) {
  if (line.find(':') != std::string::npos) return line;
  const std::vector<std::string> words = split_words(line);
  if (words.empty()) throw InputError("empty command");
  const std::string& command = words[0];
  if (command != "straight" && command != "turn" && command != "climb" && command != "helix") {
    throw InputError(fmt::format("unknown command '{}'; type 'help' for the list", command));
  }
  std::size_t first = 1;
  std::string positional;
  const auto key = kPositionalKey.find(command);
  if (key != kPositionalKey.end() && words.size() > 1 &&
      words[1].find_first_of("0123456789.-+") == 0) {
    positional = fmt::format("{}: {}", key->second, words[1]);
    first = 2;
  }
  std::string rest = key_values_to_yaml(command, words, first);
  if (!positional.empty() && !rest.empty()) rest = ", " + rest;
  return fmt::format("{{{}: {{{}{}}}}}", command, positional, rest);
}

DesignSession::DesignSession(Script start, SessionCheck check)
    : script_(std::move(start)), check_(std::move(check)) {
  if (!script_.commands.empty()) path_ = generate_path(script_);
}

std::string DesignSession::help() {
  return R"(Commands (the script's vocabulary; angles in deg, lengths in m, curvature in 1/m):
  straight 40                          fly straight 40 m
  turn 90 [axis 0 0 1] [radius 15 | kmax 0.0667] [ramp 3] [omega_n 1]
                                       rotate by 90 deg about axis (default down: a right turn)
  climb by 10 | climb to 0 [radius 30] change the climb angle by / to a value (positive up)
  helix 720 radius 20 [axis 0 0 1]     turn about a fixed axis on a cylinder, keeping the climb
  turn: {angle_deg: 90, radius_m: 15}  any command written as in a script (YAML)
Session:
  undo                 take back the last change        list   the commands so far
  set radius 15 | set kmax 0.1 | set omega_n 1 | set ramp 3 | set step 0.01
                       change a default                  set speed 10   speed to check [m/s]
  fit [last]           fit the curvature limits of all (or the last) turns for the speed, with
                       pathc's --margin on every limit (needs 'set speed' or --speed)
  save FILE.yaml       write the script (pathc compiles it to this very path)
  plot [DIR]           write the path CSV and plots (PNG, SVG) into DIR (default: plots)
  help                 this text                         quit   leave (also Ctrl-D)
)";
}

SessionReply DesignSession::handle(const std::string& line) {
  const std::vector<std::string> words = split_words(line);
  if (words.empty() || words[0][0] == '#') return answer("");
  const std::string& verb = words[0];
  try {
    if (verb == "quit" || verb == "exit" || verb == "q") return act(SessionAction::kQuit, "");
    if (verb == "help" || verb == "?") return answer(help());
    if (verb == "undo") return undo();
    if (verb == "list") return list();
    if (verb == "set") return set(words);
    if (verb == "fit") return fit(words);
    if (verb == "save") {
      if (words.size() != 2) return rejected("usage: save FILE.yaml\n");
      return act(SessionAction::kSave, words[1]);
    }
    if (verb == "plot") {
      if (path_.samples.empty()) return rejected("nothing to plot yet: add a command first\n");
      return act(SessionAction::kPlot, words.size() > 1 ? words[1] : "");
    }
    return add_command(line);
  } catch (const InputError& e) {
    return rejected(e.message() + "\n");
  }
}

SessionReply DesignSession::add_command(const std::string& line) {
  Command command = parse_command_text(command_line_to_yaml(line), "<input>");
  command.where = {"<input>", static_cast<int>(script_.commands.size()) + 1, 0};
  Script candidate = script_;
  candidate.commands.push_back(std::move(command));
  // The text first: the order in which arguments are evaluated is unspecified, and candidate is
  // moved into adopt (found by UBSan).
  std::string text = format_command(candidate.commands.back());
  return adopt(std::move(candidate), std::move(text));
}

SessionReply DesignSession::set(const std::vector<std::string>& words) {
  if (words.size() != 3) {
    return rejected("usage: set NAME VALUE (radius, kmax, omega_n, ramp, step, speed)\n");
  }
  if (words[1] == "speed") {
    double speed = 0.0;
    std::istringstream in(words[2]);
    if (!(in >> speed) || !(speed > 0.0) || !(speed <= kMaxSpeedMps) || !in.eof()) {
      return rejected(
          fmt::format("expected a speed in (0, {:g}] m/s, got '{}'\n", kMaxSpeedMps, words[2]));
    }
    check_.speed_mps = speed;
    return answer(status());
  }
  Script candidate = script_;
  const std::string key = script_key("", words[1]);
  candidate.defaults =
      parse_defaults_text(fmt::format("{{{}: {}}}", key, words[2]), "<input>", script_.defaults);
  return adopt(std::move(candidate), fmt::format("set {} {}", key, words[2]));
}

SessionReply DesignSession::fit(const std::vector<std::string>& words) {
  const bool last_only = words.size() == 2 && words[1] == "last";
  if (words.size() > 2 || (words.size() == 2 && !last_only)) return rejected("usage: fit [last]\n");
  if (!check_.vehicle || !check_.speed_mps) {
    return rejected(
        "fit needs a speed: 'set speed V' (or pathc -i --speed V; --vehicle FILE for another "
        "vehicle than the built-in one)\n");
  }
  if (script_.commands.empty()) return rejected("nothing to fit yet: add a command first\n");
  FitOptions options;
  options.speed_mps = *check_.speed_mps;
  options.margin = check_.margin;
  const FitReport report = fit_curvature(script_, *check_.vehicle, options);
  Script candidate = script_;
  if (last_only) {
    candidate.commands.back().overrides = report.script.commands.back().overrides;
  } else {
    candidate = report.script;
  }
  SessionReply reply = adopt(std::move(candidate), last_only ? "fit of the last command" : "fit");
  reply.text = format_fit_report(report) + reply.text;
  return reply;
}

SessionReply DesignSession::undo() {
  if (undo_stack_.empty()) return rejected("nothing to undo\n");
  script_ = std::move(undo_stack_.back());
  undo_stack_.pop_back();
  path_ = script_.commands.empty() ? Path{} : generate_path(script_);
  return answer("undone\n" + status());
}

SessionReply DesignSession::list() const {
  std::string out;
  for (std::size_t i = 0; i < script_.commands.size(); ++i) {
    const CommandSpan& span = path_.commands[i];
    out += fmt::format("  {:2}  l = {:8.3f} .. {:8.3f} m  {}\n", i, span.l_start_m, span.l_end_m,
                       format_command(script_.commands[i]));
  }
  return answer(out.empty() ? "no commands yet\n" : out);
}

SessionReply DesignSession::adopt(Script candidate, const std::string& what) {
  Path path = candidate.commands.empty() ? Path{} : generate_path(candidate);
  undo_stack_.push_back(std::move(script_));
  script_ = std::move(candidate);
  path_ = std::move(path);
  return answer(fmt::format("+ {}\n", what) + status());
}

std::string DesignSession::status() const {
  if (path_.samples.empty()) return "  (no commands yet)\n";
  const PathSummary s = summarize(path_);
  std::string out = fmt::format(
      "  length {:.3f} m, end [{:.3f}, {:.3f}, {:.3f}] m, heading {:.2f} deg, climb {:.2f} deg, "
      "max curvature {:.4g} 1/m\n",
      s.length_m, display_value(s.end_position_m.x(), 3), display_value(s.end_position_m.y(), 3),
      display_value(s.end_position_m.z(), 3), display_value(s.end_heading_deg, 2),
      display_value(s.end_climb_deg, 2), s.max_curvature_1pm);
  if (script_.closed) out += fmt::format("  closure error {:.3g} m\n", s.closure.position_m);
  if (check_.vehicle && check_.speed_mps) {
    const CheckReport check =
        check_constant_speed(path_, *check_.vehicle, *check_.speed_mps, {check_.margin, false});
    out += fmt::format("  at {} m/s on {}: {}", *check_.speed_mps, check_.vehicle->name,
                       check.feasible ? "feasible" : "INFEASIBLE");
    if (!check.violations.empty()) {
      const WorstPlace& w = check.violations.front();
      out += fmt::format(" ({} at l = {:.2f} m, {}: {:.4g} against {:.4g})", limit_name(w.limit),
                         w.l_m, command_label(path_, w.command), w.value, w.bound);
    }
    DesignVelocityOptions velocity_options;
    velocity_options.margin = check_.margin;
    const DesignVelocityReport v = design_velocity(path_, *check_.vehicle, velocity_options);
    out += fmt::format("; max design velocity {:.2f} m/s, feasible speeds {} m/s\n", v.v_max_mps,
                       format_intervals(v.intervals));
  }
  return out;
}

}  // namespace qpath
