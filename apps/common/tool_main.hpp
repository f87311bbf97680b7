#pragma once
// What every qpath tool does around its run(): parse the command line, map errors to the
// documented exit codes and print messages on stderr.
//
// Exit codes: 0 ok, 1 infeasible or check failed, 2 usage or input error, 3 internal error.

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <exception>
#include <filesystem>
#include <functional>
#include <iostream>
#include <new>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include "memory_policy.hpp"
#include "messages.hpp"
#include "unknown_flags.hpp"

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

//! The tools' output flags: the files a run writes.
inline constexpr std::array<std::string_view, 7> kOutputFlags = {
    "--output",      "--output-off", "--fitted",  "--solved",
    "--profile-out", "--trajectory", "--envelope"};

//! The files a command line names for the output flags (--output F, --output=F, -o F, -oF),
//! read from argv itself: also where the line did not parse, and CLI11 stopped before them.
inline std::vector<std::string> output_files_named(const CLI::App& app, int argc, char** argv) {
  std::vector<std::string> names;  // "--output", "-o", ...
  for (const CLI::Option* option : app.get_options()) {
    if (std::find(kOutputFlags.begin(), kOutputFlags.end(), option->get_name()) ==
        kOutputFlags.end()) {
      continue;
    }
    for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
    for (const std::string& name : option->get_snames()) names.push_back("-" + name);
  }
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    for (const std::string& name : names) {
      if (arg == name && i + 1 < argc) {
        files.emplace_back(argv[i + 1]);
      } else if (arg.size() > name.size() && arg.substr(0, name.size()) == name &&
                 (name[1] != '-' || arg[name.size()] == '=')) {
        files.emplace_back(arg.substr(name.size() + (name[1] == '-' ? 1 : 0)));
      }
    }
  }
  return files;
}

//! After a run that failed: an output FIFO it never opened (a flag or the input was refused
//! first) is opened and closed at once, so that a reader waiting on it gets the end of the data,
//! as a shell's '>' would have given it, instead of waiting for ever. Without a reader, nothing.
inline void release_output_fifos(const CLI::App& app, int argc, char** argv) {
  for (const std::string& file : output_files_named(app, argc, argv)) {
    struct stat st {};
    if (::stat(file.c_str(), &st) != 0 || !S_ISFIFO(st.st_mode)) continue;
    const int fd = ::open(file.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd >= 0) ::close(fd);
  }
}

//! Calls run(); returns its exit code, or the one of the error it throws, printed on stderr.
inline int run_and_report(const CLI::App& app, const std::function<int()>& run,
                          const char* memory_advice) {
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
    // (An unknown flag by its name and the nearest of the tool's own: CLI11 listed it after
    // its value, "The following arguments were not expected: 8 --spede".)
    const std::optional<std::string> unknown = dynamic_cast<const CLI::ExtrasError*>(&e)
                                                   ? unknown_flag_message(app, argc, argv)
                                                   : std::nullopt;
    qpath::apps::message("{}: error: {} (see --help)\n", app.get_name(),
                         unknown ? *unknown : std::string(e.what()));
    release_output_fifos(app, argc, argv);
    return kUsageError;
  }
  keep_freed_memory();
  const int code = run_and_report(app, run, memory_advice);
  if (code == kUsageError || code == kInternalError) release_output_fifos(app, argc, argv);
  return code;
}

}  // namespace qpath::apps
