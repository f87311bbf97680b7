#pragma once
// Flags given where the run would ignore them are refused: a flag that silently does nothing
// lets a user believe it did something (a seed that was not used, a log rate with no log).

#include <initializer_list>
#include <string>
#include <string_view>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "qpath/source_location.hpp"

namespace qpath::apps {

//! Throws InputError "FLAG WHY" for the first of flags given on app's command line, unless
//! used (the mode the flags belong to runs).
inline void refuse_unless(const CLI::App& app, bool used,
                          std::initializer_list<std::string_view> flags, std::string_view why) {
  if (used) return;
  for (const std::string_view flag : flags) {
    if (app.count(std::string(flag)) > 0) throw InputError(fmt::format("{} {}", flag, why));
  }
}

//! Throws InputError "FLAG WHY" for the first flag given on app's command line that is not one
//! of allowed (a mode that takes only these).
inline void refuse_all_but(const CLI::App& app, std::initializer_list<std::string_view> allowed,
                           std::string_view why) {
  for (const CLI::Option* option : app.get_options()) {
    const std::string name = option->get_name();
    if (option->count() == 0) continue;
    bool ok = false;
    for (const std::string_view a : allowed) ok = ok || name == a;
    if (!ok) throw InputError(fmt::format("{} {}", name, why));
  }
}

//! Refuses the MCAP writer's flags (--encoding, --compression, --chunk-size) unless an MCAP is
//! written, and --format unless an output it applies to is; expected names that output
//! ("-o FILE").
inline void refuse_unused_format_flags(const CLI::App& app, bool writes_output, bool writes_mcap,
                                       std::string_view expected) {
  refuse_unless(app, writes_output, {"--format"},
                fmt::format("chooses the output's format; expected {}", expected));
  refuse_unless(app, writes_mcap, {"--encoding", "--compression", "--chunk-size"},
                fmt::format("is for MCAP output; expected {} in MCAP (a name ending in .mcap, "
                            "or --format mcap)",
                            expected));
}

}  // namespace qpath::apps
