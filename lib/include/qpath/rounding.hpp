#pragma once
// Rounding to a whole number inline, where the C library's call costs more than the rounding:
// the log rounds every number it writes, the projection the grid index of every plant step. And
// the zero that outputs write: without a sign.

#include <cstdint>

namespace qpath {

//! std::llround(x) for |x| < 2^63 (halves away from zero): toward zero, then one further where
//! the part cut off is at least a half. The cut is exact: below 2^52 it is x's fraction, above
//! it x is a whole number.
inline std::int64_t round_half_away(double x) {
  const auto toward_zero = static_cast<std::int64_t>(x);
  const double cut = x - static_cast<double>(toward_zero);
  return toward_zero + (cut >= 0.5) - (cut <= -0.5);
}

//! x, with -0 as +0 (x + 0 under round-to-nearest): the outputs write a zero as "0", not "-0",
//! which pandas prints as -0.0 and sign-sensitive readers (atan2, copysign, 1/x) take apart.
inline double unsigned_zero(double x) { return x + 0.0; }

}  // namespace qpath
