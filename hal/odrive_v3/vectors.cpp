// The vector table of the STM32F405 images (hal/cortex_m/vector_table.hpp): SysTick is the T_E
// tick, and of the part's 82 interrupts (RM0090 table 61) USART1 (37), the QEMU images' link,
// EXTI2 (8), the drive image's nFAULT edge, ADC (18), its fast current interrupt, and CAN1_TX
// (19) and CAN1_RX0 (20), its link's wake-ups, are used; any other is unexpected: a fault. An image
// that does not define a handler (the QEMU images have no ADC or CAN handler) keeps the weak one:
// unexpected too.
#include <array>

#include "hal/cortex_m/vector_table.hpp"

extern "C" {
void systick_handler();  // control_tick.cpp: the T_E tick
void usart1_handler();   // control_tick.cpp: the bytes received
[[gnu::weak]] void exti2_handler() {
  unexpected_interrupt();
}  // drive_main.cpp
[[gnu::weak]] void adc_handler() {
  unexpected_interrupt();
}  // drive_main.cpp
[[gnu::weak]] void can1_tx_handler() {
  unexpected_interrupt();
}  // drive_main.cpp
[[gnu::weak]] void can1_rx0_handler() {
  unexpected_interrupt();
}  // drive_main.cpp
}

namespace {

namespace cortex_m = slimo::hal::cortex_m;

[[gnu::section(".vectors"), gnu::used]] constexpr auto kVectors = cortex_m::vector_table<82>(
    systick_handler,
    std::array{cortex_m::IrqHandler{8, exti2_handler}, cortex_m::IrqHandler{18, adc_handler},
               cortex_m::IrqHandler{19, can1_tx_handler},
               cortex_m::IrqHandler{20, can1_rx0_handler},
               cortex_m::IrqHandler{37, usart1_handler}});

}  // namespace
