#pragma once
// Independent tasks on several threads: each index runs once and writes its own result, so the
// outcome does not depend on the number of threads or on their timing.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace qpath {

//! The threads to use when `requested` are asked for: 0 means every core the machine reports
//! (at least 1).
inline unsigned thread_count(unsigned requested) {
  if (requested > 0) return requested;
  return std::max(1u, std::thread::hardware_concurrency());
}

//! Calls task(i) for every i in [0, n), on up to thread_count(threads) threads (the caller's
//! among them), and returns when all have returned. Indices are handed out in increasing order.
//! Once a task throws, no further indices start, and the first exception is rethrown here.
template <class Task>
void parallel_for(std::size_t n, unsigned threads, const Task& task) {
  const std::size_t workers = std::min<std::size_t>(thread_count(threads), n);
  if (workers <= 1) {
    for (std::size_t i = 0; i < n; ++i) task(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr first_error;
  std::mutex error_mutex;
  const auto work = [&] {
    for (std::size_t i = next++; i < n && !failed; i = next++) {
      try {
        task(i);
      } catch (...) {
        const std::lock_guard lock(error_mutex);
        if (!first_error) first_error = std::current_exception();
        failed = true;
      }
    }
  };
  {
    std::vector<std::jthread> helpers;
    for (std::size_t t = 1; t < workers; ++t) helpers.emplace_back(work);
    work();
  }  // (the helpers join here)
  if (first_error) std::rethrow_exception(first_error);
}

}  // namespace qpath
