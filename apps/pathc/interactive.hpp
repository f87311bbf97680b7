#pragma once
// pathc --interactive: the design session on the terminal (or a pipe).

#include <string>

#include "qpath/io/mcap/mcap_writer.hpp"
#include "qpath/path/design_session.hpp"

namespace qpath::apps {

//! Where the session's results go.
struct InteractiveOutput {
  std::string plot_dir = "plots";  //!< folder of 'plot' without an argument
  std::string path_file;           //!< the path at the end of the session ("" = none; pathc -o)
  bool mcap = false;               //!< write path_file as MCAP instead of CSV
  McapOptions mcap_options;
  bool quiet = false;  //!< no "wrote the path" message at the end (pathc -q)
};

//! Reads lines from stdin until quit or end of input and answers each: replies on stdout, errors
//! on stderr (a bad line changes nothing). With a terminal, lines are edited with libedit
//! (history with the arrow keys); through a pipe, plain lines with no prompt, so that a session
//! can be scripted. At the end the path is written to output.path_file. Returns the exit code:
//! 0, or 2 when a scripted session (not a terminal) had bad lines or the path could not be
//! written.
int run_interactive(DesignSession& session, const InteractiveOutput& output);

}  // namespace qpath::apps
