// The GPIO driver on the board's ports, compiled with the images' warnings (as bxcan.cpp).
#include "hal/odrive_v3/gpio.hpp"

template class slimo::hal::odrive_v3::GpioPort<slimo::hal::cortex_m::MemoryMapped>;
