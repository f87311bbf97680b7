#pragma once
// Flags given where the run would ignore them are refused: a flag that silently does nothing
// lets a user believe it did something (a seed that was not used, a log rate with no log).

#include <algorithm>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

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
  std::vector<const CLI::Option*> ok;
  for (const std::string_view name : allowed) ok.push_back(app.get_option(std::string(name)));
  for (const CLI::Option* option : app.get_options()) {
    if (option->count() == 0 || std::find(ok.begin(), ok.end(), option) != ok.end()) continue;
    throw InputError(fmt::format("{} {}", option->get_name(false, true), why));
  }
}

//! Refuses the MCAP writer's flags (--encoding, --compression, --chunk-size) unless an MCAP is
//! written, and --format unless an output it applies to is. output names that output ("-o
//! FILE"), mcap how it becomes an MCAP ("-o FILE ending in .mcap, or --format mcap").
inline void refuse_unused_format_flags(const CLI::App& app, bool writes_output, bool writes_mcap,
                                       std::string_view output, std::string_view mcap) {
  refuse_unless(app, writes_output, {"--format"},
                fmt::format("chooses the output's format; expected {}", output));
  refuse_unless(app, writes_mcap, {"--encoding", "--compression", "--chunk-size"},
                fmt::format("is for MCAP output; expected {}", mcap));
}

}  // namespace qpath::apps
