// The plain drive image of the mps2-an386 (slimo-mps2-an386-drive.elf): the main loop of a
// real drive board (drive_loop.hpp) on the board's own inputs (Mps2DriveHal: on this board the
// encoders read a motor at rest).
#include "hal/cortex_m/drive_loop.hpp"
#include "hal/mps2_an386/mps2_hal.hpp"
#include "hal/mps2_an386/platform.hpp"

// Entered from reset_handler once RAM is set up (C++ does not let a program call main).
extern "C" [[noreturn]] void firmware_main() {
  using namespace slimo::hal::mps2_an386;
  using slimo::hal::cortex_m::DriveLoop;
  slimo::hal::cortex_m::run_board<Mps2Platform, Mps2DriveHal,
                                  DriveLoop<Mps2Platform, Mps2DriveHal>>();
}
