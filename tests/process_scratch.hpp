#pragma once
// A test process's own scratch folder in the system's temporary folder, removed when the process
// ends (ctest runs each test case as its own process, so nothing is left behind).

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace qpath::test {

//! TMP/qpath_<what>_<pid>, made on the first call and removed with what is in it at the process's
//! exit (not a forked child's: those leave by _exit). One `what` per process: the first call's.
inline std::filesystem::path process_scratch(const std::string& what) {
  struct Folder {
    std::filesystem::path path;
    pid_t owner = ::getpid();
    ~Folder() {
      std::error_code ignored;
      if (::getpid() == owner) std::filesystem::remove_all(path, ignored);
    }
  };
  static const Folder folder{std::filesystem::temp_directory_path() /
                             ("qpath_" + what + "_" + std::to_string(::getpid()))};
  std::filesystem::create_directories(folder.path);
  return folder.path;
}

}  // namespace qpath::test
