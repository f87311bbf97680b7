#pragma once
// Running the library's computations without the GIL, safely also in a (daemon) thread while
// the interpreter exits.
//
// CPython ends a thread that takes the GIL back during finalization with pthread_exit, whose
// forced unwinding runs the destructors of the frames it leaves: a joinable std::thread or
// pybind11's noexcept gil_scoped_release is std::terminate ("terminate called without an active
// exception"), and pybind11's dispatcher drops its references (a copied kwargs dict: freed)
// without the GIL, a fatal error. So no call of the module may take the GIL back once the
// interpreter has begun to exit. An atexit hook, which runs before finalization, marks the exit,
// stops the calls that can stop (simulate, sweep) and waits (at most 2 s) for the calls without
// the GIL to take it back; a call that ends after that never returns (the process is ending).
// Every call takes the GIL back by a plain call, never in a destructor, and a worker thread is
// owned by a guard that stops and joins it.
#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>
#include <type_traits>
#include <utility>

namespace qpath::python {

//! The module's calls that run without the GIL, and the interpreter's exit.
class CallsWithoutGil {
 public:
  //! With the GIL, before releasing it: one more call; stop (or null) is set when the
  //! interpreter exits.
  void begin(std::atomic<bool>* stop) {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++running_;
    if (stop) stops_.insert(stop);
    if (stop && exiting_) *stop = true;
  }
  //! Without the GIL, its computation over: returns where the call may take the GIL back; never
  //! once the interpreter is exiting (the thread waits for the process to end).
  void before_taking_gil(std::atomic<bool>* stop) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (stop) stops_.erase(stop);
    if (!exiting_) return;
    lock.unlock();
    for (;;) std::this_thread::sleep_for(std::chrono::hours(1));
  }
  //! With the GIL again: the call is over.
  void end() {
    const std::lock_guard<std::mutex> lock(mutex_);
    --running_;
    changed_.notify_all();
  }
  //! The interpreter exits: stops the calls that can stop and waits up to `limit` for every
  //! call to take the GIL back (without the GIL: they need it).
  void exit(std::chrono::milliseconds limit) {
    std::unique_lock<std::mutex> lock(mutex_);
    exiting_ = true;
    for (std::atomic<bool>* stop : stops_) *stop = true;
    changed_.wait_for(lock, limit, [this] { return running_ == 0; });
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::set<std::atomic<bool>*> stops_;
  std::size_t running_ = 0;
  bool exiting_ = false;
};

//! The module's calls (never destroyed: a parked thread may hold on to it while the process
//! ends).
inline CallsWithoutGil& calls_without_gil() {
  static CallsWithoutGil* calls = new CallsWithoutGil;
  return *calls;
}

//! Releases the GIL (a call of calls_without_gil(), with its stop flag or null); take() takes it
//! back. Its destructor takes nothing: it runs during a forced unwinding too.
class ReleasedGil {
 public:
  explicit ReleasedGil(std::atomic<bool>* stop = nullptr) : stop_(stop) {
    calls_without_gil().begin(stop_);
    saved_ = PyEval_SaveThread();
  }
  ReleasedGil(const ReleasedGil&) = delete;
  ReleasedGil& operator=(const ReleasedGil&) = delete;
  //! Takes the GIL back (or waits for the process to end, once the interpreter exits).
  void take() {
    calls_without_gil().before_taking_gil(stop_);
    PyEval_RestoreThread(saved_);
    calls_without_gil().end();
  }

 private:
  std::atomic<bool>* stop_;
  PyThreadState* saved_ = nullptr;
};

//! Runs f() with the GIL released and returns what it returns; its exception, if any, propagates
//! once the GIL is back.
template <class F>
auto without_gil(F&& f) -> decltype(f()) {
  using Result = decltype(f());
  std::exception_ptr failure;
  std::optional<std::conditional_t<std::is_void_v<Result>, bool, Result>> result;
  ReleasedGil released;
  try {
    if constexpr (std::is_void_v<Result>) {
      f();
    } else {
      result.emplace(f());
    }
  } catch (...) {
    failure = std::current_exception();
  }
  released.take();
  if (failure) std::rethrow_exception(failure);
  if constexpr (!std::is_void_v<Result>) return std::move(*result);
}

//! Registers the hook that stops the running calls when the interpreter exits, before it ends
//! the daemon threads (atexit hooks run first).
inline void stop_calls_at_exit() {
  pybind11::module_::import("atexit").attr("register")(pybind11::cpp_function([] {
    PyThreadState* const saved = PyEval_SaveThread();  // (the calls need the GIL to end)
    calls_without_gil().exit(std::chrono::seconds(2));
    PyEval_RestoreThread(saved);
  }));
}

//! Runs work(stop), which returns soon after stop is set, with the GIL released. In the main
//! thread it runs on a thread of its own while this one looks for Python's signals every 50 ms:
//! Ctrl-C sets stop and, once work has returned, raises its KeyboardInterrupt. (Python looks for
//! signals in its main thread only; in other threads work runs on the calling thread.) The
//! interpreter's exit sets stop too.
template <class Work>
void run_interruptibly(Work&& work) {
  std::atomic<bool> stop{false};
  bool interrupted = false;
  bool stopped = false;  // stop set by the time work returned: its result may be partial
  std::exception_ptr failure;
  const auto run = [&] {
    try {
      work(stop);
      stopped = stop;
    } catch (...) {
      failure = std::current_exception();
    }
  };
  namespace py = pybind11;
  const bool main_thread =
      PyThread_get_thread_ident() ==
      py::module_::import("threading").attr("main_thread")().attr("ident").cast<unsigned long>();
  ReleasedGil released(&stop);
  if (!main_thread) {
    run();
  } else {
    std::mutex mutex;
    std::condition_variable finished;
    bool done = false;
    // Stopped and joined however the scope is left: a joinable std::thread is never destroyed.
    struct JoinedThread {
      std::atomic<bool>& stop;
      std::thread thread;
      ~JoinedThread() {
        stop = true;
        if (thread.joinable()) thread.join();
      }
    } worker{stop, std::thread([&] {
               run();
               const std::lock_guard<std::mutex> lock(mutex);
               done = true;
               finished.notify_one();
             })};
    std::unique_lock<std::mutex> lock(mutex);
    while (!finished.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) {
      lock.unlock();
      {
        // (The main thread is the one that finalizes: it takes the GIL back safely.)
        const py::gil_scoped_acquire acquire;
        if (!interrupted && PyErr_CheckSignals() != 0) interrupted = true, stop = true;
      }
      lock.lock();
    }
    lock.unlock();
    worker.thread.join();
  }
  released.take();
  if (interrupted) throw py::error_already_set();
  if (failure) std::rethrow_exception(failure);
  if (stopped) throw std::runtime_error("qpath: stopped: the interpreter is exiting");
}

}  // namespace qpath::python
