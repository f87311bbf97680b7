#pragma once
// What every qpath tool does around its run(): parse the command line, map errors to the
// documented exit codes and print messages on stderr.
//
// Exit codes: 0 ok, 1 infeasible or check failed, 2 usage or input error, 3 internal error.

#include <exception>
#include <functional>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "qpath/source_location.hpp"

namespace qpath::apps {

enum ExitCode : int { kOk = 0, kInfeasible = 1, kUsageError = 2, kInternalError = 3 };

//! Parses argv into app, then calls run(); returns the process exit code.
inline int tool_main(CLI::App& app, int argc, char** argv, const std::function<int()>& run) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    fmt::print(stderr, "{}: {}\nRun with --help for usage.\n", app.get_name(), e.what());
    return kUsageError;
  }
  try {
    return run();
  } catch (const InputError& e) {
    fmt::print(stderr, "{}: error: {}\n", app.get_name(), e.what());
    return kUsageError;
  } catch (const std::exception& e) {
    fmt::print(stderr, "{}: internal error: {}\n", app.get_name(), e.what());
    return kInternalError;
  }
}

}  // namespace qpath::apps
