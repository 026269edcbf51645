// The emulated-axis image of the mps2-an386 (slimo-mps2-an386-emulated-axis.elf): the plain
// drive's main loop (drive_loop.hpp) on an emulated rigid axis (emulated_axis.hpp), so that a
// host tool can run what needs a drive on its own axis (slimo identify --bus B) on this
// machine. Not an image for a board with a power stage.
#include "hal/cortex_m/drive_loop.hpp"
#include "hal/mps2_an386/mps2_hal.hpp"
#include "hal/mps2_an386/platform.hpp"

// Entered from reset_handler once RAM is set up (C++ does not let a program call main).
extern "C" [[noreturn]] void firmware_main() {
  using namespace slimo::hal::mps2_an386;
  using slimo::hal::cortex_m::DriveLoop;
  slimo::hal::cortex_m::run_board<Mps2Platform, Mps2EmulatedAxisHal,
                                  DriveLoop<Mps2Platform, Mps2EmulatedAxisHal>>();
}
