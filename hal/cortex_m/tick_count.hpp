// The T_E ticks a board's tick interrupt counts and its main loop takes (a board's
// ControlTick derives from it and adds start, stop and running for its own timer).
#pragma once

#include <cstdint>

namespace slimo::hal::cortex_m {

class TickCount {
 public:
  // The interrupt's part.
  static void count() { pending_ = pending_ + 1U; }
  // Ticks since the last call (more than one: the loop fell behind).
  static std::uint32_t take() {
    asm volatile("cpsid i" ::: "memory");
    const std::uint32_t n = pending_;
    pending_ = 0;
    asm volatile("cpsie i" ::: "memory");
    return n;
  }
  [[nodiscard]] static bool pending() { return pending_ != 0U; }

 private:
  static inline volatile std::uint32_t pending_ = 0;  // written by the interrupt
};

}  // namespace slimo::hal::cortex_m
