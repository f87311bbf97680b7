// Fuzz target: the vehicle file parser.
#include "fuzz_input.hpp"
#include "qpath/io/yaml/vehicle_yaml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return qpath::fuzz::run_one(
      data, size, [](const std::string& text) { qpath::parse_vehicle(text, "fuzz.yaml"); });
}
