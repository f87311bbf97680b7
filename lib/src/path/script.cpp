#include "qpath/path/script.hpp"

#include <stdexcept>

namespace qpath {

std::string command_name(const CommandKind& kind) {
  struct Namer {
    std::string operator()(const Straight&) const { return "straight"; }
    std::string operator()(const Turn&) const { return "turn"; }
    std::string operator()(const Climb&) const { return "climb"; }
    std::string operator()(const Helix&) const { return "helix"; }
  };
  return std::visit(Namer{}, kind);
}

std::size_t Script::free_count() const {
  std::size_t n = 0;
  for (const Command& c : commands) n += c.free.size();
  return n;
}

namespace {

// The number a key of a command stands for (radius_m is kept as kmax_1pm = 1 / radius).
double* number_of(Command& c, const std::string& key) {
  if (auto* s = std::get_if<Straight>(&c.kind); s && key == "length_m") return &s->length_m;
  if (auto* t = std::get_if<Turn>(&c.kind); t && key == "angle_deg") return &t->angle_deg;
  if (auto* h = std::get_if<Helix>(&c.kind)) {
    if (key == "angle_deg") return &h->angle_deg;
    if (key == "cylinder_radius_m") return &h->cylinder_radius_m;
  }
  if (auto* m = std::get_if<Climb>(&c.kind)) {
    if (key == "by_deg" && m->by_deg) return &*m->by_deg;
    if (key == "to_deg" && m->to_deg) return &*m->to_deg;
  }
  if (key == "kmax_1pm" || key == "radius_m") {
    if (!c.overrides.kmax_1pm) c.overrides.kmax_1pm = 0.0;
    return &*c.overrides.kmax_1pm;
  }
  return nullptr;
}

}  // namespace

double free_value(const Command& command, const std::string& key) {
  Command copy = command;
  const double* value = number_of(copy, key);
  if (!value)
    throw std::invalid_argument("free_value: no " + key + " in " + command_name(command.kind));
  return key == "radius_m" ? 1.0 / *value : *value;
}

void set_free_value(Command& command, const std::string& key, double value) {
  double* number = number_of(command, key);
  if (!number) {
    throw std::invalid_argument("set_free_value: no " + key + " in " + command_name(command.kind));
  }
  *number = key == "radius_m" ? 1.0 / value : value;
}

}  // namespace qpath
