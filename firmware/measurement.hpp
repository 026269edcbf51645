// Digital measurement of position and speed (thesis 3.2.1-3.2.2, 5.2.4).
#pragma once

#include <cstdint>

#include "firmware/parameter_set.hpp"

namespace slimo::firmware {

// The signed step between two readings of a counter that keeps only the bits of `mask` (a
// frame's low bits of an encoder): its difference modulo the counter's range, read as signed,
// for steps far smaller than half that range.
[[nodiscard]] constexpr std::int32_t counter_step(std::uint32_t previous, std::uint32_t now,
                                                  std::uint32_t mask) {
  std::uint32_t step = (now - previous) & mask;
  if ((step & ((mask >> 1U) + 1U)) != 0) {
    step |= ~mask;  // negative
  }
  return static_cast<std::int32_t>(step);
}

// Accumulates a wrapping 32-bit encoder counter into a signed position in counts: the
// difference of two readings is taken modulo 2^32 (wrap-safe).
class EncoderPosition {
 public:
  void reset(std::uint32_t raw);
  // Returns the step since the last reading, in counts.
  std::int32_t update(std::uint32_t raw);
  [[nodiscard]] std::int32_t counts() const { return counts_; }

 private:
  std::uint32_t last_raw_ = 0;
  std::int32_t counts_ = 0;
};

// Speed by difference over m periods (3.7):
//   n_m[k] = (theta[k] - theta[k-m]) T_theta / (m T_E)
// computed on integer counts, so its quantum is exactly T_theta / (N_cap m T_E) (3.9).
class SpeedByDifference {
 public:
  void configure(const ParameterSet& p);
  void reset(std::int32_t counts);  // at rest
  float update(std::int32_t counts);
  [[nodiscard]] float quantum() const { return scale_; }

 private:
  std::int32_t history_[kMaxDifferenceSamples + 1] = {};
  std::uint8_t m_ = 1;
  std::uint8_t newest_ = 0;
  float scale_ = 0.0F;  // T_theta / (N_cap m T_E)
};

// The speed quantum of (3.9): one count over m sampling periods, T_theta / (N_cap m T_E).
[[nodiscard]] inline float speed_quantum(const ParameterSet& p, std::uint8_t m = 1) {
  return p.T_theta / (p.N_cap * static_cast<float>(m) * p.T_E);
}

// theta = counts / N_cap (5.16).
[[nodiscard]] inline float position_of(std::int32_t counts, float N_cap) {
  return static_cast<float>(counts) / N_cap;
}

}  // namespace slimo::firmware
