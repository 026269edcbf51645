// The flash storage on the board's registers and sector, compiled with the images' warnings
// (as bxcan.cpp); on the board its keep-alive reloads the watchdog.
#include "hal/odrive_v3/flash_storage.hpp"

#include "hal/odrive_v3/independent_watchdog.hpp"

namespace slimo::hal::odrive_v3 {

struct ReloadWatchdog {
  void operator()() const {
    IndependentWatchdog<cortex_m::MemoryMapped>{cortex_m::MemoryMapped{iwdg::kIwdg}}.reload_now();
  }
};

template class FlashStorage<cortex_m::MemoryMapped, cortex_m::MemoryMapped, ReloadWatchdog>;

}  // namespace slimo::hal::odrive_v3
