// Fuzz target: the path CSV reader.
#include "fuzz_input.hpp"
#include "qpath/io/csv/path_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return qpath::fuzz::run_one(
      data, size, [](const std::string& text) { qpath::parse_path_csv(text, "fuzz.csv"); });
}
