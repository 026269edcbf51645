// The vector table of the mps2-an386 images (hal/cortex_m/vector_table.hpp): the AN386's 32
// interrupts, of which UART0's receive and transmit (0, 1) and TIMER0, the T_E tick (8), are
// used (control_tick.cpp); any other, and SysTick, is unexpected: a fault.
#include <array>

#include "hal/cortex_m/vector_table.hpp"

extern "C" {
void timer0_handler();  // control_tick.cpp: the T_E tick
void uart0_handler();   // control_tick.cpp: wakes the main loop
}

namespace {

namespace cortex_m = slimo::hal::cortex_m;

[[gnu::section(".vectors"), gnu::used]] constexpr auto kVectors = cortex_m::vector_table<32>(
    unexpected_interrupt,
    std::array{cortex_m::IrqHandler{0, uart0_handler}, cortex_m::IrqHandler{1, uart0_handler},
               cortex_m::IrqHandler{8, timer0_handler}});

}  // namespace
