// The ODrive v3's second drive image (slimo-odrive-v3-external-loop.elf): the drive loop of
// hal/cortex_m/drive_loop.hpp with w_1 on the DAC for an external analog current loop
// (external_loop_hal.hpp), the host's frames on CAN1 (can_link.hpp), the T_E tick from
// SysTick. No fast interrupt: SysTick and the CAN wake-ups share one priority, which the step
// masks (PRIMASK).
#include "hal/cortex_m/drive_loop.hpp"
#include "hal/odrive_v3/board_timers.hpp"
#include "hal/odrive_v3/can_link.hpp"
#include "hal/odrive_v3/external_loop_hal.hpp"

namespace slimo::hal::odrive_v3 {

struct OdriveExternalLoopPlatform {
  using Link = CanLink<cortex_m::MemoryMapped>;
  using Tick = ControlTick;
  using Timer = StepTimer;
};

}  // namespace slimo::hal::odrive_v3

// Entered from reset_handler once RAM is set up (C++ does not let a program call main).
extern "C" [[noreturn]] void firmware_main() {
  namespace board = slimo::hal::odrive_v3;
  namespace cortex_m = slimo::hal::cortex_m;
  cortex_m::enable_irq(board::bxcan::kTxIrq);
  cortex_m::enable_irq(board::bxcan::kRx0Irq);
  cortex_m::run_board<
      board::OdriveExternalLoopPlatform, board::OdriveExternalLoopHal,
      cortex_m::DriveLoop<board::OdriveExternalLoopPlatform, board::OdriveExternalLoopHal>>();
}
