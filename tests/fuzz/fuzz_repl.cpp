// Fuzz target: the design session's line parser (pathc -i), line by line on one session.
#include <sstream>

#include "fuzz_input.hpp"
#include "qpath/path/design_session.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return qpath::fuzz::run_one(data, size, [](const std::string& text) {
    qpath::DesignSession session(qpath::Script{});
    std::istringstream lines(text);
    std::string line;
    for (int n = 0; n < 50 && std::getline(lines, line); ++n) session.handle(line);
  });
}
