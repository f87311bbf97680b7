// Fuzz target: the script parser and the path generator on what it accepts (bounded in size).
#include "fuzz_input.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/path/path_generator.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return qpath::fuzz::run_one(data, size, [](const std::string& text) {
    const qpath::Script script = qpath::parse_script(text, "fuzz.yaml");
    qpath::GenerateOptions options;
    options.max_samples = 200'000;  // keeps each run short; larger paths are refused cleanly
    qpath::generate_path(script, options);
  });
}
