// The current sensing on the board's ADC1, compiled with the images' warnings (as bxcan.cpp).
#include "hal/odrive_v3/injected_adc.hpp"

template class slimo::hal::odrive_v3::InjectedAdc<slimo::hal::cortex_m::MemoryMapped,
                                                  slimo::hal::cortex_m::MemoryMapped>;
