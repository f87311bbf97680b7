#include "interactive.hpp"

#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include <editline/readline.h>
#include <fmt/format.h>

#include "../common/plot.hpp"
#include "qpath/io/script_yaml.hpp"

namespace qpath::apps {

namespace {

// One line of input, from libedit on a terminal or from std::getline otherwise.
bool read_line(bool terminal, std::string& line) {
  if (!terminal) return static_cast<bool>(std::getline(std::cin, line));
  char* raw = ::readline("pathc> ");
  if (!raw) return false;
  line = raw;
  if (!line.empty()) ::add_history(raw);
  std::free(raw);
  return true;
}

// Carries out what the session asked for; returns what to print.
std::string perform(const SessionReply& reply, const DesignSession& session,
                    const std::string& default_plot_dir) {
  if (reply.action == SessionAction::kSave) {
    OutputFile out(reply.argument);
    out.write(format_script(session.script()));
    out.commit();
    return fmt::format("saved {} commands to {}\n", session.script().commands.size(),
                       reply.argument);
  }
  if (reply.action == SessionAction::kPlot) {
    const std::string dir = reply.argument.empty() ? default_plot_dir : reply.argument;
    const std::string name = session.script().name.empty() ? "session" : session.script().name;
    const std::string csv = plot_path(session.path(), dir, name);
    return fmt::format("wrote {} and {}/{}_path_*.png, .svg\n", csv, dir, name);
  }
  return "";
}

}  // namespace

int run_interactive(DesignSession& session, const std::string& plot_dir) {
  const bool terminal = ::isatty(STDIN_FILENO) != 0;
  if (terminal)
    fmt::print("qpath design session: type 'help' for the commands, 'quit' to leave.\n");
  std::string line;
  while (read_line(terminal, line)) {
    const SessionReply reply = session.handle(line);
    std::string text = reply.text;
    try {
      text += perform(reply, session, plot_dir);
    } catch (const InputError& e) {
      text += fmt::format("error: {}\n", e.what());
    }
    fmt::print("{}", text);
    std::fflush(stdout);
    if (reply.action == SessionAction::kQuit) break;
  }
  return 0;
}

}  // namespace qpath::apps
