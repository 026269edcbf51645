// The Armv7-M system registers every Cortex-M4F board uses (Armv7-M Architecture Reference
// Manual, DDI 0403: the SCB in B3.2, SysTick in B3.3, the NVIC in B3.4, the FPU's CPACR in
// B3.2.20), and the
// access to a memory-mapped register. A board's own peripherals are in its folder.
#pragma once

#include <cstdint>

namespace slimo::hal::cortex_m {

// A memory-mapped 32-bit register.
inline volatile std::uint32_t& reg(std::uintptr_t address) {
  // NOLINTNEXTLINE(performance-no-int-to-ptr): a register is an address
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

// System control block and NVIC.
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
inline constexpr std::uintptr_t kNvicIser0 = 0xE000E100;  // interrupt set-enable, 32 IRQs a word
inline constexpr std::uintptr_t kNvicIpr0 = 0xE000E400;   // interrupt priorities, a byte an IRQ
inline constexpr std::uintptr_t kShpr3 = 0xE000ED20;      // SysTick's priority in bits 31..24
}  // namespace scb

// SysTick, the core's 24-bit down counter (B3.3): reloads from RVR at zero, exception 15.
namespace systick {
inline constexpr std::uintptr_t kCsr = 0xE000E010;  // control and status
inline constexpr std::uintptr_t kRvr = 0xE000E014;  // reload value
inline constexpr std::uintptr_t kCvr = 0xE000E018;  // current value (a write clears it)
inline constexpr std::uint32_t kCsrEnable = 1U << 0U;
inline constexpr std::uint32_t kCsrInterrupt = 1U << 1U;  // TICKINT
inline constexpr std::uint32_t kMaxReload = 0x00FFFFFFU;
}  // namespace systick

// Enables interrupt `irq` (0 .. 239) in the NVIC.
inline void enable_irq(int irq) {
  const auto n = static_cast<std::uint32_t>(irq);
  reg(scb::kNvicIser0 + std::uintptr_t{4} * (n / 32U)) = 1U << (n % 32U);
}

// An interrupt's priority (0 the most urgent; the part implements the upper bits of the byte).
inline void set_irq_priority(int irq, std::uint8_t priority) {
  const auto n = static_cast<std::uint32_t>(irq);
  const std::uintptr_t word = scb::kNvicIpr0 + std::uintptr_t{4} * (n / 4U);
  const std::uint32_t shift = 8U * (n % 4U);
  reg(word) = (reg(word) & ~(0xFFU << shift)) | (std::uint32_t{priority} << shift);
}
inline void set_systick_priority(std::uint8_t priority) {
  reg(scb::kShpr3) = (reg(scb::kShpr3) & 0x00FFFFFFU) | (std::uint32_t{priority} << 24U);
}

}  // namespace slimo::hal::cortex_m
