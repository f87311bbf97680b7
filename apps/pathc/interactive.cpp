#include "interactive.hpp"

#include <signal.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>

#include <editline/readline.h>
#include <fmt/format.h>

#include "../common/messages.hpp"
#include "../common/plot.hpp"
#include "qpath/io/csv/path_csv.hpp"
#include "qpath/io/mcap/path_mcap.hpp"
#include "qpath/io/yaml/script_yaml.hpp"

namespace qpath::apps {

namespace {

// Set by Ctrl-C at the session's prompt on a terminal (the only way the signal talks to it).
volatile std::sig_atomic_t g_interrupted = 0;

extern "C" void note_interrupt(int) {
  g_interrupted = 1;
}

// While it lives, Ctrl-C cancels the line being typed instead of ending the session (and losing
// its path), as in a shell; Ctrl-D or 'quit' ends it. The previous handler comes back after.
class CtrlCCancelsLine {
 public:
  CtrlCCancelsLine() {
    struct sigaction action {};
    action.sa_handler = note_interrupt;
    sigemptyset(&action.sa_mask);
    action.sa_flags = 0;  // (no SA_RESTART: the read returns, and the line is dropped)
    ::sigaction(SIGINT, &action, &previous_);
  }
  ~CtrlCCancelsLine() { ::sigaction(SIGINT, &previous_, nullptr); }
  CtrlCCancelsLine(const CtrlCCancelsLine&) = delete;
  CtrlCCancelsLine& operator=(const CtrlCCancelsLine&) = delete;

 private:
  struct sigaction previous_ {};
};

enum class LineRead { line, cancelled, end };

// One line of input, from libedit on a terminal or from std::getline otherwise.
LineRead read_line(bool terminal, std::string& line) {
  if (!terminal) return std::getline(std::cin, line) ? LineRead::line : LineRead::end;
  g_interrupted = 0;
  char* raw = ::readline("pathc> ");
  if (g_interrupted) {
    std::free(raw);
    fmt::print("\n");
    return LineRead::cancelled;
  }
  if (!raw) return LineRead::end;
  line = raw;
  if (!line.empty()) ::add_history(raw);
  std::free(raw);
  return LineRead::line;
}

// Carries out what the session asked for; returns what to print.
std::string perform(const SessionReply& reply, const DesignSession& session,
                    const InteractiveOutput& output) {
  const std::string& default_plot_dir = output.plot_dir;
  if (reply.action == SessionAction::kSave) {
    if (!output.path_file.empty() && same_file(reply.argument, output.path_file)) {
      throw InputError(fmt::format(
          "{} is where -o writes the path at the end; save the script under another name",
          reply.argument));
    }
    OutputFile out(reply.argument);
    out.write(format_script(session.script(), true));  // free ranges kept: it can be solved again
    out.commit();
    const std::size_t n = session.script().commands.size();
    return fmt::format("saved {} command{} to {}\n", n, n == 1 ? "" : "s", reply.argument);
  }
  if (reply.action == SessionAction::kPlot) {
    const std::string dir = reply.argument.empty() ? default_plot_dir : reply.argument;
    const std::string name = session.script().name.empty() ? "session" : session.script().name;
    const std::string csv = plot_path(session.path(), dir, name);
    return fmt::format("wrote {} and {}/{}_path_*.png, .svg\n", csv, dir, name);
  }
  return "";
}

// Writes the session's path to output.path_file; returns false (with a message) on failure.
bool write_path(const DesignSession& session, const InteractiveOutput& output) {
  if (output.path_file.empty()) return true;
  if (session.path().samples.empty()) {
    message("pathc: no commands, so no path written to {}\n", output.path_file);
    return true;
  }
  try {
    OutputFile out(output.path_file);
    if (output.mcap) {
      write_path_mcap(session.path(), out, output.mcap_options);
    } else {
      write_path_csv(session.path(), out);
    }
    out.commit();
  } catch (const std::exception& e) {
    // The session's design is not lost with it: its script, to save and compile again.
    message("pathc: error: {}\npathc: the session's script, which compiles to its path:\n{}",
            e.what(), format_script(session.script(), true));
    return false;
  }
  if (!output.quiet) {
    message("pathc: wrote the path ({} samples) to {}\n", session.path().samples.size(),
            output.path_file);
  }
  return true;
}

}  // namespace

int run_interactive(DesignSession& session, const InteractiveOutput& output) {
  if (output.path_file == "-") {
    throw InputError(
        "-o - in --interactive would mix the path with the session's answers on standard "
        "output; give a file");
  }
  // A target that cannot be written fails now, not after the session.
  if (!output.path_file.empty()) check_output_target(output.path_file);
  const bool terminal = ::isatty(STDIN_FILENO) != 0;
  if (terminal)
    fmt::print("qpath design session: type 'help' for the commands, 'quit' to leave.\n");
  std::string line;
  std::size_t bad_lines = 0;
  std::optional<CtrlCCancelsLine> ctrl_c;
  if (terminal) ctrl_c.emplace();
  for (LineRead read; (read = read_line(terminal, line)) != LineRead::end;) {
    if (read == LineRead::cancelled) continue;
    const SessionReply reply = session.handle(line);
    std::string error;
    std::string text;
    if (reply.ok) {
      text = reply.text;
      try {
        text += perform(reply, session, output);
      } catch (const std::exception& e) {  // a failed save or plot changes nothing either
        error = fmt::format("error: {}\n", e.what());
      }
    } else {
      error = reply.text.rfind("error", 0) == 0 ? reply.text : "error: " + reply.text;
    }
    fmt::print("{}", text);
    std::fflush(stdout);
    if (!error.empty()) {
      ++bad_lines;
      message("{}", error);
    }
    if (reply.action == SessionAction::kQuit) break;
  }
  const bool written = write_path(session, output);
  if (!terminal && bad_lines > 0) {
    message("pathc: {} line{} of the session had errors\n", bad_lines, bad_lines == 1 ? "" : "s");
    return 2;
  }
  return written ? 0 : 2;
}

}  // namespace qpath::apps
