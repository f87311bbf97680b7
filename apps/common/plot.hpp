#pragma once
// Running the gnuplot scripts of share/plot/ from a tool (the tools write the CSV, gnuplot draws).

#include <cstdlib>
#include <filesystem>
#include <string>

#include <fmt/format.h>

#include "qpath/io/path_csv.hpp"
#include "qpath/path.hpp"

namespace qpath::apps {

//! The share/ folder of this checkout (set at build time).
inline std::string share_dir() {
  return QPATH_SHARE_DIR;
}

//! A word for /bin/sh, single-quoted.
inline std::string shell_quote(const std::string& word) {
  std::string out = "'";
  for (char c : word) out += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

//! Draws the plots of `kind` (path, check, sim) of a CSV into PREFIX_*.png/.svg with
//! share/plot/qpath-plot; returns its exit code (0 ok).
inline int plot_csv(const std::string& kind, const std::string& csv, const std::string& prefix,
                    const std::string& title) {
  const std::string command =
      fmt::format("{} {} {} {} {}", shell_quote(share_dir() + "/plot/qpath-plot"),
                  shell_quote(kind), shell_quote(csv), shell_quote(prefix), shell_quote(title));
  const int status = std::system(command.c_str());
  return status == 0 ? 0 : 1;
}

//! Writes DIR/NAME_path.csv and draws it into DIR/NAME_path_*.png/.svg; returns the CSV's name.
//! Throws InputError if plotting fails.
inline std::string plot_path(const Path& path, const std::string& dir, const std::string& name) {
  std::filesystem::create_directories(dir);
  const std::string csv = dir + "/" + name + "_path.csv";
  OutputFile out(csv);
  write_path_csv(path, out);
  out.commit();
  if (plot_csv("path", csv, dir + "/" + name + "_path", name) != 0) {
    throw InputError("plotting failed (is gnuplot installed?)");
  }
  return csv;
}

}  // namespace qpath::apps
