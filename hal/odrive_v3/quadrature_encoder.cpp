// The encoder driver on the board's registers, compiled with the images' warnings (as
// bxcan.cpp).
#include "hal/odrive_v3/quadrature_encoder.hpp"

template class slimo::hal::odrive_v3::QuadratureEncoder<slimo::hal::cortex_m::MemoryMapped>;
