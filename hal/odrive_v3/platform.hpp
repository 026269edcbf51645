// The ODrive v3 port's parts for the shared board code (hal/cortex_m/board.hpp's Platform):
// the SLCAN link on USART1, SysTick's T_E tick, TIM5 timing the step.
#pragma once

#include "hal/cortex_m/slcan_link.hpp"
#include "hal/odrive_v3/board_timers.hpp"
#include "hal/odrive_v3/usart.hpp"

namespace slimo::hal::odrive_v3 {

struct OdrivePlatform {
  using Uart = Usart1;
  using Link = cortex_m::SlcanLink<Uart>;
  using Tick = ControlTick;
  using Timer = StepTimer;
};

}  // namespace slimo::hal::odrive_v3
