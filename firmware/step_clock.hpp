// The controller's clock: the number of control steps since boot, an integer that is exact
// however long the drive runs (a float time in seconds rounds to 1 ms after 2.3 h and to more
// than T_E after 9.1 h). 64 bits never wrap (2^64 steps of 2.5 ms are 10^9 years), so steps
// compare directly. Durations in seconds become whole steps once, when they are configured.
#pragma once

#include <cmath>
#include <cstdint>

namespace slimo::firmware {

using StepCount = std::uint64_t;

// A duration of `seconds` in whole steps of T_E, rounded to the nearest; at least one step
// (a period of zero steps would fire at every step forever) and at most 2^53 (beyond, a float
// duration means "never"). A T_E that is not a positive number (no valid parameter set)
// gives one step.
[[nodiscard]] inline StepCount steps_in(float seconds, float T_E) {
  constexpr float kLargest = 9007199254740992.0F;  // 2^53
  if (!(T_E > 0.0F) || !(seconds > 0.0F)) {
    return 1;
  }
  const float steps = std::round(seconds / T_E);
  if (!(steps < kLargest)) {
    return static_cast<StepCount>(kLargest);
  }
  return steps < 1.0F ? 1 : static_cast<StepCount>(steps);
}

}  // namespace slimo::firmware
