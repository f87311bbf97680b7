#pragma once
// An output that is either standard output ("-") or a file written under a temporary name in the
// same folder and renamed over the target only on commit(), so that a failure never leaves a
// half-written file or destroys the previous one.

#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace qpath {

class OutputFile {
 public:
  //! Opens path for writing ("-" is standard output). Throws InputError if it cannot.
  explicit OutputFile(std::string path);
  //! Removes the temporary file unless commit() succeeded.
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  //! Appends bytes. Throws InputError on a write error (e.g. a full disk).
  void write(std::string_view bytes);
  //! Flushes, closes and renames the temporary file to the target. Throws InputError on failure.
  void commit();
  const std::string& path() const { return path_; }
  //! Bytes written so far.
  std::size_t bytes_written() const { return bytes_written_; }

 private:
  std::string path_;
  std::string temporary_path_;
  std::vector<char> buffer_;  // stdio buffer of the temporary file
  std::FILE* stream_ = nullptr;
  bool committed_ = false;
  std::size_t bytes_written_ = 0;
};

}  // namespace qpath
