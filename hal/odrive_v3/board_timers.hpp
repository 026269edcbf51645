// The port's two clocks: the core's SysTick interrupts every T_E (the control tick when the
// board runs on its own clock), TIM5 runs free through its 32 bits as the step-timing clock.
// SysTick, not TIM2, for the tick: QEMU 7.2's STM32 timer model re-arms its update alarm at the
// instant it fired (stm32f2xx_timer_interrupt calls set_alarm(s, s->hit_time), fixed upstream
// in 2024), so a periodic TIM2 interrupt livelocks the emulator at its first update; the
// core's SysTick is exact on the board and in QEMU alike.
#pragma once

#include <cstdint>

#include "hal/cortex_m/tick_count.hpp"
#include "hal/odrive_v3/clocks.hpp"
#include "hal/odrive_v3/stm32f405_registers.hpp"

namespace slimo::hal::odrive_v3 {

// hal::MonotonicTimer: TIM5 counts up through its 32 bits at kStepCounterHz.
class StepTimer {
 public:
  void start() {
    reg(rcc::kApb1Enr) |= rcc::kApb1Tim5;
    reg(timer::kTim5 + timer::kPsc) = kTimerClockHz / kStepCounterHz - 1U;
    reg(timer::kTim5 + timer::kArr) = 0xFFFFFFFFU;
    reg(timer::kTim5 + timer::kEgr) = timer::kEgrUpdate;
    reg(timer::kTim5 + timer::kCr1) = timer::kCr1Enable;
  }
  std::uint32_t now_ticks() { return reg(timer::kTim5 + timer::kCnt); }
  [[nodiscard]] std::uint32_t ticks_per_second() const { return kStepCounterHz; }
};

// SysTick's interrupt every period: counts ticks for the main loop (control_tick.cpp).
class ControlTick : public cortex_m::TickCount {
 public:
  // Starts the tick at the period nearest T_E [s]; 0 stops it.
  static void start(float period_s);
  static void stop();
  [[nodiscard]] static bool running() {
    return (reg(cortex_m::systick::kCsr) & cortex_m::systick::kCsrEnable) != 0U;
  }
};

}  // namespace slimo::hal::odrive_v3
