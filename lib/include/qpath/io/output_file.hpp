#pragma once
// An output that never destroys what it should not and never leaves half a file behind:
// - "-" (and /dev/stdout, /dev/stderr, /dev/fd/N) writes to that open stream;
// - an existing file the process may not write (chmod 444) is refused, as the shell's `>`
//   refuses it (the rename would replace it: only the folder's write bit counts for that);
// - a device, FIFO or socket (e.g. /dev/null) is written in place, never replaced;
// - a regular file (new or existing) is written under a temporary name in its folder and renamed
//   over it only on commit(), so a failure leaves the previous file as it was. A symbolic link is
//   followed: the file it points at is replaced and the link kept. A replaced file keeps its mode
//   (and its owner where the process may set it); a new file gets 0666 less the umask.
// The temporary file is removed when the OutputFile is destroyed uncommitted, and when SIGINT,
// SIGTERM, SIGHUP, SIGQUIT or SIGPIPE ends the process (the previous handler then runs as
// before). A program that
// can stop cleanly (pathsim's sweeps) asks for the first SIGINT or SIGTERM to set a flag instead
// (defer_interrupts).
//
// Durability: commit() fsyncs the file before the rename by default, so that a crash after it
// leaves the new file whole. Many files written together (a sweep's per-flight logs) may skip it
// (Durability::unsynced) and sync once at the end (sync_file_system); a crash before that can
// leave those files empty or short under their final names.

#include <atomic>
#include <cstddef>
#include <cstdio>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace qpath {

//! The bytes a writer gathers before it hands them to OutputFile::write, and the size of the
//! file's own stdio buffer: 64 KiB, which stay in the cache. Buffers of 1 MiB were fresh memory
//! for every output, and their first touch was 40 % of a 100 Hz flight log's time.
inline constexpr std::size_t kOutputChunkBytes = std::size_t{1} << 16;

//! Whether commit() fsyncs a file before renaming it over the target.
enum class Durability { synced, unsynced };

class OutputFile {
 public:
  //! Opens path for writing. Throws InputError if it cannot.
  explicit OutputFile(std::string path, Durability durability = Durability::synced);
  //! Removes the temporary file unless commit() succeeded.
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  //! Appends bytes. Throws InputError on a write error (e.g. a full disk).
  void write(std::string_view bytes);
  //! Flushes (and fsyncs) the bytes and closes the file, without replacing the target yet.
  //! Throws InputError on a write error. Nothing can be written after it.
  void finish();
  //! finish(), then renames the temporary file to the target. Throws InputError on failure.
  void commit();
  const std::string& path() const { return path_; }
  //! Whether the bytes reach the target only at commit() (a regular file, written under a
  //! temporary name): a failure before then leaves the target as it was. False for standard
  //! output, a FIFO or a device, which get every byte as it is written.
  bool atomic() const { return !temporary_path_.empty(); }
  //! Whether the target is /dev/null (what is written there is never read).
  bool discards() const;
  //! Bytes written so far.
  std::size_t bytes_written() const { return bytes_written_; }

 private:
  std::string path_;            // as given, for messages
  std::string target_path_;     // the file renamed over on commit (symbolic links followed)
  std::string temporary_path_;  // empty when writing in place
  std::vector<char> buffer_;    // stdio buffer of the file
  std::FILE* stream_ = nullptr;
  bool owns_stream_ = false;
  int temporary_slot_ = -1;  // in the signal handler's list
  bool finished_ = false;
  bool committed_ = false;
  std::size_t bytes_written_ = 0;
  Durability durability_ = Durability::synced;
};

//! Commits the outputs of one run together (null ones skipped): finishes them all, so that a
//! write error (a full disk) replaces none of them, then renames each into place.
void commit_together(std::initializer_list<OutputFile*> outputs);
//! The output an optional holds, or null (for commit_together).
inline OutputFile* opened(std::optional<OutputFile>& out) {
  return out ? &*out : nullptr;
}

//! Throws the InputError that OutputFile(path) would (a missing folder, a read-only file or
//! folder, a name too long, a folder), writing nothing: for a program that writes path only
//! after a long time (pathc -i at the end of its session). A stream, device or FIFO is not
//! opened (a FIFO would wait for its reader) and so not checked.
void check_output_target(const std::string& path);

//! From now on the first SIGINT or SIGTERM sets *requested (and nothing else: the temporary files
//! stay, for the program to finish or drop); the next one removes them and ends the process as
//! before. For programs that check *requested and stop cleanly; nullptr ends the deferral.
void defer_interrupts(std::atomic<bool>* requested);

//! Flushes every file of the file system that holds folder to the disk (syncfs). Throws
//! InputError if it cannot.
void sync_file_system(const std::string& folder);

//! Whether an output named path writes to standard output: "-", /dev/stdout, /dev/fd/1,
//! /proc/self/fd/1, or another name of the file standard output is open on (the same device and
//! inode: `-o out.csv > out.csv`, /dev/tty on a terminal), but /dev/null (which keeps nothing, so
//! that `-o /dev/null > /dev/null` stays a run with one output). A descriptor's own name
//! (/dev/stderr, /dev/fd/2) is that descriptor, even when it is open on the same file.
bool is_standard_output(const std::string& path);

//! Whether an input named path reads standard input: "-", /dev/stdin, /dev/fd/0,
//! /proc/self/fd/0, or another name of the pipe, FIFO or terminal standard input is open on
//! (which a second reader would find drained); not a regular file (read twice, it reads the
//! same) or /dev/null.
bool is_standard_input(const std::string& path);

//! Whether two paths name the same existing file (after links); "-" is never a file.
bool same_file(const std::string& a, const std::string& b);

//! Throws InputError when an output would overwrite one of the inputs.
void refuse_overwriting_inputs(const std::vector<std::string>& outputs,
                               const std::vector<std::string>& inputs);

}  // namespace qpath
