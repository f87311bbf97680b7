#pragma once
// Messages on stderr that can never end a run: a message that cannot be written (stderr closed,
// on a full disk) is dropped, as the data on stdout or in -o files is what matters.

#include <cstdio>
#include <string>
#include <utility>

#include <fmt/format.h>

namespace qpath::apps {

//! Formats and prints a message on stderr; failures to write it are ignored.
template <class... Args>
void message(fmt::format_string<Args...> format, Args&&... args) noexcept {
  try {
    const std::string text = fmt::format(format, std::forward<Args>(args)...);
    std::fputs(text.c_str(), stderr);
    std::fflush(stderr);
  } catch (...) {
    // Out of memory while formatting a message: nothing useful is left to say.
  }
}

}  // namespace qpath::apps
