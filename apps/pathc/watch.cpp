#include "watch.hpp"
#include "../common/messages.hpp"

#include <chrono>
#include <csignal>
#include <filesystem>
#include <thread>

#include <fmt/format.h>

#include "qpath/source_location.hpp"

namespace qpath::apps {

namespace {

// Set by the signal handler; the only way a signal can talk to the loop.
volatile std::sig_atomic_t stop_requested = 0;

void request_stop(int) {
  stop_requested = 1;
}

// What identifies a version of the file: modification time and size (empty while missing).
std::string file_version(const std::string& path) {
  std::error_code error;
  const auto time = std::filesystem::last_write_time(path, error);
  if (error) return {};
  const auto size = std::filesystem::file_size(path, error);
  return fmt::format("{}:{}", time.time_since_epoch().count(), error ? 0 : size);
}

}  // namespace

int run_watch(const std::string& script_path, const std::function<void()>& compile) {
  stop_requested = 0;
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  qpath::apps::message("watching {} (Ctrl-C to stop)\n", script_path);
  std::string seen = "never";
  while (!stop_requested) {
    const std::string now = file_version(script_path);
    if (now != seen) {
      seen = now;
      if (now.empty()) {
        qpath::apps::message("{}: waiting for the file to exist\n", script_path);
      } else {
        try {
          compile();
        } catch (const InputError& e) {
          // (Ctrl-C reaches the plotting child too, which then fails: that is the stop's doing.)
          if (stop_requested) {
            qpath::apps::message("{}: the compile stopped by Ctrl-C did not finish ({})\n",
                                 script_path, e.what());
          } else {
            qpath::apps::message("pathc: error: {}\n", e.what());
          }
        }
      }
      std::fflush(stderr);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  qpath::apps::message("stopped watching {}\n", script_path);
  return 0;
}

}  // namespace qpath::apps
