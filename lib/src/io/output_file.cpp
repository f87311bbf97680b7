#include "qpath/io/output_file.hpp"

#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include <fmt/format.h>

#include "qpath/source_location.hpp"

namespace qpath {

namespace {
std::string system_error(const std::string& what, const std::string& path) {
  return fmt::format("{}: {}: {}", path, what, std::strerror(errno));
}
}  // namespace

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  if (path_ == "-") {
    stream_ = stdout;
    return;
  }
  // mkstemp in the target's folder, so that rename() stays on one file system.
  std::string pattern = path_ + ".tmp.XXXXXX";
  const int fd = ::mkstemp(pattern.data());
  if (fd < 0) throw InputError(system_error("cannot create output file", path_));
  ::fchmod(fd, 0644);
  stream_ = ::fdopen(fd, "wb");
  if (!stream_) {
    ::close(fd);
    ::unlink(pattern.c_str());
    throw InputError(system_error("cannot open output file", path_));
  }
  temporary_path_ = pattern;
  buffer_.resize(1 << 20);
  std::setvbuf(stream_, buffer_.data(), _IOFBF, buffer_.size());
}

OutputFile::~OutputFile() {
  if (stream_ && stream_ != stdout) std::fclose(stream_);
  if (!committed_ && !temporary_path_.empty()) ::unlink(temporary_path_.c_str());
}

void OutputFile::write(std::string_view bytes) {
  if (bytes.empty()) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), stream_) != bytes.size()) {
    throw InputError(system_error("write error", path_));
  }
  bytes_written_ += bytes.size();
}

void OutputFile::commit() {
  if (stream_ == stdout) {
    if (std::fflush(stdout) != 0) throw InputError(system_error("write error", "<stdout>"));
    committed_ = true;
    return;
  }
  const bool flushed = std::fflush(stream_) == 0 && ::fsync(::fileno(stream_)) == 0;
  const bool closed = std::fclose(stream_) == 0;
  stream_ = nullptr;
  if (!flushed || !closed) throw InputError(system_error("write error", path_));
  if (std::rename(temporary_path_.c_str(), path_.c_str()) != 0) {
    throw InputError(system_error("cannot replace output file", path_));
  }
  committed_ = true;
}

}  // namespace qpath
