#pragma once
// What every qpath tool does around its run(): parse the command line, map errors to the
// documented exit codes and print messages on stderr.
//
// Exit codes: 0 ok, 1 infeasible or check failed, 2 usage or input error, 3 internal error.

#include <exception>
#include <filesystem>
#include <functional>
#include <iostream>
#include <new>

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include "memory_policy.hpp"
#include "messages.hpp"

#include "qpath/source_location.hpp"
#include "qpath/version.hpp"

namespace qpath::apps {

enum ExitCode : int { kOk = 0, kInfeasible = 1, kUsageError = 2, kInternalError = 3 };

//! Prints --help or --version through CLI11; a failure to write it is an error, not a success.
inline int print_and_exit(CLI::App& app, const CLI::Error& e) {
  const int code = app.exit(e);
  std::cout.flush();
  if (!std::cout) {
    message("{}: cannot write to standard output\n", app.get_name());
    return kUsageError;
  }
  return code;
}

//! What needs less memory, for a path tool's "not enough memory".
inline constexpr const char* kPathMemoryAdvice =
    "a coarser --step, a smaller --max-samples or a shorter path needs less";

//! Parses argv into app, then calls run(); returns the process exit code. memory_advice says
//! what would need less memory when the run runs out of it.
inline int tool_main(CLI::App& app, int argc, char** argv, const std::function<int()>& run,
                     const char* memory_advice = kPathMemoryAdvice) {
  app.set_version_flag("--version", fmt::format("{} (qpath) {}", app.get_name(), kVersion),
                       "Print the version and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return print_and_exit(app, e);
  } catch (const CLI::CallForAllHelp& e) {
    return print_and_exit(app, e);
  } catch (const CLI::CallForVersion& e) {
    return print_and_exit(app, e);
  } catch (const CLI::ParseError& e) {
    qpath::apps::message("{}: error: {} (see --help)\n", app.get_name(), e.what());
    return kUsageError;
  }
  keep_freed_memory();
  try {
    return run();
  } catch (const InputError& e) {
    qpath::apps::message("{}: error: {}\n", app.get_name(), e.what());
    return kUsageError;
  } catch (const std::filesystem::filesystem_error& e) {
    // (A file or folder name the system refuses: too long, a loop of links, no permission.)
    qpath::apps::message("{}: error: {}: {}\n", app.get_name(), e.path1().string(),
                         e.code().message());
    return kUsageError;
  } catch (const std::bad_alloc&) {
    qpath::apps::message("{}: error: not enough memory for this run ({})\n", app.get_name(),
                         memory_advice);
    return kUsageError;
  } catch (const std::exception& e) {
    qpath::apps::message("{}: internal error: {}\n", app.get_name(), e.what());
    return kInternalError;
  }
}

}  // namespace qpath::apps
