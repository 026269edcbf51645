// The mps2-an386's parts for the shared board code (hal/cortex_m/board.hpp's Platform): UART0
// for the SLCAN link, TIMER0's T_E tick, TIMER1 timing the step.
#pragma once

#include "hal/cortex_m/slcan_link.hpp"
#include "hal/mps2_an386/board_timers.hpp"
#include "hal/mps2_an386/uart.hpp"

namespace slimo::hal::mps2_an386 {

struct Mps2Platform {
  using Uart = Uart0;
  using Link = cortex_m::SlcanLink<Uart>;
  using Tick = ControlTick;
  using Timer = StepTimer;
};

}  // namespace slimo::hal::mps2_an386
