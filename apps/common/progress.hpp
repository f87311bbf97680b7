#pragma once
// Progress of a long run on stderr: shown only when stderr is a terminal and the run has already
// taken a second (QPATH_PROGRESS_DELAY seconds, as git's GIT_PROGRESS_DELAY), updated at most five
// times a second, erased when done. Silent in pipes and CI.

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <fmt/format.h>

#include "messages.hpp"

namespace qpath::apps {

class Progress {
 public:
  //! A progress line named label; enabled = false (the tools' --quiet) never shows one.
  explicit Progress(std::string label, bool enabled = true)
      : label_(std::move(label)),
        terminal_(enabled && ::isatty(STDERR_FILENO) != 0),
        delay_(delay_from_environment()),
        start_(std::chrono::steady_clock::now()),
        last_(start_) {}
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  //! Erases the progress line if one was shown.
  ~Progress() { erase(); }

  //! Erases the progress line now (before a message that follows it), if one is shown.
  void erase() {
    if (shown_) qpath::apps::message("\r{:{}}\r", "", std::max(width_, label_.size() + 24));
    shown_ = false;
  }

  //! Reports how far the run is, fraction in [0, 1].
  void update(double fraction) { update(fraction, ""); }

  //! The same with a detail after the percentage, e.g. "37/160 flights".
  void update(double fraction, const std::string& detail) {
    if (!terminal_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - start_ < delay_ || now - last_ < std::chrono::milliseconds(200)) {
      return;
    }
    last_ = now;
    shown_ = true;
    const std::string line =
        fmt::format("\r{}: {:3.0f} %{}{}", label_, 100.0 * std::clamp(fraction, 0.0, 1.0),
                    detail.empty() ? "" : ", ", detail);
    width_ = std::max(width_, line.size());
    qpath::apps::message("{:{}}", line, width_);
    std::fflush(stderr);
  }

  //! Seconds since the run began.
  double elapsed_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  static std::chrono::duration<double> delay_from_environment() {
    const char* text = std::getenv("QPATH_PROGRESS_DELAY");
    char* end = nullptr;
    const double seconds = text ? std::strtod(text, &end) : 1.0;
    const bool valid = text == nullptr || (end != text && *end == '\0' && seconds >= 0.0);
    return std::chrono::duration<double>(valid ? seconds : 1.0);
  }

  std::string label_;
  bool terminal_;
  std::chrono::duration<double> delay_;
  bool shown_ = false;
  std::size_t width_ = 0;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace qpath::apps
