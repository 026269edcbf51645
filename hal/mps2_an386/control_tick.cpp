#include "hal/mps2_an386/board_timers.hpp"

#include <cmath>

namespace slimo::hal::mps2_an386 {

void ControlTick::start(float period_s) {
  const float ticks = period_s * static_cast<float>(kSystemClockHz);
  reg(timer::kTimer0 + timer::kCtrl) = 0;
  if (ticks < 1.0F) {
    return;
  }
  const auto reload = static_cast<std::uint32_t>(std::lround(ticks)) - 1U;  // counts reload..0
  reg(timer::kTimer0 + timer::kReload) = reload;
  reg(timer::kTimer0 + timer::kValue) = reload;
  reg(timer::kTimer0 + timer::kIntClear) = 1;
  reg(scb::kNvicIser0) = 1U << timer::kTimer0Irq;
  reg(timer::kTimer0 + timer::kCtrl) = timer::kCtrlEnable | timer::kCtrlInterruptEnable;
}

void ControlTick::stop() {
  reg(timer::kTimer0 + timer::kCtrl) = 0;
}

}  // namespace slimo::hal::mps2_an386

extern "C" void uart0_handler() {  // wakes the main loop; the loop moves the bytes
  slimo::hal::mps2_an386::reg(slimo::hal::mps2_an386::uart::kUart0 +
                              slimo::hal::mps2_an386::uart::kIntStatus) =
      slimo::hal::mps2_an386::uart::kIntRx | slimo::hal::mps2_an386::uart::kIntTx;
}

extern "C" void timer0_handler() {
  slimo::hal::mps2_an386::reg(slimo::hal::mps2_an386::timer::kTimer0 +
                              slimo::hal::mps2_an386::timer::kIntClear) = 1;
  slimo::hal::mps2_an386::ControlTick::count();
}
