// The H-bridge on the board's TIM1, compiled with the images' warnings (as bxcan.cpp).
#include "hal/odrive_v3/bridge_pwm.hpp"

template class slimo::hal::odrive_v3::BridgePwm<slimo::hal::cortex_m::MemoryMapped>;
