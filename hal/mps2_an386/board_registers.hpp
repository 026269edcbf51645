// Every hardware address the mps2-an386 port uses, in one place, with where it is documented:
//  - Arm AN386 "Cortex-M4 SMM on V2M-MPS2" (memory map, interrupt assignment, 25 MHz clock),
//    the same map as AN385, which QEMU's mps2-an386 model follows;
//  - Arm CMSDK technical reference (DDI 0479): the APB UART and APB timer registers;
//  - Armv7-M Architecture Reference Manual (DDI 0403): SCB, NVIC, the FPU's CPACR.
#pragma once

#include <cstdint>

namespace slimo::hal::mps2_an386 {

// A memory-mapped 32-bit register.
inline volatile std::uint32_t& reg(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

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

// System control block and NVIC (Armv7-M ARM, B3.2 and B3.4).
namespace scb {
inline constexpr std::uintptr_t kCpacr = 0xE000ED88;  // coprocessor access: CP10/CP11 = FPU
inline constexpr std::uint32_t kCpacrFpuFull = 0xFU << 20U;
inline constexpr std::uintptr_t kAircr = 0xE000ED0C;  // reset request
inline constexpr std::uint32_t kAircrResetRequest = (0x05FAU << 16U) | (1U << 2U);
inline constexpr std::uintptr_t kShcsr = 0xE000ED24;  // enables of the configurable faults
inline constexpr std::uint32_t kShcsrFaultEnables = 7U << 16U;  // MemManage, BusFault, UsageFault
inline constexpr std::uintptr_t kScr = 0xE000ED10;              // system control: what wakes a WFE
inline constexpr std::uint32_t kScrSevOnPend = 1U << 4U;  // a newly pending interrupt is an event
inline constexpr std::uintptr_t kCcr = 0xE000ED14;        // configuration: trap divide by zero
inline constexpr std::uint32_t kCcrDivideByZeroTrap = 1U << 4U;
inline constexpr std::uintptr_t kCfsr = 0xE000ED28;       // configurable fault status
inline constexpr std::uintptr_t kHfsr = 0xE000ED2C;       // hard fault status
inline constexpr std::uintptr_t kNvicIser0 = 0xE000E100;  // interrupt set-enable, IRQ 0..31
}  // namespace scb

}  // namespace slimo::hal::mps2_an386
