// The clock tree on the board's RCC and flash interface, compiled with the images' warnings
// (as bxcan.cpp).
#include "hal/odrive_v3/clock_tree.hpp"

template class slimo::hal::odrive_v3::ClockTree<slimo::hal::cortex_m::MemoryMapped,
                                                slimo::hal::cortex_m::MemoryMapped>;
