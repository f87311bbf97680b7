// round_half_away (rounding.hpp) is std::llround, bit for bit, for every |x| < 2^63: halves,
// the doubles next to them, whole numbers, numbers of every size, both signs.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "qpath/rounding.hpp"

TEST_CASE("round_half_away: std::llround below 2^63") {
  std::vector<double> values = {0.0,
                                -0.0,
                                0.49999999999999994,
                                -0.49999999999999994,
                                0x1p52,
                                0x1p52 + 1.0,
                                -0x1p52 - 1.0,
                                0x1p62,
                                -0x1p62,
                                0x1p63 - 1024.0,
                                -0x1p63};
  for (double whole = -1000.0; whole <= 1000.0; whole += 1.0) {
    for (const double x : {whole, whole + 0.5}) {  // whole numbers and exact halves
      values.push_back(x);
      values.push_back(std::nextafter(x, -INFINITY));
      values.push_back(std::nextafter(x, INFINITY));
    }
  }
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-60, 62);
  for (int i = 0; i < 200000; ++i) values.push_back(std::ldexp(unit(rng), exponent(rng)));
  for (const double x : values) {
    INFO("x = " << x);
    REQUIRE(qpath::round_half_away(x) == std::llround(x));
  }
}
