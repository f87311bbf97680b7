// Fuzz target: the design session's line parser (pathc -i), line by line on one session.
#include <sstream>

#include "fuzz_input.hpp"
#include "qpath/path/design_session.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return qpath::fuzz::run_one(data, size, [](const std::string& text) {
    qpath::SessionCheck limits;
    limits.max_samples = 200'000;  // as fuzz_script: short runs; larger paths are refused cleanly
    qpath::DesignSession session(qpath::Script{}, limits);
    std::istringstream lines(text);
    std::string line;
    for (int n = 0; n < 50 && std::getline(lines, line); ++n) session.handle(line);
  });
}
