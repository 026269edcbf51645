#include <cmath>

#include "hal/odrive_v3/board_timers.hpp"
#include "hal/odrive_v3/usart.hpp"

namespace slimo::hal::odrive_v3 {

namespace systick = cortex_m::systick;

void ControlTick::start(float period_s) {
  const float ticks = period_s * static_cast<float>(kSysTickHz);
  reg(systick::kCsr) = 0;
  // T_E is at most 0.1 s (the set's validation): 2.1 million of the 24-bit counter's 16.7.
  if (ticks < 1.0F || ticks > static_cast<float>(systick::kMaxReload)) {
    return;
  }
  // Counts RVR .. 0: RVR + 1 ticks a period (DDI 0403 B3.3.1); the reference clock HCLK / 8.
  reg(systick::kRvr) = static_cast<std::uint32_t>(std::lround(ticks)) - 1U;
  reg(systick::kCvr) = 0;
  reg(systick::kCsr) = systick::kCsrEnable | systick::kCsrInterrupt;
}

void ControlTick::stop() {
  reg(systick::kCsr) = 0;
}

}  // namespace slimo::hal::odrive_v3

extern "C" void usart1_handler() {  // the bytes received, into the ring
  slimo::hal::odrive_v3::Usart1::on_interrupt();
}

extern "C" void systick_handler() {  // the exception clears itself
  slimo::hal::odrive_v3::ControlTick::count();
}
