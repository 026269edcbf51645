// The two CMSDK APB timers of the mps2-an386: TIMER0 interrupts every T_E (the control
// tick when the board runs on its own clock), TIMER1 runs free as the step-timing clock.
#pragma once

#include <cstdint>

#include "hal/cortex_m/tick_count.hpp"
#include "hal/mps2_an386/board_registers.hpp"

namespace slimo::hal::mps2_an386 {

// hal::MonotonicTimer: TIMER1 counts down from 2^32 - 1 at PCLK; its complement counts up.
class StepTimer {
 public:
  void start() {
    reg(timer::kTimer1 + timer::kReload) = 0xFFFFFFFFU;
    reg(timer::kTimer1 + timer::kValue) = 0xFFFFFFFFU;
    reg(timer::kTimer1 + timer::kCtrl) = timer::kCtrlEnable;
  }
  std::uint32_t now_ticks() { return ~reg(timer::kTimer1 + timer::kValue); }
  [[nodiscard]] std::uint32_t ticks_per_second() const { return kSystemClockHz; }
};

// TIMER0's interrupt every period: counts ticks for the main loop (control_tick.cpp).
class ControlTick : public cortex_m::TickCount {
 public:
  // Starts the tick at the period nearest T_E [s]; 0 stops it.
  static void start(float period_s);
  static void stop();
  [[nodiscard]] static bool running() {
    return (reg(timer::kTimer0 + timer::kCtrl) & timer::kCtrlEnable) != 0U;
  }
};

}  // namespace slimo::hal::mps2_an386
