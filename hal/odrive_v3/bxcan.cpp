// The bxCAN driver on the board's registers, compiled with the images' warnings so that the
// driver the host tests run against the model (tests/hal/) is the one that builds for the
// target.
#include "hal/odrive_v3/bxcan.hpp"

template class slimo::hal::odrive_v3::BxCan<slimo::hal::cortex_m::MemoryMapped>;
