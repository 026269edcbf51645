// The fully digital sliding mode of the current (thesis 1.6.4's perspective; issue 18): on a
// board without the analog hysteresis loop, a fast interrupt samples the current with its ADC
// and switches the two-state bridge by the law of the analog comparator (5.6) on the sample:
//
//   i = (code - offset) * amps_per_code      the ADC's reading, per-unit current
//   s = w_1 - k_i i                          the switching law of the current loop (5.6)
//   bridge = u_max if s >= +Delta_sh, u_min if s <= -Delta_sh, else as it was.
//
// A pure function of (sensing, w_1, code, previous state), float32 as the firmware is, called
// by the board's fast interrupt (hal/odrive_v3/fast_current_loop.hpp) and by the SIL's digital
// loop (sil/hysteresis_current_loop.hpp), so that the SIL simulates this very law.
#pragma once

#include <cstdint>

namespace slimo::firmware {

struct CurrentSensing {
  float amps_per_code = 1.0F;  // per-unit current of one ADC code
  std::int32_t offset = 0;     // the code of zero current
  float k_i = 1.0F;            // the current sensor's gain in s = w_1 - k_i i (5.6)
  float delta_sh = 0.1F;       // the hysteresis half-width
};

enum class BridgeLevel : std::int8_t { Min = -1, Max = +1 };

[[nodiscard]] constexpr BridgeLevel digital_current_decision(const CurrentSensing& c, float w1,
                                                             std::int32_t code,
                                                             BridgeLevel previous) {
  const float i = static_cast<float>(code - c.offset) * c.amps_per_code;
  const float s = w1 - c.k_i * i;  // thesis (5.6), on the sample
  if (s >= c.delta_sh) {
    return BridgeLevel::Max;
  }
  if (s <= -c.delta_sh) {
    return BridgeLevel::Min;
  }
  return previous;
}

}  // namespace slimo::firmware
