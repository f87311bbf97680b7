#pragma once
// pathc --interactive: the design session on the terminal (or a pipe).

#include "qpath/design_session.hpp"

namespace qpath::apps {

//! Reads lines from stdin until quit or end of input, answers each on stdout. With a terminal,
//! lines are edited with libedit (history with the arrow keys); through a pipe, plain lines with
//! no prompt, so that a session can be scripted. Returns the exit code (0).
int run_interactive(DesignSession& session, const std::string& plot_dir);

}  // namespace qpath::apps
