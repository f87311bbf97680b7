// Fuzz target: the parsers of pathsim's and pathcheck's structured flag values (--wind, --gust,
// --turbulence, --sweep, --shard, --hedge, --origin, --yaw), on each line of the input; the
// sweep axes parsed are then multiplied (the product's bound).
#include <sstream>
#include <vector>

#include "fuzz_input.hpp"
#include "qpath/io/mission_qgc.hpp"
#include "qpath/sim/hedging.hpp"
#include "qpath/sim/sweep.hpp"
#include "qpath/sim/wind_spec.hpp"
#include "qpath/sim/yaw.hpp"

namespace {

// Runs parse, which may reject its text with InputError (and only so).
template <class Parse>
void rejected_or_parsed(const Parse& parse) {
  try {
    parse();
  } catch (const qpath::InputError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return qpath::fuzz::run_one(data, size, [](const std::string& text) {
    using namespace qpath::sim;
    std::vector<SweepAxis> axes;
    std::istringstream lines(text);
    std::string line;
    for (int n = 0; n < 8 && std::getline(lines, line); ++n) {
      rejected_or_parsed([&] { parse_wind_vector(line, "--wind"); });
      rejected_or_parsed([&] { parse_gust(line); });
      rejected_or_parsed([&] { parse_turbulence(line, 1); });
      rejected_or_parsed([&] { axes.push_back(parse_sweep_axis(line)); });
      rejected_or_parsed([&] { parse_shard(line); });
      rejected_or_parsed([&] { parse_hedging(line); });
      rejected_or_parsed([&] { qpath::parse_geodetic_origin(line); });
      parse_yaw_mode(line);
    }
    Sweep sweep(std::move(axes));
  });
}
