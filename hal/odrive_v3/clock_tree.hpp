// The ODrive v3's clock tree (RM0090 chapter 7, flash latency table 10): the 8 MHz crystal
// (HSE) through the main PLL, f_VCO = 8 MHz / M x N = 336 MHz with M = 8, N = 336, SYSCLK =
// f_VCO / P = 168 MHz (P = 2), the USB's 48 MHz (Q = 7); AHB at 168 MHz, APB1 at 42 MHz (/4),
// APB2 at 84 MHz (/2): the clocks clocks.hpp counts with. Five flash wait states (168 MHz at
// 2.7 to 3.6 V), set with the prefetch and the caches before SYSCLK switches to the PLL, as
// the table requires. Each wait on the clock controller is bounded: a crystal that never
// starts or a PLL that never locks is reported, and the board stays on the 16 MHz HSI (the
// reset clock), where a drive must not enable its bridge (its timing is not T_E's).
//
// Not run by the netduinoplus2 variant: QEMU's STM32F405 has no RCC (its ready flags read 0).
// A template over the RCC's and the flash interface's registers.
#pragma once

#include <cstdint>

#include "hal/cortex_m/register_block.hpp"

namespace slimo::hal::odrive_v3 {

namespace rcc_clock {
inline constexpr std::uint32_t kCr = 0x00;
inline constexpr std::uint32_t kPllcfgr = 0x04;
inline constexpr std::uint32_t kCfgr = 0x08;
inline constexpr std::uint32_t kCrHseOn = 1U << 16U;
inline constexpr std::uint32_t kCrHseReady = 1U << 17U;
inline constexpr std::uint32_t kCrPllOn = 1U << 24U;
inline constexpr std::uint32_t kCrPllReady = 1U << 25U;
// PLLM = 8, PLLN = 336, PLLP = 2 (code 00), PLLSRC = HSE, PLLQ = 7.
inline constexpr std::uint32_t kPllcfgr168MHz =
    8U | (336U << 6U) | (0U << 16U) | (1U << 22U) | (7U << 24U);
// HPRE /1, PPRE1 /4 (101), PPRE2 /2 (100), SW = PLL (10).
inline constexpr std::uint32_t kCfgrPrescalers = (5U << 10U) | (4U << 13U);
inline constexpr std::uint32_t kCfgrSwPll = 2U;
inline constexpr std::uint32_t kCfgrSwsPll = 2U << 2U;
inline constexpr std::uint32_t kCfgrSwsMask = 3U << 2U;
inline constexpr std::uint32_t kFlashAcr = 0x00;  // in the flash interface
// The peripherals' clock enables (RM0090 7.3.10, 7.3.13, 7.3.14) the drive images use: GPIO
// ports A to D; TIM3, TIM4 (the encoders), SPI3 (the DRV8301), CAN1, the DAC (the external
// loop's w_1); TIM1 (the bridge), ADC1, SYSCFG (nFAULT's EXTI line).
// TIM5 and USART1 are enabled by their own drivers (board_timers.hpp, usart.hpp).
inline constexpr std::uint32_t kAhb1Enr = 0x30;
inline constexpr std::uint32_t kApb1Enr = 0x40;
inline constexpr std::uint32_t kApb2Enr = 0x44;
inline constexpr std::uint32_t kAhb1Gpio = 0xFU;  // GPIOA..D EN
inline constexpr std::uint32_t kApb1Drive =
    (3U << 1U) | (1U << 15U) | (1U << 25U) | (1U << 29U);  // TIM3/4, SPI3, CAN1, DAC
inline constexpr std::uint32_t kApb2Drive = 1U | (1U << 8U) | (1U << 14U);  // TIM1, ADC1, SYSCFG
// LATENCY 5, PRFTEN, ICEN, DCEN.
inline constexpr std::uint32_t kAcr168MHz = 5U | (1U << 8U) | (1U << 9U) | (1U << 10U);
}  // namespace rcc_clock

enum class ClockStart { Pll168MHz, NoCrystal, NoPllLock, NoSwitch };

template <cortex_m::RegisterBlock Rcc, cortex_m::RegisterBlock Flash>
class ClockTree {
 public:
  static constexpr std::uint32_t kMaxPolls = 100'000;  // HSE starts in ~2 ms at 16 MHz

  ClockTree(Rcc rcc, Flash flash) : rcc_(rcc), flash_(flash) {}

  ClockStart start() {
    namespace c = rcc_clock;
    rcc_.write(c::kCr, rcc_.read(c::kCr) | c::kCrHseOn);
    if (!wait(c::kCr, c::kCrHseReady, c::kCrHseReady)) {
      return ClockStart::NoCrystal;
    }
    rcc_.write(c::kPllcfgr, c::kPllcfgr168MHz);
    rcc_.write(c::kCr, rcc_.read(c::kCr) | c::kCrPllOn);
    if (!wait(c::kCr, c::kCrPllReady, c::kCrPllReady)) {
      return ClockStart::NoPllLock;
    }
    flash_.write(c::kFlashAcr, c::kAcr168MHz);  // the wait states before the faster clock
    rcc_.write(c::kCfgr, c::kCfgrPrescalers);   // the buses divided before they speed up
    rcc_.write(c::kCfgr, c::kCfgrPrescalers | c::kCfgrSwPll);
    return wait(c::kCfgr, c::kCfgrSwsMask, c::kCfgrSwsPll) ? ClockStart::Pll168MHz
                                                           : ClockStart::NoSwitch;
  }

  // The drive's peripherals clocked (their registers read 0 and ignore writes until then).
  void enable_drive_peripherals() {
    namespace c = rcc_clock;
    rcc_.write(c::kAhb1Enr, rcc_.read(c::kAhb1Enr) | c::kAhb1Gpio);
    rcc_.write(c::kApb1Enr, rcc_.read(c::kApb1Enr) | c::kApb1Drive);
    rcc_.write(c::kApb2Enr, rcc_.read(c::kApb2Enr) | c::kApb2Drive);
  }

 private:
  bool wait(std::uint32_t offset, std::uint32_t mask, std::uint32_t value) {
    for (std::uint32_t k = 0; k < kMaxPolls; ++k) {
      if ((rcc_.read(offset) & mask) == value) {
        return true;
      }
    }
    return false;
  }

  Rcc rcc_;
  Flash flash_;
};

}  // namespace slimo::hal::odrive_v3
