#include "qpath/io/script_yaml.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "qpath/io/yaml_fields.hpp"

namespace qpath {

namespace {

const std::set<std::string> kTurnSettings = {"kmax_1pm", "radius_m", "omega_n_1pm", "ramp_m"};

std::set<std::string> with_settings(std::set<std::string> keys,
                                    const std::set<std::string>& settings = kTurnSettings) {
  keys.insert(settings.begin(), settings.end());
  return keys;
}

// kmax_1pm or radius_m (= 1 / kmax), if either is given.
std::optional<double> curvature_limit(const YamlFields& f) {
  f.exclusive("kmax_1pm", "radius_m");
  if (f.has("radius_m")) return 1.0 / f.positive("radius_m");
  return f.optional_positive("kmax_1pm");
}

CommandOverrides parse_overrides(const YamlFields& f) {
  CommandOverrides o;
  o.kmax_1pm = curvature_limit(f);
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
  Command command;
  command.where = outer.where();
  if (name == "straight") {
    const YamlFields f(body, file, "straight", {"length_m", "omega_n_1pm"});
    command.kind = Straight{f.positive("length_m")};
    command.overrides.omega_n_1pm = f.optional_positive("omega_n_1pm");
  } else if (name == "turn") {
    const YamlFields f(body, file, "turn", with_settings({"angle_deg", "axis"}));
    Turn turn;
    turn.angle_deg = f.nonzero("angle_deg");
    if (f.has("axis")) turn.axis_N = f.direction("axis");
    command.kind = turn;
    command.overrides = parse_overrides(f);
  } else if (name == "climb") {
    const YamlFields f(body, file, "climb", with_settings({"by_deg", "to_deg"}));
    f.exclusive("by_deg", "to_deg");
    Climb climb;
    if (f.has("by_deg")) {
      climb.by_deg = f.nonzero("by_deg");
    } else if (f.has("to_deg")) {
      climb.to_deg = f.number("to_deg");
      if (std::abs(*climb.to_deg) >= 90.0) {
        f.fail(f.get("to_deg"), "expected to_deg strictly between -90 and 90");
      }
    } else {
      f.fail(body, "missing key 'by_deg' or 'to_deg' in climb");
    }
    command.kind = climb;
    command.overrides = parse_overrides(f);
  } else {
    const YamlFields f(body, file, "helix",
                       {"angle_deg", "cylinder_radius_m", "axis", "omega_n_1pm"});
    Helix helix;
    helix.angle_deg = f.nonzero("angle_deg");
    helix.cylinder_radius_m = f.positive("cylinder_radius_m");
    if (f.has("axis")) helix.axis_N = f.direction("axis");
    command.kind = helix;
    command.overrides.omega_n_1pm = f.optional_positive("omega_n_1pm");
  }
  return command;
}

StartPose parse_start(const YamlFields& f) {
  StartPose start;
  if (f.has("position_m")) start.position_m = f.vector("position_m");
  start.settled = f.boolean("settled", false);
  f.exclusive("heading_deg", "direction");
  f.exclusive("climb_deg", "direction");
  if (f.has("direction")) {
    const Eigen::Vector3d d = f.direction("direction").normalized();
    start.heading_deg = std::atan2(d.y(), d.x()) * 180.0 / M_PI;
    start.climb_deg = std::asin(-d.z()) * 180.0 / M_PI;
  }
  if (f.has("heading_deg")) start.heading_deg = f.number("heading_deg");
  if (f.has("climb_deg")) {
    start.climb_deg = f.number("climb_deg");
    if (std::abs(start.climb_deg) > 90.0) {
      f.fail(f.get("climb_deg"), "expected climb_deg between -90 and 90");
    }
  }
  return start;
}

Defaults parse_defaults(const YamlFields& f, Defaults d = {}) {
  if (const auto k = curvature_limit(f)) d.kmax_1pm = *k;
  if (const auto w = f.optional_positive("omega_n_1pm")) d.omega_n_1pm = *w;
  if (const auto s = f.optional_positive("step_m")) d.step_m = *s;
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
                       {"name", "closed", "start", "defaults", "commands"});
  Script script;
  script.where = {file_name, 0, 0};
  if (top.has("name")) script.name = top.text("name");
  script.closed = top.boolean("closed", false);
  if (top.has("start")) {
    script.start =
        parse_start(YamlFields(root["start"], file_name, "start",
                               {"position_m", "heading_deg", "climb_deg", "direction", "settled"}));
  }
  if (top.has("defaults")) {
    script.defaults = parse_defaults(
        YamlFields(root["defaults"], file_name, "defaults", with_settings({"step_m"})));
  }
  const YAML::Node commands = root["commands"];
  if (!commands) top.fail(root, "missing key 'commands' (a list of path commands)");
  if (!commands.IsSequence() || commands.size() == 0) {
    top.fail(commands, "expected a non-empty list of commands for 'commands'");
  }
  for (const YAML::Node& item : commands) script.commands.push_back(parse_command(item, file_name));
  return script;
}

std::string read_text_file(const std::string& path, std::size_t max_bytes) {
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
    if (text.size() + static_cast<std::size_t>(n) > max_bytes) {
      if (fd != STDIN_FILENO) ::close(fd);
      throw InputError(fmt::format("{}: larger than {} MiB; expected a smaller text file", name,
                                   max_bytes >> 20));
    }
    text.append(chunk.data(), static_cast<std::size_t>(n));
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
  reject_binary_input(text, path == "-" ? "<stdin>" : path);
  return parse_script(text, path == "-" ? "<stdin>" : path);
}

namespace {

void append_settings(std::string& out, const CommandOverrides& o) {
  if (o.kmax_1pm) out += fmt::format(", kmax_1pm: {}", *o.kmax_1pm);
  if (o.omega_n_1pm) out += fmt::format(", omega_n_1pm: {}", *o.omega_n_1pm);
  if (o.ramp_m) out += fmt::format(", ramp_m: {}", *o.ramp_m);
}

std::string vector_text(const Eigen::Vector3d& v) {
  return fmt::format("[{}, {}, {}]", v.x(), v.y(), v.z());
}

}  // namespace

std::string format_command(const Command& command) {
  std::string line;
  if (const auto* s = std::get_if<Straight>(&command.kind)) {
    line = fmt::format("straight: {{length_m: {}", s->length_m);
  } else if (const auto* t = std::get_if<Turn>(&command.kind)) {
    line = fmt::format("turn: {{angle_deg: {}, axis: {}", t->angle_deg, vector_text(t->axis_N));
  } else if (const auto* c = std::get_if<Climb>(&command.kind)) {
    line = c->by_deg ? fmt::format("climb: {{by_deg: {}", *c->by_deg)
                     : fmt::format("climb: {{to_deg: {}", *c->to_deg);
  } else {
    const Helix& h = std::get<Helix>(command.kind);
    line = fmt::format("helix: {{angle_deg: {}, cylinder_radius_m: {}, axis: {}", h.angle_deg,
                       h.cylinder_radius_m, vector_text(h.axis_N));
  }
  append_settings(line, command.overrides);
  return line + "}";
}

Command parse_command_text(const std::string& yaml_text, const std::string& file_name) {
  return parse_command(parse_yaml(yaml_text, file_name), file_name);
}

Defaults parse_defaults_text(const std::string& yaml_text, const std::string& file_name,
                             const Defaults& base) {
  const YAML::Node node = parse_yaml(yaml_text, file_name);
  return parse_defaults(YamlFields(node, file_name, "defaults", with_settings({"step_m"})), base);
}

std::string format_script(const Script& script) {
  std::string out;
  if (!script.name.empty()) out += fmt::format("name: \"{}\"\n", script.name);
  out += fmt::format("closed: {}\n", script.closed ? "true" : "false");
  out +=
      fmt::format("start:\n  position_m: {}\n  heading_deg: {}\n  climb_deg: {}\n  settled: {}\n",
                  vector_text(script.start.position_m), script.start.heading_deg,
                  script.start.climb_deg, script.start.settled ? "true" : "false");
  const Defaults& d = script.defaults;
  out += fmt::format("defaults:\n  kmax_1pm: {}\n  omega_n_1pm: {}\n  ramp_m: {}\n  step_m: {}\n",
                     d.kmax_1pm, d.omega_n_1pm, d.ramp_m, d.step_m);
  out += "commands:\n";
  for (const Command& command : script.commands) out += "  - " + format_command(command) + "\n";
  return out;
}

}  // namespace qpath
