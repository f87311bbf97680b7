#pragma once
// pathc --watch: recompile a script every time it is saved.

#include <functional>
#include <string>

namespace qpath::apps {

//! Polls script_path and calls compile() once at the start and after every change of the file
//! (time or size), until Ctrl-C (SIGINT or SIGTERM); an InputError of compile() is printed and
//! the watch goes on. Returns 0 on a clean stop.
int run_watch(const std::string& script_path, const std::function<void()>& compile);

}  // namespace qpath::apps
