// The SIL-bridge image of the ODrive v3 port (slimo-odrive-v3-netduinoplus2.elf in QEMU's
// STM32F405, `slimo pil --machine netduinoplus2`): hal/cortex_m/sil_bridge_loop.hpp on the
// SIL bridge's parts, TIM5 timing the step, SLCAN on USART1.
#include "hal/cortex_m/sil_bridge_hal.hpp"
#include "hal/cortex_m/sil_bridge_loop.hpp"
#include "hal/odrive_v3/platform.hpp"

// Entered from reset_handler once RAM is set up (C++ does not let a program call main).
extern "C" [[noreturn]] void firmware_main() {
  namespace board = slimo::hal::odrive_v3;
  namespace cortex_m = slimo::hal::cortex_m;
  using Hal = cortex_m::SilBridgeHal<board::StepTimer>;
  cortex_m::run_board<board::OdrivePlatform, Hal,
                      cortex_m::SilBridgeLoop<board::OdrivePlatform, Hal>>();
}
