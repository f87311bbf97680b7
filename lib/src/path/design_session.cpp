#include "qpath/path/design_session.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "qpath/feasibility/curvature_fit.hpp"
#include "qpath/feasibility/design_velocity.hpp"
#include "qpath/feasibility/feasibility.hpp"
#include "qpath/feasibility/path_design.hpp"
#include "qpath/feasibility/speed_profile.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/path/path_constraints.hpp"
#include "qpath/path/path_generator.hpp"
#include "qpath/path/path_summary.hpp"

namespace qpath {

namespace {

std::vector<std::string> split_words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// The value a command takes without a key ("straight 40", "turn 90", "helix 720"); a gate's and
// an end's is their position ("gate 40 0 -10").
const std::map<std::string, std::string> kPositionalKey = {{"straight", "length_m"},
                                                           {"turn", "angle_deg"},
                                                           {"helix", "angle_deg"},
                                                           {"gate", "position_m"},
                                                           {"end", "position_m"}};

// Keys whose value is three numbers.
const std::set<std::string> kVectorKeys = {"axis", "direction", "position_m"};

// Short key names and the script keys they stand for; "radius" of a helix is its cylinder.
std::string script_key(const std::string& command, const std::string& word) {
  static const std::map<std::string, std::string> aliases = {
      {"length", "length_m"},
      {"angle", "angle_deg"},
      {"kmax", "kmax_1pm"},
      {"radius", "radius_m"},
      {"omega_n", "omega_n_1pm"},
      {"omega", "omega_n_1pm"},
      {"ramp", "ramp_m"},
      {"by", "by_deg"},
      {"to", "to_deg"},
      {"cylinder", "cylinder_radius_m"},
      {"step", "step_m"},
      {"cylinder_radius", "cylinder_radius_m"},
      {"heading", "heading_deg"},
      {"climb", "climb_deg"},
      {"tolerance", "tolerance_m"},
      {"position", "position_m"}};
  if (command == "helix" && (word == "radius" || word == "radius_m")) return "cylinder_radius_m";
  const auto alias = aliases.find(word);
  return alias == aliases.end() ? word : alias->second;
}

// The session's word for a script key: the key without its unit ("length_m" -> "length").
std::string session_word(const std::string& key) {
  for (const std::string unit : {"_1pm", "_deg", "_m"}) {
    if (key.size() > unit.size() && key.compare(key.size() - unit.size(), unit.size(), unit) == 0) {
      return key.substr(0, key.size() - unit.size());
    }
  }
  return key;
}

// A word that starts like a number ("40", "-3", ".5") or spells one that is not finite ("nan",
// "inf"), so that it is taken as a value and refused as one.
bool is_number_word(const std::string& word) {
  if (word.find_first_of("0123456789.-+") == 0) return true;
  char* end = nullptr;
  std::strtod(word.c_str(), &end);
  return !word.empty() && end == word.c_str() + word.size();
}

// The finite number a word spells, if it spells one.
std::optional<double> number_word(const std::string& word) {
  double value = 0.0;
  std::istringstream in(word);
  if (!(in >> value) || !in.eof() || !std::isfinite(value)) return std::nullopt;
  return value;
}

// The number a word spells; what names it in the message.
double parse_number(const std::string& word, const std::string& what) {
  const std::optional<double> value = number_word(word);
  if (!value) throw InputError(fmt::format("expected a number for {}, got '{}'", what, word));
  return *value;
}

// "key: value" (a vector key's value is three words, "[x, y, z]") from words[at], moving at past
// them; label names the key in the message.
std::string take_value(const std::string& key, const std::string& label,
                       const std::vector<std::string>& words, std::size_t& at) {
  const std::size_t count = kVectorKeys.count(key) ? 3 : 1;
  if (at + count > words.size()) {
    throw InputError(
        fmt::format("'{}' needs {} value{} after it", label, count, count > 1 ? "s" : ""));
  }
  const std::string value =
      count == 3 ? fmt::format("[{}, {}, {}]", words[at], words[at + 1], words[at + 2]) : words[at];
  at += count;
  return fmt::format("{}: {}", key, value);
}

// The words from first on as the inside of a YAML flow mapping: a leading number is the value of
// the positional key of what (kPositionalKey), the rest "key value" pairs.
std::string key_values_to_yaml(const std::string& what, const std::vector<std::string>& words,
                               std::size_t first) {
  std::vector<std::string> entries;
  std::size_t i = first;
  const auto positional = kPositionalKey.find(what);
  if (positional != kPositionalKey.end() && i < words.size() && is_number_word(words[i])) {
    entries.push_back(take_value(positional->second, positional->second, words, i));
  }
  while (i < words.size()) {
    const std::string& word = words[i++];
    if (is_number_word(word)) {
      throw InputError(
          fmt::format("{}: unexpected value '{}'; expected KEY VALUE pairs after {}", what, word,
                      positional != kPositionalKey.end() ? fmt::format("its {}", positional->second)
                                                         : std::string("its name")));
    }
    entries.push_back(take_value(script_key(what, word), word, words, i));
  }
  return fmt::format("{}", fmt::join(entries, ", "));
}

// The index of the item numbered word, when items are numbered from first (as 'list' numbers
// commands from 0, 'gates' gates from 1); what names the items in the message.
std::size_t item_index(const std::string& word, std::size_t first, std::size_t count,
                       const std::string& what) {
  if (count == 0) throw InputError(fmt::format("there are no {}s yet", what));
  const std::optional<double> number = number_word(word);
  if (!number || *number != std::floor(*number) || *number < static_cast<double>(first) ||
      *number >= static_cast<double>(first + count)) {
    throw InputError(fmt::format("expected a {} number from {} to {}, got '{}'", what, first,
                                 first + count - 1, word));
  }
  return static_cast<std::size_t>(*number) - first;
}

// The numbers of a command that may be free (README, "Solving a path"), as script keys.
std::vector<std::string> free_keys(const Command& c) {
  if (std::holds_alternative<Straight>(c.kind)) return {"length_m"};
  if (std::holds_alternative<Helix>(c.kind)) return {"angle_deg", "cylinder_radius_m"};
  if (const auto* climb = std::get_if<Climb>(&c.kind)) {
    return {climb->by_deg ? "by_deg" : "to_deg", "radius_m", "kmax_1pm"};
  }
  return {"angle_deg", "radius_m", "kmax_1pm"};
}

bool is_curvature_key(const std::string& key) {
  return key == "radius_m" || key == "kmax_1pm";
}

// The value of a command's number key; the curvature limit is the script's default where the
// command sets none.
double current_value(const Script& script, const Command& c, const std::string& key) {
  if (is_curvature_key(key) && !c.overrides.kmax_1pm) {
    return key == "radius_m" ? 1.0 / script.defaults.kmax_1pm : script.defaults.kmax_1pm;
  }
  return free_value(c, key);
}

// A script that a solve can change: free values, and something for them to meet.
bool to_solve(const Script& script) {
  return script.free_count() > 0 && (script.closed || !script.gates.empty() || script.end.any());
}

// What design_path did: the fit's report, the solve's, and a note when not all of it holds.
std::string design_report(const DesignResult& result) {
  std::string out = format_design_report(result);
  if (!result.ok()) out += "  (the values reached are kept; 'undo' takes the change back)\n";
  return out;
}

// One constraint's residual on a line.
std::string residual_text(const ConstraintResidual& r) {
  return fmt::format("{} at l = {:.3f} m: {}\n", r.name, r.l_m, r.text());
}

// Where gates, end poses and the closed flag typed in the session come from, for messages.
const SourceLocation kInput{"<input>", 0, 0};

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
  return fmt::format("{{{}: {{{}}}}}", command, key_values_to_yaml(command, words, 1));
}

DesignSession::DesignSession(Script start, SessionCheck check)
    : script_(std::move(start)), check_(std::move(check)) {
  compiled_ = compile(script_);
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
  fit [last]           fit the curvature limits of all turns (or the last command alone, the
                       path before it as it is) for the speed, with pathc's --margin on every
                       limit (needs 'set speed' or --speed)
Solving (README, "Solving a path"; N counts commands from 0 as 'list' shows them):
  free N KEY MIN MAX [start V]   leave KEY of command N to the solver in [MIN, MAX], from V
                       (default: its value now); KEY: length, angle, radius, kmax, by, to,
                       cylinder_radius (a helix's radius)
  fix N KEY            make it a number again at its value now (also: free N KEY off)
  gate X Y Z [heading DEG | direction DX DY DZ] [tolerance M]
                       pass through [X, Y, Z] (NED, m) after the gates before, within M (0.01)
  gates                the gates (from 1), end and closure with their residuals on the path
  gate remove K        remove gate K                     close on | off   end as it starts
  end [X Y Z] [heading DEG] [climb DEG]
                       where and how the path must end   end off    remove the end pose
  solve [fit]          solve the free values for the gates, end and closure (fit: with the
                       curvature fit for 'set speed', alternately). While there are free values
                       and something to meet, every change is solved before it is adopted.
  save FILE.yaml       write the script with its free ranges and gates (pathc compiles it to
                       this path, solving its free values again)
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
    if (verb == "free" || verb == "fix") return free_or_fix(words);
    if (verb == "gate") return gate(words);
    if (verb == "gates") return gates();
    if (verb == "end") return end_pose(words);
    if (verb == "close") return close_path(words);
    if (verb == "solve") return solve(words);
    if (verb == "save") {
      if (words.size() != 2) return rejected("usage: save FILE.yaml\n");
      return act(SessionAction::kSave, words[1]);
    }
    if (verb == "plot") {
      if (path().samples.empty()) return rejected("nothing to plot yet: add a command first\n");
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
  std::string text = format_command(candidate.commands.back(), true);
  return adopt(std::move(candidate), std::move(text));
}

SessionReply DesignSession::set(const std::vector<std::string>& words) {
  if (words.size() != 3) {
    return rejected("usage: set NAME VALUE (radius, kmax, omega_n, ramp, step, speed)\n");
  }
  if (words[1] == "speed") {
    const std::optional<double> speed = number_word(words[2]);
    if (!speed || !(*speed > 0.0) || !(*speed <= kMaxSpeedMps)) {
      return rejected(
          fmt::format("expected a speed in (0, {:g}] m/s, got '{}'\n", kMaxSpeedMps, words[2]));
    }
    check_.speed_mps = *speed;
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
  FitOptions options = fit_options("fit");
  if (script_.commands.empty()) return rejected("nothing to fit yet: add a command first\n");
  // The last command alone: the path before it stays as it is.
  if (last_only) options.first_command = static_cast<int>(script_.commands.size()) - 1;
  FitReport report = fit_curvature(script_, *check_.vehicle, options);
  if (!check_.vehicle_label.empty()) report.vehicle = check_.vehicle_label;
  Script candidate = report.script;
  SessionReply reply = adopt(std::move(candidate), last_only ? "fit of the last command" : "fit");
  reply.text = format_fit_report(report) + reply.text;
  return reply;
}

FitOptions DesignSession::fit_options(const std::string& verb) const {
  if (!check_.vehicle || !check_.speed_mps) {
    throw InputError(fmt::format(
        "{} needs a speed: 'set speed V' (or pathc -i --speed V; --vehicle FILE for another "
        "vehicle than the built-in one)",
        verb));
  }
  FitOptions options;
  options.speed_mps = *check_.speed_mps;
  options.margin = check_.margin;
  options.max_samples = check_.max_samples;
  return options;
}

SessionReply DesignSession::free_or_fix(const std::vector<std::string>& words) {
  const bool fix = words[0] == "fix" || (words.size() == 4 && words[3] == "off");
  const bool usage_ok =
      words[0] == "fix" ? words.size() == 3
                        : fix || words.size() == 5 || (words.size() == 7 && words[5] == "start");
  if (!usage_ok) {
    return rejected("usage: free N KEY MIN MAX [start V], free N KEY off, or fix N KEY\n");
  }
  const std::size_t n = item_index(words[1], 0, script_.commands.size(), "command");
  Script candidate = script_;
  Command& command = candidate.commands[n];
  const std::string name = command_name(command.kind);
  const std::string key = script_key(name, words[2]);
  const std::vector<std::string> keys = free_keys(command);
  if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
    std::vector<std::string> expected;
    for (const std::string& k : keys) expected.push_back(session_word(k));
    return rejected(fmt::format("expected {} for command {} ({}), got '{}'\n",
                                fmt::join(expected, ", "), n, name, words[2]));
  }
  // radius_m and kmax_1pm are one number: freeing either replaces a range of the other.
  const auto range = std::find_if(command.free.begin(), command.free.end(), [&](const auto& r) {
    return r.key == key || (is_curvature_key(r.key) && is_curvature_key(key));
  });
  if (fix) {
    if (range == command.free.end()) {
      return rejected(fmt::format("{} of command {} is not free\n", key, n));
    }
    command.free.erase(range);
  } else {
    const double min = parse_number(words[3], "MIN");
    const double max = parse_number(words[4], "MAX");
    const double start =
        words.size() == 7 ? parse_number(words[6], "start") : current_value(script_, command, key);
    if (range != command.free.end()) command.free.erase(range);
    command.free.push_back({key, min, max, command.where});
    set_free_value(command, key, start);
    // The script's own checks of the range and the start (e.g. an angle's range on one side of 0).
    parse_command_text(format_command(command, true), "<input>");
  }
  std::string text = fmt::format("command {}: {}", n, format_command(command, true));
  return adopt(std::move(candidate), std::move(text));
}

SessionReply DesignSession::gate(const std::vector<std::string>& words) {
  Script candidate = script_;
  if (words.size() >= 2 && words[1] == "remove") {
    if (words.size() != 3) return rejected("usage: gate remove K (K as 'gates' numbers them)\n");
    const std::size_t k = item_index(words[2], 1, script_.gates.size(), "gate");
    candidate.gates.erase(candidate.gates.begin() + static_cast<std::ptrdiff_t>(k));
    return adopt(std::move(candidate), fmt::format("gate {} removed", k + 1));
  }
  if (words.size() < 4) {
    return rejected(
        "usage: gate X Y Z [heading DEG | direction DX DY DZ] [tolerance M], or gate remove K\n");
  }
  const std::string yaml = fmt::format("{{{}}}", key_values_to_yaml("gate", words, 1));
  Gate g = parse_gate_text(yaml, "<input>");
  g.where = kInput;
  candidate.gates.push_back(std::move(g));
  std::string text = fmt::format("gate {}: {}", candidate.gates.size(), yaml);
  return adopt(std::move(candidate), std::move(text));
}

SessionReply DesignSession::gates() const {
  std::string out;
  const std::vector<ConstraintResidual> residuals = constraint_residuals(script_, path());
  const auto residuals_of = [&](const std::string& prefix, const std::string& indent) {
    std::string lines;
    for (const ConstraintResidual& r : residuals) {
      if (r.name.rfind(prefix, 0) == 0) lines += indent + residual_text(r);
    }
    return lines;
  };
  for (std::size_t k = 0; k < script_.gates.size(); ++k) {
    const Gate& g = script_.gates[k];
    const Eigen::Vector3d& p = g.position_m;
    out += fmt::format("  {:2}  [{}, {}, {}] m", k + 1, p.x(), p.y(), p.z());
    if (g.direction) {
      const Eigen::Vector3d& d = *g.direction;
      out += fmt::format(", direction [{:.6g}, {:.6g}, {:.6g}]", d.x(), d.y(), d.z());
    }
    out += fmt::format(", tolerance {} m\n", g.tolerance_m);
    out += residuals_of(fmt::format("gate {} ", k + 1), "      ");
  }
  if (script_.end.any()) out += residuals_of("end", "  ");
  if (script_.closed) out += residuals_of("closure", "  ");
  return answer(out.empty() ? "no gates, end pose or closure yet\n" : out);
}

SessionReply DesignSession::end_pose(const std::vector<std::string>& words) {
  Script candidate = script_;
  if (words.size() == 2 && words[1] == "off") {
    if (!script_.end.any()) return rejected("there is no end pose to remove\n");
    candidate.end = EndPose{};
    return adopt(std::move(candidate), "end off");
  }
  if (words.size() < 2)
    return rejected("usage: end [X Y Z] [heading DEG] [climb DEG], or end off\n");
  const std::string yaml = fmt::format("{{{}}}", key_values_to_yaml("end", words, 1));
  candidate.end = parse_end_text(yaml, "<input>");
  candidate.end.where = kInput;
  return adopt(std::move(candidate), fmt::format("end: {}", yaml));
}

SessionReply DesignSession::close_path(const std::vector<std::string>& words) {
  if (words.size() != 2 || (words[1] != "on" && words[1] != "off")) {
    return rejected("usage: close on | off\n");
  }
  Script candidate = script_;
  candidate.closed = words[1] == "on";
  candidate.closed_where = kInput;
  std::string text = fmt::format("closed: {}", candidate.closed);
  return adopt(std::move(candidate), std::move(text));
}

SessionReply DesignSession::solve(const std::vector<std::string>& words) {
  const bool with_fit = words.size() == 2 && words[1] == "fit";
  if (words.size() > 2 || (words.size() == 2 && !with_fit)) return rejected("usage: solve [fit]\n");
  std::optional<FitTarget> fit;
  if (with_fit) {
    const FitOptions options = fit_options("solve fit");
    fit = FitTarget{*check_.vehicle, options};
  }
  if (script_.commands.empty()) return rejected("nothing to solve yet: add a command first\n");
  if (!with_fit && !script_.has_constraints()) {
    return rejected(
        "nothing to solve: expected free values ('free N KEY MIN MAX') and something to meet "
        "('gate', 'end' or 'close on')\n");
  }
  DesignResult result = design_path(script_, solve_options(), fit);
  Compiled compiled = compile(result.script);
  const std::string report = design_report(result);
  commit(std::move(result.script), std::move(compiled));
  return answer(fmt::format("+ solve{}\n{}", with_fit ? " fit" : "", report) + status());
}

SessionReply DesignSession::undo() {
  if (undo_stack_.empty()) return rejected("nothing to undo\n");
  script_ = std::move(undo_stack_.back());
  undo_stack_.pop_back();
  compiled_ = compile(script_);
  return answer("undone\n" + status());
}

SessionReply DesignSession::list() const {
  std::string out;
  for (std::size_t i = 0; i < script_.commands.size(); ++i) {
    const CommandSpan& span = path().commands[i];
    out += fmt::format("  {:2}  l = {:8.3f} .. {:8.3f} m  {}\n", i, span.l_start_m, span.l_end_m,
                       format_command(script_.commands[i], true));
  }
  return answer(out.empty() ? "no commands yet\n" : out);
}

SessionReply DesignSession::adopt(Script candidate, const std::string& what) {
  Compiled compiled = compile(candidate);
  std::string report;
  if (!candidate.commands.empty() && to_solve(candidate)) {
    // The change is adopted whether or not it can be solved (never lose what was typed).
    try {
      DesignResult result = design_path(candidate, solve_options());
      report = design_report(result);
      compiled = compile(result.script);
      candidate = std::move(result.script);
    } catch (const InputError& e) {
      report = fmt::format(
          "NOT SOLVED: {}\n  (the change is kept as typed; 'undo' takes it back)\n", e.message());
    }
  }
  commit(std::move(candidate), std::move(compiled));
  return answer(fmt::format("+ {}\n{}", what, report) + status());
}

GenerateOptions DesignSession::generate_options() const {
  GenerateOptions options;
  options.max_samples = check_.max_samples;
  return options;
}

SolveOptions DesignSession::solve_options() const {
  SolveOptions options;
  options.generate = generate_options();
  return options;
}

DesignSession::Compiled DesignSession::compile(const Script& script) const {
  if (script.commands.empty()) return {};
  PathCheckpoints checkpoints;
  GenerateOptions options = generate_options();
  options.checkpoints = &checkpoints;
  Path path = generate_path(script, options);
  return {std::move(path), std::move(checkpoints.at_end)};
}

void DesignSession::commit(Script candidate, Compiled compiled) {
  undo_stack_.push_back(std::move(script_));
  script_ = std::move(candidate);
  compiled_ = std::move(compiled);
}

std::string DesignSession::status() const {
  if (path().samples.empty()) return "  (no commands yet)\n";
  PathSummary s = summarize(path());
  if (compiled_.end) add_settled_end(s, *compiled_.end, path().commands.back().omega_n_1pm);
  std::string out = fmt::format(
      "  length {:.3f} m, end [{:.3f}, {:.3f}, {:.3f}] m, heading {:.2f} deg, climb {:.2f} deg, "
      "max curvature {:.4g} 1/m\n",
      s.length_m, display_value(s.end_position_m.x(), 3), display_value(s.end_position_m.y(), 3),
      display_value(s.end_position_m.z(), 3), display_heading(s.end_heading_deg, 2),
      display_value(s.end_climb_deg, 2), s.max_curvature_1pm);
  if (const auto settled = settled_end_text(s, 2)) {
    out += fmt::format("  still turning at the end: settles at {}\n", *settled);
  }
  if (script_.closed) out += fmt::format("  closure error {:.3g} m\n", s.closure.position_m);
  if (!script_.gates.empty() || script_.end.any()) {
    const std::vector<ConstraintResidual> residuals = constraint_residuals(script_, path());
    const auto met = std::count_if(residuals.begin(), residuals.end(),
                                   [](const ConstraintResidual& r) { return r.met(); });
    const auto worst =
        std::max_element(residuals.begin(), residuals.end(), [](const auto& a, const auto& b) {
          return a.error() / a.tolerance < b.error() / b.tolerance;
        });
    out += fmt::format("  constraints: {} of {} met", met, residuals.size());
    out += worst == residuals.end() || worst->met()
               ? "\n"
               : fmt::format("; furthest off: {}", residual_text(*worst));
  }
  if (check_.vehicle && check_.speed_mps) {
    const CheckReport check =
        check_constant_speed(path(), *check_.vehicle, *check_.speed_mps, {check_.margin, false});
    out += fmt::format("  at {} m/s on {}: {}", *check_.speed_mps,
                       check_.vehicle_label.empty() ? check_.vehicle->name : check_.vehicle_label,
                       check.feasible ? "feasible" : "INFEASIBLE");
    if (!check.violations.empty()) {
      const WorstPlace& w = check.violations.front();
      out += fmt::format(" ({} at l = {:.2f} m, {}: {:.4g} against {:.4g})", limit_name(w.limit),
                         w.l_m, command_label(path(), w.command), w.value, w.bound);
    }
    DesignVelocityOptions velocity_options;
    velocity_options.margin = check_.margin;
    const DesignVelocityReport v = design_velocity(path(), *check_.vehicle, velocity_options);
    out += fmt::format("; max design velocity {:.2f} m/s, feasible speeds {}\n", v.v_max_mps,
                       format_intervals(v.intervals));
  }
  return out;
}

}  // namespace qpath
