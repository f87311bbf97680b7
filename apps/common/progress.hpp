#pragma once
// Progress of a long run on stderr: shown only when stderr is a terminal and the run has already
// taken a second, updated at most five times a second, erased when done. Silent in pipes and CI.

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include <fmt/format.h>

namespace qpath::apps {

class Progress {
 public:
  explicit Progress(std::string label)
      : label_(std::move(label)),
        terminal_(::isatty(STDERR_FILENO) != 0),
        start_(std::chrono::steady_clock::now()),
        last_(start_) {}
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  //! Erases the progress line if one was shown.
  ~Progress() {
    if (shown_) fmt::print(stderr, "\r{:{}}\r", "", label_.size() + 24);
  }

  //! Reports how far the run is, fraction in [0, 1].
  void update(double fraction) {
    if (!terminal_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - start_ < std::chrono::seconds(1) || now - last_ < std::chrono::milliseconds(200)) {
      return;
    }
    last_ = now;
    shown_ = true;
    fmt::print(stderr, "\r{}: {:3.0f} %", label_, 100.0 * std::clamp(fraction, 0.0, 1.0));
    std::fflush(stderr);
  }

 private:
  std::string label_;
  bool terminal_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace qpath::apps
