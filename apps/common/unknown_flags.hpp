#pragma once
// What a tool says of a flag it does not have: its name, and the tool's own flag it most likely
// meant ("unknown flag --spede; did you mean --speed?"), where CLI11 said only "The following
// arguments were not expected: 8 --spede", listing the flag's value first.

#include <algorithm>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

namespace qpath::apps {

//! Edits (insertions, deletions, substitutions, swaps of neighbours) from a to b.
inline std::size_t edit_distance(std::string_view a, std::string_view b) {
  // Rows of the optimal string alignment distance, two before and one before.
  std::vector<std::size_t> before2(b.size() + 1), before(b.size() + 1), row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) before[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitution = before[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      row[j] = std::min({before[j] + 1, row[j - 1] + 1, substitution});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        row[j] = std::min(row[j], before2[j - 2] + 1);
      }
    }
    before2.swap(before);
    before.swap(row);
  }
  return before[b.size()];
}

//! The first --name on the command line (before a bare "--") that is none of app's long flags.
inline std::optional<std::string> first_unknown_flag(const CLI::App& app, int argc, char** argv) {
  std::vector<std::string> known;
  for (const CLI::Option* option : app.get_options()) {
    for (const std::string& name : option->get_lnames()) known.push_back(name);
  }
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--") break;
    if (arg.size() < 3 || arg.substr(0, 2) != "--") continue;
    const std::string name(arg.substr(2, arg.find('=') - 2));
    if (std::find(known.begin(), known.end(), name) == known.end()) return name;
  }
  return std::nullopt;
}

//! "unknown flag --NAME" for the first flag app does not have, with the nearest of its own where
//! one is within a third of the name's letters (at least two edits); nothing if every --flag is
//! one of app's (the unexpected argument is then something else, CLI11's message says what).
inline std::optional<std::string> unknown_flag_message(const CLI::App& app, int argc, char** argv) {
  const std::optional<std::string> unknown = first_unknown_flag(app, argc, argv);
  if (!unknown) return std::nullopt;
  const std::size_t allowed = std::max<std::size_t>(2, unknown->size() / 3);
  std::string nearest;
  std::size_t best = allowed + 1;
  for (const CLI::Option* option : app.get_options()) {
    for (const std::string& name : option->get_lnames()) {
      const std::size_t d = edit_distance(*unknown, name);
      if (d < best) {
        best = d;
        nearest = name;
      }
    }
  }
  if (nearest.empty()) return fmt::format("unknown flag --{}", *unknown);
  return fmt::format("unknown flag --{}; did you mean --{}?", *unknown, nearest);
}

}  // namespace qpath::apps
