// The vector table of the STM32F405 images (hal/cortex_m/vector_table.hpp): SysTick is the T_E
// tick, and of the part's 82 interrupts (RM0090 table 61) USART1 (37), the link, is used
// (control_tick.cpp); any other is unexpected: a fault.
#include <array>

#include "hal/cortex_m/vector_table.hpp"

extern "C" {
void systick_handler();  // control_tick.cpp: the T_E tick
void usart1_handler();   // control_tick.cpp: the bytes received
}

namespace {

namespace cortex_m = slimo::hal::cortex_m;

[[gnu::section(".vectors"), gnu::used]] constexpr auto kVectors = cortex_m::vector_table<82>(
    systick_handler, std::array{cortex_m::IrqHandler{37, usart1_handler}});

}  // namespace
