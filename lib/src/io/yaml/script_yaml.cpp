#include "qpath/io/yaml/script_yaml.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <optional>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "io/yaml/yaml_fields.hpp"

namespace qpath {

namespace {

const std::set<std::string> kTurnSettings = {"kmax_1pm", "radius_m", "omega_n_1pm", "ramp_m"};

std::set<std::string> with_settings(std::set<std::string> keys,
                                    const std::set<std::string>& settings = kTurnSettings) {
  keys.insert(settings.begin(), settings.end());
  return keys;
}

// Beyond anything flown, and where the path's numbers would overflow: lengths and positions
// within 1e7 m (10 000 km), angles within 1e5 deg (about 280 turns).
constexpr double kMaxLength_m = 1e7;
constexpr double kMaxAngle_deg = 1e5;

bool is_positive(double v) {
  return v > 0.0;
}
bool is_length(double v) {
  return v > 0.0 && v <= kMaxLength_m;
}
bool is_angle(double v) {
  return v != 0.0 && std::abs(v) <= kMaxAngle_deg;
}
double length_at(const YamlFields& f, const std::string& key) {
  const double l = f.positive(key);
  if (l > kMaxLength_m) {
    f.fail_at(key, fmt::format("expected {} <= {:g} m, got {:g}", key, kMaxLength_m, l));
  }
  return l;
}
double angle_at(const YamlFields& f, const std::string& key) {
  const double a = f.nonzero(key);
  if (std::abs(a) > kMaxAngle_deg) {
    f.fail_at(key, fmt::format("expected {} within +-{:g} deg, got {:g}", key, kMaxAngle_deg, a));
  }
  return a;
}

// A command's number that may be left free (`{free: [MIN, MAX], start: VALUE}`): the free range
// is added to the command and its start value returned; otherwise the number from `fixed`.
// Angles' ranges must not include 0 (a turn of 0 is no turn): `nonzero_range`.
template <class Fixed>
double number_or_free(const YamlFields& f, const std::string& key, Command* command,
                      bool (*valid)(double), const std::string& expected, Fixed fixed,
                      bool nonzero_range = false) {
  if (!f.is_free(key)) return fixed();
  if (!command) f.fail_at(key, fmt::format("{} cannot be free here, only in a command", key));
  const auto [range, start] = f.free_range(key, valid, expected);
  if (nonzero_range && !(range.min * range.max > 0.0)) {
    f.fail_at(key, fmt::format("expected a free range of {} on one side of 0, got [{:g}, {:g}]",
                               key, range.min, range.max));
  }
  command->free.push_back(range);
  return start;
}

// kmax_1pm or radius_m (= 1 / kmax), if either is given (either may be free in a command).
std::optional<double> curvature_limit(const YamlFields& f, Command* command = nullptr) {
  f.exclusive("kmax_1pm", "radius_m");
  if (f.has("radius_m")) {
    return 1.0 / number_or_free(f, "radius_m", command, is_positive, "a radius > 0 m",
                                [&] { return f.positive("radius_m"); });
  }
  if (!f.has("kmax_1pm")) return std::nullopt;
  return number_or_free(f, "kmax_1pm", command, is_positive, "a curvature > 0 1/m",
                        [&] { return f.positive("kmax_1pm"); });
}

CommandOverrides parse_overrides(const YamlFields& f, Command* command) {
  CommandOverrides o;
  o.kmax_1pm = curvature_limit(f, command);
  o.omega_n_1pm = f.optional_positive("omega_n_1pm");
  if (f.has("ramp_m")) {
    const double ramp = f.number("ramp_m");
    if (ramp < 0.0) f.fail(f.get("ramp_m"), fmt::format("expected ramp_m >= 0, got {}", ramp));
    o.ramp_m = ramp;
  }
  return o;
}

Command parse_command(const YAML::Node& item, const std::string& file) {
  const YamlFields outer(item, file, "a command", {"straight", "turn", "climb", "helix"});
  if (item.size() != 1) {
    outer.fail(item,
               "expected exactly one command per list entry, e.g. '- straight: {length_m: 10}'");
  }
  const std::string name = item.begin()->first.Scalar();
  const YAML::Node body = item.begin()->second;
  if (body.IsNull()) {
    outer.fail(body, fmt::format("expected a mapping for {}, got an empty value", name));
  }
  Command command;
  command.where = outer.where();
  if (name == "straight") {
    // (omega_n_1pm is read for resolve_command to refuse with its reason: a straight has no
    // curvature to filter.)
    const YamlFields f(body, file, "straight", {"length_m"}, {"omega_n_1pm"});
    command.kind =
        Straight{number_or_free(f, "length_m", &command, is_length, "a length in (0, 1e7] m",
                                [&] { return length_at(f, "length_m"); })};
    command.overrides.omega_n_1pm = f.optional_positive("omega_n_1pm");
  } else if (name == "turn") {
    const YamlFields f(body, file, "turn", with_settings({"angle_deg", "axis"}));
    Turn turn;
    turn.angle_deg = number_or_free(
        f, "angle_deg", &command, is_angle, "an angle other than 0 within +-1e5 deg",
        [&] { return angle_at(f, "angle_deg"); }, true);
    if (f.has("axis")) turn.axis_N = f.direction("axis");
    command.overrides = parse_overrides(f, &command);
    command.kind = turn;
  } else if (name == "climb") {
    const YamlFields f(body, file, "climb", with_settings({"by_deg", "to_deg"}));
    f.exclusive("by_deg", "to_deg");
    Climb climb;
    if (f.has("by_deg")) {
      climb.by_deg = number_or_free(
          f, "by_deg", &command, is_angle, "an angle other than 0 within +-1e5 deg",
          [&] { return angle_at(f, "by_deg"); }, true);
    } else if (f.has("to_deg")) {
      climb.to_deg = number_or_free(
          f, "to_deg", &command, [](double v) { return std::abs(v) < 90.0; },
          "an angle strictly between -90 and 90",
          [&] {
            const double to = f.number("to_deg");
            if (std::abs(to) >= 90.0) {
              f.fail(f.get("to_deg"), "expected to_deg strictly between -90 and 90");
            }
            return to;
          });
    } else {
      f.fail(body, "missing key 'by_deg' or 'to_deg' in climb");
    }
    command.overrides = parse_overrides(f, &command);
    command.kind = climb;
  } else {
    const YamlFields f(body, file, "helix",
                       {"angle_deg", "cylinder_radius_m", "axis", "omega_n_1pm"});
    Helix helix;
    helix.angle_deg = number_or_free(
        f, "angle_deg", &command, is_angle, "an angle other than 0 within +-1e5 deg",
        [&] { return angle_at(f, "angle_deg"); }, true);
    helix.cylinder_radius_m =
        number_or_free(f, "cylinder_radius_m", &command, is_positive, "a radius > 0 m",
                       [&] { return f.positive("cylinder_radius_m"); });
    if (f.has("axis")) helix.axis_N = f.direction("axis");
    command.kind = helix;
    command.overrides.omega_n_1pm = f.optional_positive("omega_n_1pm");
  }
  return command;
}

// A position (`what`: "a start", "a gate", "an end") within 1e7 m of the origin in every axis [m].
Eigen::Vector3d bounded_position(const YamlFields& f, const char* what) {
  const Eigen::Vector3d p = f.vector("position_m");
  if (p.cwiseAbs().maxCoeff() > kMaxLength_m) {
    f.fail_at("position_m", fmt::format("expected {} position within 1e7 m of the origin", what));
  }
  return p;
}

StartPose parse_start(const YamlFields& f) {
  StartPose start;
  if (f.has("position_m")) start.position_m = bounded_position(f, "a start");
  start.settled = f.boolean("settled", false);
  f.exclusive("heading_deg", "direction");
  f.exclusive("climb_deg", "direction");
  if (f.has("direction")) {
    const Eigen::Vector3d d = f.direction("direction").normalized();
    start.heading_deg = std::atan2(d.y(), d.x()) * 180.0 / M_PI;
    start.climb_deg = std::asin(-d.z()) * 180.0 / M_PI;
  }
  if (f.has("heading_deg"))
    start.heading_deg = f.number_in("heading_deg", -kMaxAngle_deg, kMaxAngle_deg);
  if (f.has("climb_deg")) {
    start.climb_deg = f.number("climb_deg");
    if (std::abs(start.climb_deg) > 90.0) {
      f.fail(f.get("climb_deg"), "expected climb_deg between -90 and 90");
    }
  }
  return start;
}

// A horizontal direction from a heading [deg]: north 0, east 90.
Eigen::Vector3d heading_direction(double heading_deg) {
  const double h = heading_deg * M_PI / 180.0;
  return {std::cos(h), std::sin(h), 0.0};
}

Gate parse_gate(const YAML::Node& node, const std::string& file) {
  const YamlFields f(node, file, "a gate",
                     {"position_m", "direction", "heading_deg", "tolerance_m"});
  Gate gate;
  gate.where = f.where();
  gate.position_m = bounded_position(f, "a gate");
  f.exclusive("direction", "heading_deg");
  if (f.has("direction")) gate.direction = f.direction("direction").normalized();
  if (f.has("heading_deg"))
    gate.direction = heading_direction(f.number_in("heading_deg", -kMaxAngle_deg, kMaxAngle_deg));
  if (f.has("tolerance_m")) gate.tolerance_m = f.number_in("tolerance_m", 1e-9, 1e3);
  return gate;
}

EndPose parse_end(const YAML::Node& node, const std::string& file) {
  const YamlFields f(node, file, "end", {"position_m", "heading_deg", "climb_deg"});
  EndPose end;
  end.where = f.where();
  if (f.has("position_m")) end.position_m = bounded_position(f, "an end");
  if (f.has("heading_deg"))
    end.heading_deg = f.number_in("heading_deg", -kMaxAngle_deg, kMaxAngle_deg);
  if (f.has("climb_deg")) end.climb_deg = f.number_in("climb_deg", -90.0, 90.0);
  if (!end.any())
    f.fail(f.get("position_m"), "expected position_m, heading_deg or climb_deg in end");
  return end;
}

// Defaults hold for every command, straights included, so they get the commands' bounds here.
Defaults parse_defaults(const YamlFields& f, Defaults d = {}) {
  if (const auto k = curvature_limit(f, nullptr)) d.kmax_1pm = *k;
  if (f.has("kmax_1pm") || f.has("radius_m")) {
    if (!(d.kmax_1pm >= 1e-6 && d.kmax_1pm <= 1e3)) {
      f.fail_at(f.has("kmax_1pm") ? "kmax_1pm" : "radius_m",
                "expected a radius in [1e-3, 1e6] m (kmax_1pm in [1e-6, 1e3])");
    }
  }
  if (f.has("omega_n_1pm")) d.omega_n_1pm = f.number_in("omega_n_1pm", 1e-4, 1e3);
  if (f.has("step_m")) d.step_m = f.number_in("step_m", kMinStepM, kMaxStepM);
  if (f.has("ramp_m")) {
    d.ramp_m = f.number("ramp_m");
    if (d.ramp_m < 0.0) f.fail(f.get("ramp_m"), "expected ramp_m >= 0");
  }
  return d;
}

}  // namespace

Script parse_script(const std::string& yaml_text, const std::string& file_name) {
  const YAML::Node root = parse_yaml(yaml_text, file_name);
  if (!root.IsMap()) {
    throw InputError({file_name, 1, 1}, "expected a mapping with at least 'commands'");
  }
  const YamlFields top(root, file_name, "the script",
                       {"name", "closed", "start", "defaults", "commands", "gates", "end"});
  Script script;
  script.where = {file_name, 0, 0};
  if (top.has("name")) script.name = top.text("name");
  script.closed = top.boolean("closed", false);
  if (top.has("closed")) script.closed_where = top.location(root["closed"]);
  if (top.has("gates")) {
    const YAML::Node gates = root["gates"];
    if (!gates.IsSequence() || gates.size() == 0) {
      top.fail(gates, "expected a non-empty list of gates, e.g. '- {position_m: [40, 0, -10]}'");
    }
    refuse_empty_entries(gates, yaml_text, file_name, "a gate");
    for (const YAML::Node& g : gates) script.gates.push_back(parse_gate(g, file_name));
  }
  if (top.has("end")) script.end = parse_end(top.mapping("end"), file_name);
  if (top.has("start")) {
    script.start =
        parse_start(YamlFields(top.mapping("start"), file_name, "start",
                               {"position_m", "heading_deg", "climb_deg", "direction", "settled"}));
  }
  if (top.has("defaults")) {
    script.defaults = parse_defaults(
        YamlFields(top.mapping("defaults"), file_name, "defaults", with_settings({"step_m"})));
  }
  const YAML::Node commands = root["commands"];
  if (!commands) top.fail(root, "missing key 'commands' (a list of path commands)");
  if (!commands.IsSequence() || commands.size() == 0) {
    top.fail(commands, "expected a non-empty list of commands for 'commands'");
  }
  refuse_empty_entries(commands, yaml_text, file_name, "a command");
  for (const YAML::Node& item : commands) script.commands.push_back(parse_command(item, file_name));
  return script;
}

std::string read_text_file(const std::string& path, std::size_t max_bytes) {
  return read_text_file(path, [max_bytes](const std::string&) { return max_bytes; });
}

std::string read_text_file(const std::string& path,
                           const std::function<std::size_t(const std::string& head)>& limit_for) {
  constexpr std::size_t kHead = std::size_t{1} << 16;
  std::optional<std::size_t> limit;
  const std::string name = path == "-" ? "<stdin>" : path;
  const int fd = path == "-" ? STDIN_FILENO : ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    throw InputError(
        fmt::format("{}: cannot open file for reading: {}", name, std::strerror(errno)));
  }
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
    if (fd != STDIN_FILENO) ::close(fd);
    throw InputError(fmt::format("{}: is a folder; expected a file", name));
  }
  std::string text;
  std::array<char, 1 << 16> chunk{};
  while (true) {
    const ssize_t n = ::read(fd, chunk.data(), chunk.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      if (fd != STDIN_FILENO) ::close(fd);
      throw InputError(fmt::format("{}: read error: {}", name, std::strerror(error)));
    }
    if (n == 0) break;
    text.append(chunk.data(), static_cast<std::size_t>(n));
    if (!limit && text.size() >= kHead) limit = limit_for(text);
    if (limit && text.size() > *limit) {
      if (fd != STDIN_FILENO) ::close(fd);
      throw InputError(
          fmt::format("{}: larger than {} MiB; expected a smaller text file", name, *limit >> 20));
    }
  }
  if (fd != STDIN_FILENO) ::close(fd);
  // A UTF-8 byte-order mark (some Windows editors write one) is not part of the text.
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
  return text;
}

void reject_binary_input(const std::string& text, const std::string& name) {
  if (text.rfind("\x89MCAP", 0) == 0) {
    throw InputError(
        fmt::format("{}: is an MCAP file; expected text (a YAML script or vehicle, or "
                    "a CSV)",
                    name));
  }
}

Script load_script(const std::string& path) {
  const std::string text = read_text_file(path);
  const std::string name = path == "-" ? "<stdin>" : path;
  reject_binary_input(text, name);
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text.compare(first, 4, "l_m,") == 0) {
    throw InputError(
        fmt::format("{}: a path CSV (pathc's output), not a script; expected a "
                    "script (YAML): pathcheck and pathsim read path CSVs",
                    name));
  }
  return parse_script(text, name);
}

namespace {

// value, or the bound of r it is just outside of by rounding (1 / (1 / radius) may be).
double rounded_into(double value, const FreeRange& r) {
  constexpr double kRounding = 1e-12;
  if (value < r.min && r.min - value <= kRounding * std::abs(r.min)) return r.min;
  if (value > r.max && value - r.max <= kRounding * std::abs(r.max)) return r.max;
  return value;
}

// "key: value", or (with_free, when the command leaves key free) "key: {free: [MIN, MAX],
// start: value}".
std::string entry(const Command& c, const std::string& key, double value, bool with_free) {
  if (with_free) {
    for (const FreeRange& r : c.free) {
      if (r.key == key) {
        return fmt::format("{}: {{free: [{}, {}], start: {}}}", key, r.min, r.max,
                           rounded_into(value, r));
      }
    }
  }
  return fmt::format("{}: {}", key, value);
}

bool is_free(const Command& c, const std::string& key) {
  return std::any_of(c.free.begin(), c.free.end(),
                     [&](const FreeRange& r) { return r.key == key; });
}

void append_settings(std::string& out, const Command& c, bool with_free) {
  const CommandOverrides& o = c.overrides;
  if (o.kmax_1pm) {
    out += fmt::format(", {}", with_free && is_free(c, "radius_m")
                                   ? entry(c, "radius_m", 1.0 / *o.kmax_1pm, true)
                                   : entry(c, "kmax_1pm", *o.kmax_1pm, with_free));
  }
  if (o.omega_n_1pm) out += fmt::format(", omega_n_1pm: {}", *o.omega_n_1pm);
  if (o.ramp_m) out += fmt::format(", ramp_m: {}", *o.ramp_m);
}

std::string vector_text(const Eigen::Vector3d& v) {
  return fmt::format("[{}, {}, {}]", v.x(), v.y(), v.z());
}

}  // namespace

std::string format_command(const Command& command, bool with_free) {
  const auto number = [&](const std::string& key, double value) {
    return entry(command, key, value, with_free);
  };
  std::string line;
  if (const auto* s = std::get_if<Straight>(&command.kind)) {
    line = fmt::format("straight: {{{}", number("length_m", s->length_m));
  } else if (const auto* t = std::get_if<Turn>(&command.kind)) {
    line = fmt::format("turn: {{{}, axis: {}", number("angle_deg", t->angle_deg),
                       vector_text(t->axis_N));
  } else if (const auto* c = std::get_if<Climb>(&command.kind)) {
    line = fmt::format("climb: {{{}",
                       c->by_deg ? number("by_deg", *c->by_deg) : number("to_deg", *c->to_deg));
  } else {
    const Helix& h = std::get<Helix>(command.kind);
    line = fmt::format("helix: {{{}, {}, axis: {}", number("angle_deg", h.angle_deg),
                       number("cylinder_radius_m", h.cylinder_radius_m), vector_text(h.axis_N));
  }
  append_settings(line, command, with_free);
  return line + "}";
}

Command parse_command_text(const std::string& yaml_text, const std::string& file_name) {
  return parse_command(parse_yaml(yaml_text, file_name), file_name);
}

Gate parse_gate_text(const std::string& yaml_text, const std::string& file_name) {
  return parse_gate(parse_yaml(yaml_text, file_name), file_name);
}

EndPose parse_end_text(const std::string& yaml_text, const std::string& file_name) {
  return parse_end(parse_yaml(yaml_text, file_name), file_name);
}

Defaults parse_defaults_text(const std::string& yaml_text, const std::string& file_name,
                             const Defaults& base) {
  const YAML::Node node = parse_yaml(yaml_text, file_name);
  return parse_defaults(YamlFields(node, file_name, "defaults", with_settings({"step_m"})), base);
}

std::string format_script(const Script& script, bool with_free) {
  std::string out;
  if (!script.name.empty()) out += fmt::format("name: {}\n", yaml_double_quoted(script.name));
  out += fmt::format("closed: {}\n", script.closed ? "true" : "false");
  out +=
      fmt::format("start:\n  position_m: {}\n  heading_deg: {}\n  climb_deg: {}\n  settled: {}\n",
                  vector_text(script.start.position_m), script.start.heading_deg,
                  script.start.climb_deg, script.start.settled ? "true" : "false");
  const Defaults& d = script.defaults;
  out += fmt::format("defaults:\n  kmax_1pm: {}\n  omega_n_1pm: {}\n  ramp_m: {}\n  step_m: {}\n",
                     d.kmax_1pm, d.omega_n_1pm, d.ramp_m, d.step_m);
  out += "commands:\n";
  for (const Command& command : script.commands) {
    out += fmt::format("  - {}\n", format_command(command, with_free));
  }
  if (!script.gates.empty()) out += "gates:\n";
  for (const Gate& g : script.gates) {
    out += fmt::format("  - {{position_m: {}", vector_text(g.position_m));
    if (g.direction) out += fmt::format(", direction: {}", vector_text(*g.direction));
    out += fmt::format(", tolerance_m: {}}}\n", g.tolerance_m);
  }
  if (script.end.any()) {
    out += "end:\n";
    if (script.end.position_m) {
      out += fmt::format("  position_m: {}\n", vector_text(*script.end.position_m));
    }
    if (script.end.heading_deg) out += fmt::format("  heading_deg: {}\n", *script.end.heading_deg);
    if (script.end.climb_deg) out += fmt::format("  climb_deg: {}\n", *script.end.climb_deg);
  }
  return out;
}

}  // namespace qpath
