#pragma once
// Running the gnuplot scripts of share/plot/ from a tool (the tools write the CSV, gnuplot draws).

#include <spawn.h>
#include <sys/wait.h>
#include <cerrno>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "share_dir.hpp"

#include "qpath/io/csv/path_csv.hpp"
#include "qpath/path/path.hpp"

namespace qpath::apps {

//! Draws the plots of `kind` (path, check, sim) of a CSV into PREFIX_*.png/.svg with
//! share/plot/qpath-plot; returns its exit code (0 ok). The script runs as a child process
//! (posix_spawn, not std::system, which would ignore Ctrl-C while it draws).
inline int plot_csv(const std::string& kind, const std::string& csv, const std::string& prefix,
                    const std::string& title) {
  const std::string script = share_dir() + "/plot/qpath-plot";
  std::vector<std::string> words = {script, kind, csv, prefix, title};
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  pid_t child = 0;
  if (::posix_spawn(&child, script.c_str(), nullptr, nullptr, argv.data(), environ) != 0) return 1;
  int status = 0;
  while (::waitpid(child, &status, 0) < 0) {
    if (errno != EINTR) return 1;
  }
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? 0 : 1;
}

//! Makes the plot folder (or another output folder: what) and its parents if need be; throws
//! InputError if it cannot.
inline void make_plot_folder(const std::string& dir, const std::string& what = "plot folder") {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error || !std::filesystem::is_directory(dir)) {
    throw InputError(fmt::format("{}: cannot make the {}: {}", dir, what,
                                 error ? error.message() : "not a folder"));
  }
}

//! The plot folder of a run that may still fail: made at once (the outputs may go into it), and
//! what it made is removed again where still empty unless keep() is called (a failed run leaves
//! no empty folders behind).
class PlotFolder {
 public:
  explicit PlotFolder(const std::string& dir, const std::string& what = "plot folder") {
    for (std::filesystem::path p = dir; !p.empty() && !std::filesystem::exists(p);
         p = p.parent_path()) {
      made_.push_back(p);  // deepest first
    }
    make_plot_folder(dir, what);
  }
  PlotFolder(const PlotFolder&) = delete;
  PlotFolder& operator=(const PlotFolder&) = delete;
  ~PlotFolder() {
    std::error_code ignored;  // (a folder something was written into stays)
    for (const std::filesystem::path& p : made_) std::filesystem::remove(p, ignored);
  }
  //! The run succeeded: the folder stays.
  void keep() { made_.clear(); }

 private:
  std::vector<std::filesystem::path> made_;
};

//! The error of a plot of csv that plot_csv could not draw: which script failed, and where its
//! own messages are.
inline InputError plot_failure(const std::string& csv) {
  return InputError(
      fmt::format("{}: plotting failed: {}/plot/qpath-plot (gnuplot) did not draw it; its own "
                  "messages, if any, are above",
                  csv, share_dir()));
}

//! Writes DIR/NAME_path.csv and draws it into DIR/NAME_path_*.png/.svg; returns the CSV's name.
//! Throws InputError if the folder cannot be made or plotting fails.
inline std::string plot_path(const Path& path, const std::string& dir, const std::string& name) {
  make_plot_folder(dir);
  const std::string csv = dir + "/" + name + "_path.csv";
  OutputFile out(csv);
  write_path_csv(path, out);
  out.commit();
  if (plot_csv("path", csv, dir + "/" + name + "_path", name) != 0) {
    std::filesystem::remove(csv);  // (a failed plot leaves nothing of it)
    throw plot_failure(csv);
  }
  return csv;
}

}  // namespace qpath::apps
