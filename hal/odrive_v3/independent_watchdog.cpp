// The watchdog driver on the board's registers, compiled with the images' warnings (as
// bxcan.cpp).
#include "hal/odrive_v3/independent_watchdog.hpp"

template class slimo::hal::odrive_v3::IndependentWatchdog<slimo::hal::cortex_m::MemoryMapped>;
