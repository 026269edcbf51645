// Compute time of each control step, from the HAL's monotonic timer (wrap-safe ticks).
#pragma once

#include <cstdint>

namespace slimo::firmware {

struct StepTiming {
  std::uint32_t last_ticks = 0;
  std::uint32_t max_ticks = 0;
  std::uint64_t total_ticks = 0;
  std::uint32_t steps = 0;
  std::uint32_t overruns = 0;

  // Records one step from its start and end readings; returns true on an overrun.
  bool record(std::uint32_t start, std::uint32_t end, std::uint32_t deadline_ticks) {
    last_ticks = end - start;  // modulo 2^32
    max_ticks = last_ticks > max_ticks ? last_ticks : max_ticks;
    total_ticks += last_ticks;
    ++steps;
    const bool overrun = last_ticks > deadline_ticks;
    overruns += overrun ? 1U : 0U;
    return overrun;
  }
  [[nodiscard]] float mean_ticks() const {
    return steps == 0 ? 0.0F : static_cast<float>(total_ticks) / static_cast<float>(steps);
  }
};

}  // namespace slimo::firmware
