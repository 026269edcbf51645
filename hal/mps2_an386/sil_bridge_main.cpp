// The SIL-bridge image of the mps2-an386 (slimo-mps2-an386.elf, the one `slimo pil` runs):
// hal/cortex_m/sil_bridge_loop.hpp on the board's SIL-bridge HAL.
#include "hal/cortex_m/sil_bridge_loop.hpp"
#include "hal/mps2_an386/mps2_hal.hpp"
#include "hal/mps2_an386/platform.hpp"

// Entered from reset_handler once RAM is set up (C++ does not let a program call main).
extern "C" [[noreturn]] void firmware_main() {
  namespace board = slimo::hal::mps2_an386;
  namespace cortex_m = slimo::hal::cortex_m;
  cortex_m::run_board<board::Mps2Platform, board::Mps2SilBridgeHal,
                      cortex_m::SilBridgeLoop<board::Mps2Platform, board::Mps2SilBridgeHal>>();
}
