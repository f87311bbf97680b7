#include "qpath/io/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>

#include <fmt/format.h>

#include "qpath/source_location.hpp"

namespace qpath {

namespace {

std::string system_error(const std::string& what, const std::string& path) {
  return fmt::format("{}: {}: {}", path, what, std::strerror(errno));
}

// Temporary files to remove if a signal ends the process. The one piece of process-wide state in
// the library, as a signal handler needs it: fixed slots, claimed by one thread (free -> filling)
// and marked used once filled, so that the handler (async-signal-safe: only unlink, atomics and
// the previous handler) reads whole paths.
// Enough for a sweep's logs on its most threads (4096, one open log each: kMaxSweepThreads) and
// the run's other outputs; 64 left the 65th log of a 160-core sweep behind when it was killed.
// (17 MB of address space, untouched until used.)
constexpr std::size_t kSlots = 4096 + 64;
enum SlotState : int { kFree, kFilling, kUsed };
struct TemporarySlot {
  std::array<char, 4096> path{};
  std::atomic<int> state{kFree};
};
std::array<TemporarySlot, kSlots> g_temporaries;
// The signals whose default action ends the process and that a user or a pipeline sends: Ctrl-C,
// kill, a closed terminal, Ctrl-\ and a reader gone from a pipe.
constexpr std::array<int, 5> kSignals = {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE};
std::array<struct sigaction, kSignals.size()> g_previous{};
std::mutex g_install_mutex;
// defer_interrupts: the flag the first SIGINT or SIGTERM sets instead of ending the process.
std::atomic<std::atomic<bool>*> g_deferred{nullptr};

void remove_temporaries_and_chain(int signal) {
  if (signal == SIGINT || signal == SIGTERM) {
    std::atomic<bool>* deferred = g_deferred.exchange(nullptr);
    if (deferred) {
      deferred->store(true);
      return;  // the program finishes cleanly; a second signal ends it
    }
  }
  for (TemporarySlot& slot : g_temporaries) {
    if (slot.state.load() == kUsed) ::unlink(slot.path.data());
  }
  for (std::size_t i = 0; i < kSignals.size(); ++i) {
    if (kSignals[i] != signal) continue;
    const struct sigaction& previous = g_previous[i];
    if (previous.sa_handler == SIG_IGN) return;
    if (previous.sa_handler == SIG_DFL) {
      ::signal(signal, SIG_DFL);
      ::raise(signal);
      return;
    }
    previous.sa_handler(signal);
  }
}

// Puts remove_temporaries_and_chain in front of whatever handles each signal now (unless it is
// there already), remembering that handler to chain to.
void install_handlers() {
  const std::lock_guard lock(g_install_mutex);
  for (std::size_t i = 0; i < kSignals.size(); ++i) {
    struct sigaction current {};
    ::sigaction(kSignals[i], nullptr, &current);
    if (current.sa_handler == remove_temporaries_and_chain) continue;
    // An ignored signal (nohup, a shell's background job) stays ignored: the run goes on and
    // finishes its outputs.
    if (current.sa_handler == SIG_IGN) continue;
    struct sigaction action {};
    action.sa_handler = remove_temporaries_and_chain;
    sigemptyset(&action.sa_mask);
    ::sigaction(kSignals[i], &action, &g_previous[i]);
  }
}

int register_temporary(const std::string& path) {
  install_handlers();
  for (std::size_t i = 0; i < kSlots; ++i) {
    TemporarySlot& slot = g_temporaries[i];
    int expected = kFree;
    if (path.size() >= slot.path.size() || !slot.state.compare_exchange_strong(expected, kFilling))
      continue;
    std::memcpy(slot.path.data(), path.c_str(), path.size() + 1);
    slot.state.store(kUsed);
    return static_cast<int>(i);
  }
  return -1;  // more than kSlots at once: removed on destruction only
}

void unregister_temporary(int slot) {
  if (slot >= 0) g_temporaries[static_cast<std::size_t>(slot)].state.store(kFree);
}

// The file a path finally names, following symbolic links (also dangling ones, whose target is
// where a new file goes).
std::string follow_links(std::string path) {
  for (int hops = 0; hops < 40; ++hops) {
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return path;
    std::array<char, 4096> target{};
    const ssize_t n = ::readlink(path.c_str(), target.data(), target.size() - 1);
    if (n <= 0) return path;
    std::string next(target.data(), static_cast<std::size_t>(n));
    if (next.front() != '/') {
      const std::size_t slash = path.rfind('/');
      next = (slash == std::string::npos ? std::string() : path.substr(0, slash + 1)) + next;
    }
    path = next;
  }
  throw InputError(fmt::format("{}: too many levels of symbolic links", path));
}

// A stream that is already open: "-", /dev/stdout, /dev/stderr, /dev/fd/N, /proc/self/fd/N.
int open_descriptor(const std::string& path) {
  if (path == "-" || path == "/dev/stdout") return STDOUT_FILENO;
  if (path == "/dev/stderr") return STDERR_FILENO;
  for (const std::string prefix : {"/dev/fd/", "/proc/self/fd/"}) {
    if (path.rfind(prefix, 0) != 0) continue;
    const std::string number = path.substr(prefix.size());
    if (number.empty() || number.find_first_not_of("0123456789") != std::string::npos) return -1;
    return std::atoi(number.c_str());
  }
  return -1;
}

mode_t process_umask() {
  const mode_t mask = ::umask(0);
  ::umask(mask);
  return mask;
}

}  // namespace

OutputFile::OutputFile(std::string path, Durability durability)
    : path_(std::move(path)), durability_(durability) {
  if (path_.empty()) throw InputError("an output file name is empty");
  const int descriptor = open_descriptor(path_);
  if (descriptor == STDOUT_FILENO) {
    stream_ = stdout;
    return;
  }
  if (descriptor >= 0) {
    const int fd = ::dup(descriptor);
    stream_ = fd >= 0 ? ::fdopen(fd, "wb") : nullptr;
    if (!stream_) throw InputError(system_error("cannot write to", path_));
    owns_stream_ = true;
    return;
  }
  target_path_ = follow_links(path_);
  struct stat existing {};
  const bool exists = ::stat(target_path_.c_str(), &existing) == 0;
  if (exists && S_ISDIR(existing.st_mode)) {
    throw InputError(fmt::format("{}: is a folder; expected a file name", path_));
  }
  // A file this user may not write (chmod 444, another user's) is refused, as the shell's `>`
  // refuses it: the rename below would replace it all the same (the folder's write bit is what
  // rename needs). Checked with the effective ids, as open() would (root may write any file).
  if (exists && S_ISREG(existing.st_mode) &&
      ::faccessat(AT_FDCWD, target_path_.c_str(), W_OK, AT_EACCESS) != 0) {
    throw InputError(
        fmt::format("{}: read-only file, not replaced: {}", path_, std::strerror(errno)));
  }
  if (exists && !S_ISREG(existing.st_mode)) {
    // A device, FIFO or socket: write into it, never replace it.
    const int fd = ::open(target_path_.c_str(), O_WRONLY | O_CLOEXEC);
    stream_ = fd >= 0 ? ::fdopen(fd, "wb") : nullptr;
    if (!stream_) {
      if (fd >= 0) ::close(fd);
      throw InputError(system_error("cannot write to", path_));
    }
    owns_stream_ = true;
    return;
  }
  // A temporary file in the target's folder (rename stays on one file system), named after the
  // target but short enough for any file name the target may have.
  const std::size_t slash = target_path_.rfind('/');
  const std::string folder = slash == std::string::npos ? "" : target_path_.substr(0, slash + 1);
  const std::string base = target_path_.substr(folder.size());
  // A name the file system cannot hold fails now, before any output of the run is committed.
  const long name_max = ::pathconf(folder.empty() ? "." : folder.c_str(), _PC_NAME_MAX);
  if (base.size() > static_cast<std::size_t>(name_max > 0 ? name_max : 255)) {
    throw InputError(
        fmt::format("{}: file name longer than {} bytes", path_, name_max > 0 ? name_max : 255));
  }
  std::string pattern = folder + "." + base.substr(0, 200) + ".XXXXXX";
  const int fd = ::mkostemp(pattern.data(), O_CLOEXEC);
  if (fd < 0) throw InputError(system_error("cannot create output file", path_));
  if (exists) {
    ::fchmod(fd, existing.st_mode & 07777);
    if (::fchown(fd, existing.st_uid, existing.st_gid) != 0) {
      // Not permitted (another owner, not root): the file becomes ours, as with any editor.
    }
  } else {
    ::fchmod(fd, 0666 & ~process_umask());
  }
  stream_ = ::fdopen(fd, "wb");
  if (!stream_) {
    ::close(fd);
    ::unlink(pattern.c_str());
    throw InputError(system_error("cannot open output file", path_));
  }
  owns_stream_ = true;
  temporary_path_ = pattern;
  temporary_slot_ = register_temporary(temporary_path_);
  buffer_.resize(kOutputChunkBytes);
  std::setvbuf(stream_, buffer_.data(), _IOFBF, buffer_.size());
}

OutputFile::~OutputFile() {
  if (owns_stream_ && stream_) std::fclose(stream_);
  if (!committed_ && !temporary_path_.empty()) ::unlink(temporary_path_.c_str());
  unregister_temporary(temporary_slot_);
}

void OutputFile::write(std::string_view bytes) {
  if (bytes.empty()) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), stream_) != bytes.size()) {
    throw InputError(system_error("write error", path_));
  }
  bytes_written_ += bytes.size();
}

void OutputFile::finish() {
  if (finished_) return;
  if (!owns_stream_) {
    if (std::fflush(stream_) != 0) throw InputError(system_error("write error", path_));
    finished_ = true;
    return;
  }
  const bool sync = atomic() && durability_ == Durability::synced;
  const bool flushed = std::fflush(stream_) == 0 && (!sync || ::fsync(::fileno(stream_)) == 0);
  const bool closed = std::fclose(stream_) == 0;
  stream_ = nullptr;
  if (!flushed || !closed) throw InputError(system_error("write error", path_));
  finished_ = true;
}

void OutputFile::commit() {
  finish();
  if (atomic() && std::rename(temporary_path_.c_str(), target_path_.c_str()) != 0) {
    throw InputError(system_error("cannot replace output file", path_));
  }
  committed_ = true;
}

void commit_together(std::initializer_list<OutputFile*> outputs) {
  for (OutputFile* out : outputs) {
    if (out) out->finish();
  }
  for (OutputFile* out : outputs) {
    if (out) out->commit();
  }
}

void defer_interrupts(std::atomic<bool>* requested) {
  install_handlers();
  g_deferred.store(requested);
}

void sync_file_system(const std::string& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  const bool synced = fd >= 0 && ::syncfs(fd) == 0;
  if (fd >= 0) ::close(fd);
  if (!synced) throw InputError(system_error("cannot sync the files in", folder));
}

bool OutputFile::discards() const {
  struct stat target {
  }, null{};
  return !atomic() && path_ != "-" && ::stat(path_.c_str(), &target) == 0 &&
         ::stat("/dev/null", &null) == 0 && S_ISCHR(target.st_mode) &&
         target.st_rdev == null.st_rdev;
}

bool is_standard_output(const std::string& path) {
  if (path.empty()) return false;
  // A descriptor's name is that descriptor (/dev/stderr is another stream, even when both are
  // the same terminal).
  if (const int descriptor = open_descriptor(path); descriptor >= 0) {
    return descriptor == STDOUT_FILENO;
  }
  struct stat out {
  }, named{}, null{};
  if (::fstat(STDOUT_FILENO, &out) != 0 || ::stat(path.c_str(), &named) != 0) return false;
  if (out.st_dev != named.st_dev || out.st_ino != named.st_ino) return false;
  return !(S_ISCHR(named.st_mode) && ::stat("/dev/null", &null) == 0 &&
           named.st_rdev == null.st_rdev);
}

void check_output_target(const std::string& path) {
  if (open_descriptor(path) >= 0) return;
  struct stat existing {};
  if (::stat(follow_links(path).c_str(), &existing) == 0 && !S_ISREG(existing.st_mode) &&
      !S_ISDIR(existing.st_mode)) {
    return;
  }
  const OutputFile probe(path);  // its temporary file, removed again uncommitted
}

bool is_standard_input(const std::string& path) {
  if (path == "-" || path == "/dev/stdin") return true;
  if (const int descriptor = open_descriptor(path); descriptor >= 0) {
    return descriptor == STDIN_FILENO;
  }
  struct stat in {
  }, named{}, null{};
  if (path.empty() || ::fstat(STDIN_FILENO, &in) != 0 || ::stat(path.c_str(), &named) != 0) {
    return false;
  }
  if (in.st_dev != named.st_dev || in.st_ino != named.st_ino || S_ISREG(named.st_mode)) {
    return false;
  }
  return !(S_ISCHR(named.st_mode) && ::stat("/dev/null", &null) == 0 &&
           named.st_rdev == null.st_rdev);
}

bool same_file(const std::string& a, const std::string& b) {
  if (a == "-" || b == "-" || a.empty() || b.empty()) return false;
  struct stat sa {
  }, sb{};
  const bool a_exists = ::stat(a.c_str(), &sa) == 0, b_exists = ::stat(b.c_str(), &sb) == 0;
  if (a_exists && b_exists) {
    return S_ISREG(sa.st_mode) && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  }
  // Files yet to be written: the same name once "." and ".." are resolved.
  std::error_code error_a, error_b;
  const auto pa = std::filesystem::weakly_canonical(a, error_a);
  const auto pb = std::filesystem::weakly_canonical(b, error_b);
  return !a_exists && !b_exists && !error_a && !error_b && pa == pb;
}

void refuse_overwriting_inputs(const std::vector<std::string>& outputs,
                               const std::vector<std::string>& inputs) {
  for (const std::string& out : outputs) {
    for (const std::string& in : inputs) {
      if (same_file(out, in)) {
        throw InputError(fmt::format(
            "{}: is also an input ({}); expected an output that does not overwrite it", out, in));
      }
    }
    for (const std::string& other : outputs) {
      if (&other != &out && same_file(out, other)) {
        throw InputError(fmt::format("{}: given for two outputs ({} and {})", out, out, other));
      }
    }
  }
}

}  // namespace qpath
