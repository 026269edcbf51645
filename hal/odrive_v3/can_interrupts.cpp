// CAN1's transmit and FIFO 0 interrupts in both drive images (drive_main.cpp,
// external_loop_main.cpp): wake-ups only (can_link.hpp arms them before the super-loop
// sleeps). The handler disarms the controller's interrupt enables, and the loop polls what
// they signalled; the QEMU images keep the vector table's weak "unexpected" handlers.
#include "hal/cortex_m/registers.hpp"
#include "hal/odrive_v3/bxcan.hpp"

extern "C" void can1_tx_handler() {
  namespace b = slimo::hal::odrive_v3::bxcan;
  slimo::hal::cortex_m::reg(b::kCan1 + b::kIer) = 0;
}

extern "C" void can1_rx0_handler() {
  can1_tx_handler();
}
