#include "qpath/script.hpp"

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

}  // namespace qpath
