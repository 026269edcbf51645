// Every address of the mps2-an386's own peripherals, with where it is documented:
//  - Arm AN386 "Cortex-M4 SMM on V2M-MPS2" (memory map, interrupt assignment, 25 MHz clock),
//    the same map as AN385, which QEMU's mps2-an386 model follows;
//  - Arm CMSDK technical reference (DDI 0479): the APB UART and APB timer registers;
// and the processor's own (SCB, NVIC) from hal/cortex_m/registers.hpp.
#pragma once

#include <cstdint>

#include "hal/cortex_m/registers.hpp"

namespace slimo::hal::mps2_an386 {

using cortex_m::enable_irq;
using cortex_m::reg;
namespace scb = cortex_m::scb;

inline constexpr std::uint32_t kSystemClockHz = 25'000'000;  // AN386: SYSCLK = PCLK = 25 MHz

// CMSDK APB UART (DDI 0479, 4.3): UART0 carries the SLCAN link.
namespace uart {
inline constexpr std::uintptr_t kUart0 = 0x40004000;
inline constexpr std::uintptr_t kData = 0x000;
inline constexpr std::uintptr_t kState = 0x004;  // bit 0 TX buffer full, bit 1 RX buffer full
inline constexpr std::uintptr_t kCtrl = 0x008;   // bit 0 TX enable, bit 1 RX enable
inline constexpr std::uintptr_t kIntStatus = 0x00C;
inline constexpr std::uintptr_t kBaudDiv = 0x010;  // >= 16
inline constexpr std::uint32_t kStateTxFull = 1U << 0U;
inline constexpr std::uint32_t kStateRxFull = 1U << 1U;
inline constexpr std::uint32_t kStateOverruns = 3U << 2U;  // write 1 to clear
inline constexpr std::uint32_t kCtrlTxEnable = 1U << 0U;
inline constexpr std::uint32_t kCtrlRxEnable = 1U << 1U;
inline constexpr std::uint32_t kCtrlTxInterrupt = 1U << 2U;
inline constexpr std::uint32_t kCtrlRxInterrupt = 1U << 3U;
inline constexpr std::uint32_t kIntRx = 1U << 1U;
inline constexpr std::uint32_t kIntTx = 1U << 0U;
inline constexpr int kRxIrq = 0;  // AN386 interrupt map: UART0 receive, transmit
inline constexpr int kTxIrq = 1;
}  // namespace uart

// CMSDK APB timer (DDI 0479, 4.4): a 32-bit down counter at PCLK that reloads at zero.
namespace timer {
inline constexpr std::uintptr_t kTimer0 = 0x40000000;  // the T_E tick (IRQ 8)
inline constexpr std::uintptr_t kTimer1 = 0x40001000;  // free-running step timing (IRQ 9)
inline constexpr std::uintptr_t kCtrl = 0x000;         // bit 0 enable, bit 3 interrupt enable
inline constexpr std::uintptr_t kValue = 0x004;
inline constexpr std::uintptr_t kReload = 0x008;
inline constexpr std::uintptr_t kIntClear = 0x00C;  // write 1 to clear
inline constexpr std::uint32_t kCtrlEnable = 1U << 0U;
inline constexpr std::uint32_t kCtrlInterruptEnable = 1U << 3U;
inline constexpr int kTimer0Irq = 8;  // AN386 interrupt map
}  // namespace timer

}  // namespace slimo::hal::mps2_an386
