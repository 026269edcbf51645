// Every address of the STM32F405RG's peripherals the ODrive v3 port uses, with where it is
// documented: ST RM0090 rev 19 (the register maps of RCC 7.3, USART 30.6, the general-purpose
// timers TIM2 to TIM5 18.4) and the STM32F405 datasheet's memory map and vector table (DS8626
// table 10, RM0090 table 61). The processor's own registers (SCB, SysTick, NVIC) are
// hal/cortex_m/registers.hpp's.
#pragma once

#include <cstdint>

#include "hal/cortex_m/registers.hpp"

namespace slimo::hal::odrive_v3 {

using cortex_m::enable_irq;
using cortex_m::reg;
namespace scb = cortex_m::scb;

// Reset and clock control (RM0090 7.3): the peripherals' clock enables.
namespace rcc {
inline constexpr std::uintptr_t kBase = 0x40023800;
inline constexpr std::uintptr_t kApb1Enr = kBase + 0x40;
inline constexpr std::uintptr_t kApb2Enr = kBase + 0x44;
inline constexpr std::uint32_t kApb1Tim5 = 1U << 3U;
inline constexpr std::uint32_t kApb2Usart1 = 1U << 4U;
}  // namespace rcc

// USART (RM0090 30.6): status, data, baud rate and control 1.
namespace usart {
inline constexpr std::uintptr_t kUsart1 = 0x40011000;
inline constexpr std::uintptr_t kSr = 0x00;
inline constexpr std::uintptr_t kDr = 0x04;
inline constexpr std::uintptr_t kBrr = 0x08;
inline constexpr std::uintptr_t kCr1 = 0x0C;
inline constexpr std::uint32_t kSrOverrun = 1U << 3U;
inline constexpr std::uint32_t kSrRxNotEmpty = 1U << 5U;
inline constexpr std::uint32_t kSrTxEmpty = 1U << 7U;
inline constexpr std::uint32_t kCr1Enable = 1U << 13U;
inline constexpr std::uint32_t kCr1TxEnable = 1U << 3U;
inline constexpr std::uint32_t kCr1RxEnable = 1U << 2U;
inline constexpr std::uint32_t kCr1RxInterrupt = 1U << 5U;  // RXNEIE
inline constexpr std::uint32_t kCr1TxInterrupt = 1U << 7U;  // TXEIE
inline constexpr int kUsart1Irq = 37;
}  // namespace usart

// General-purpose timers TIM2 to TIM5 (RM0090 18.4); TIM5 counts 32 bits.
namespace timer {
inline constexpr std::uintptr_t kTim5 = 0x40000C00;  // free-running step timing
inline constexpr std::uintptr_t kCr1 = 0x00;
inline constexpr std::uintptr_t kEgr = 0x14;
inline constexpr std::uintptr_t kCnt = 0x24;
inline constexpr std::uintptr_t kPsc = 0x28;
inline constexpr std::uintptr_t kArr = 0x2C;
inline constexpr std::uint32_t kCr1Enable = 1U << 0U;
inline constexpr std::uint32_t kEgrUpdate = 1U << 0U;  // UG: load PSC and ARR now
}  // namespace timer

}  // namespace slimo::hal::odrive_v3
