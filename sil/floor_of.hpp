// floor(x) without a library call, for the SIL's per-row arithmetic (the metrics' encoder
// reading, the PWM carrier's phase): the baseline x86-64 has no rounding instruction
// (SSE4.1's roundsd), so that std::floor is a call into libm, about 20 instructions, on
// every row.
#pragma once

#include <cmath>
#include <cstdint>

namespace slimo::sil {

// Exactly std::floor(x): a double below 2^52 in magnitude truncates to an integer exactly,
// and truncation rounds a negative non-integer up, by one; larger ones are integers already
// and go to std::floor with nan and inf, as does a zero (its sign kept).
[[nodiscard]] inline double floor_of(double x) {
  if (!(std::abs(x) < 0x1p52) || x == 0.0) {
    return std::floor(x);
  }
  const double truncated = static_cast<double>(static_cast<std::int64_t>(x));
  return truncated > x ? truncated - 1.0 : truncated;
}

}  // namespace slimo::sil
