// The DRV8301 driver over the board's SPI3 and a chip-select pin, compiled with the images'
// warnings (as bxcan.cpp).
#include "hal/odrive_v3/drv8301.hpp"

#include "hal/odrive_v3/spi.hpp"

template class slimo::hal::odrive_v3::SpiMaster<slimo::hal::cortex_m::MemoryMapped,
                                                slimo::hal::odrive_v3::GpioPin>;
template class slimo::hal::odrive_v3::Drv8301<slimo::hal::odrive_v3::SpiMaster<
    slimo::hal::cortex_m::MemoryMapped, slimo::hal::odrive_v3::GpioPin>>;
