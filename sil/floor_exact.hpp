// floor() for the run's hot paths (the encoder reading of every row, the PWM phase of every
// edge). Baseline x86-64 has no rounding instruction, and std::floor expands to a sequence of
// some twenty instructions; through the integer conversion it takes five, exactly.
#pragma once

#include <cmath>
#include <cstdint>

namespace slimo::sil {

// The largest whole number <= v. Below 2^52 in magnitude a double converts to a 64-bit integer
// and back exactly; beyond, v is already whole (or infinite, or not a number) and is returned
// as it is. -0.0 gives +0.0 (std::floor keeps the sign; no caller tells them apart).
[[nodiscard]] inline double floor_exact(double v) {
  if (!(std::abs(v) < 0x1p52)) {
    return v;
  }
  const auto whole = static_cast<double>(static_cast<std::int64_t>(v));  // towards zero
  return whole > v ? whole - 1.0 : whole;
}

}  // namespace slimo::sil
