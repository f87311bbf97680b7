// Fuzz target: the speed-profile CSV reader and the --speed-steps parser.
#include "fuzz_input.hpp"
#include "qpath/io/csv/feasibility_csv.hpp"
#include "qpath/sim/speed_schedule.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return qpath::fuzz::run_one(data, size, [](const std::string& text) {
    try {
      qpath::sim::parse_speed_steps(text);
    } catch (const qpath::InputError&) {
    }
    qpath::parse_speed_profile_csv(text, "fuzz.csv");
  });
}
