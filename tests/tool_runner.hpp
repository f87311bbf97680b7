#pragma once
// Runs one of the built command-line tools in a shell and captures its exit code and output.

#include <sys/wait.h>
#include <cstdio>
#include <filesystem>
#include <string>

#include "qpath/io/yaml/script_yaml.hpp"

namespace qpath::test {

struct ToolResult {
  int exit_code = -1;
  std::string out;  //!< standard output
  std::string err;  //!< standard error
};

//! Runs `command` (a shell command line; use tool() for the binary) and captures its streams.
inline ToolResult run_tool(const std::string& command, const std::string& stdin_text = "") {
  namespace fs = std::filesystem;
  static int counter = 0;
  const fs::path dir = fs::temp_directory_path() / ("qpath_tool_" + std::to_string(::getpid()) +
                                                    "_" + std::to_string(counter++));
  fs::create_directories(dir);
  const fs::path in = dir / "in", out = dir / "out", err = dir / "err";
  {
    std::FILE* f = std::fopen(in.c_str(), "wb");
    std::fwrite(stdin_text.data(), 1, stdin_text.size(), f);
    std::fclose(f);
  }
  const std::string line =
      command + " <" + in.string() + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(line.c_str());
  ToolResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = read_text_file(out.string());
  result.err = read_text_file(err.string());
  fs::remove_all(dir);
  return result;
}

//! Path of a built tool, e.g. tool("pathc").
inline std::string tool(const std::string& name) {
  return std::string(QPATH_BINARY_DIR) + "/apps/" + name;
}

}  // namespace qpath::test
