// ADC1's injected conversion of a shunt amplifier's output (RM0090 chapter 13), started by
// TIM1's updates (JEXTSEL = TIM1_TRGO, rising edge: bridge_pwm.hpp) and ending in the fast
// current interrupt (JEOCIE; fast_current_loop.hpp reads JDR1). One conversion a trigger, of
// one channel: with JL = 0 the sequence is JSQ4 alone (RM0090 13.13.12 — JSQ1 would be
// ignored). 12 bits; ADCCLK = PCLK2 / 4 = 21 MHz (at most 36 MHz); the sample time the
// amplifier needs, 15 cycles by default: a conversion then takes (15 + 12) / 21 MHz = 1.3 us,
// within the digital loop's 2 us delay (`slimo sil --adc-delay`).
//
// A template over ADC1's and the ADCs' common registers (hal/cortex_m/register_block.hpp).
#pragma once

#include <cstdint>

#include "hal/cortex_m/register_block.hpp"

namespace slimo::hal::odrive_v3 {

namespace injected {
inline constexpr std::uintptr_t kCommon = 0x40012300;  // CCR at 0x04
inline constexpr std::uint32_t kCcr = 0x04;
inline constexpr std::uint32_t kCr1 = 0x04;
inline constexpr std::uint32_t kCr2 = 0x08;
inline constexpr std::uint32_t kSmpr1 = 0x0C;  // channels 10..18
inline constexpr std::uint32_t kSmpr2 = 0x10;  // channels 0..9
inline constexpr std::uint32_t kJsqr = 0x38;
inline constexpr std::uint32_t kCcrPclk2Over4 = 1U << 16U;        // ADCPRE = 01
inline constexpr std::uint32_t kCr1InjectedInterrupt = 1U << 7U;  // JEOCIE
inline constexpr std::uint32_t kCr2On = 1U << 0U;                 // ADON
inline constexpr std::uint32_t kCr2Tim1Trgo = 1U << 16U;          // JEXTSEL = 0001
inline constexpr std::uint32_t kCr2RisingEdge = 1U << 20U;        // JEXTEN = 01
inline constexpr std::uint32_t kSample15Cycles = 1U;              // SMP = 001
inline constexpr double kAdcClockHz = 21e6;
}  // namespace injected

template <cortex_m::RegisterBlock R, cortex_m::RegisterBlock Common>
class InjectedAdc {
 public:
  InjectedAdc(R adc, Common common) : r_(adc), common_(common) {}

  // Converts `channel` (0..18) at each rising TIM1_TRGO, `sample` the SMP code.
  void start(std::uint32_t channel, std::uint32_t sample = injected::kSample15Cycles) {
    common_.write(injected::kCcr, injected::kCcrPclk2Over4);
    const std::uint32_t smpr = channel < 10 ? injected::kSmpr2 : injected::kSmpr1;
    const std::uint32_t shift = 3U * (channel < 10 ? channel : channel - 10U);
    r_.write(smpr, (r_.read(smpr) & ~(7U << shift)) | ((sample & 7U) << shift));
    r_.write(injected::kJsqr, (channel & 0x1FU) << 15U);        // JL = 0: JSQ4 is the sequence
    r_.write(injected::kCr1, injected::kCr1InjectedInterrupt);  // RES = 00: 12 bits
    r_.write(injected::kCr2, injected::kCr2On | injected::kCr2Tim1Trgo | injected::kCr2RisingEdge);
  }

  // A conversion's duration with SMP code `sample` (3, 15, 28, 56, 84, 112, 144, 480 cycles).
  static constexpr double conversion_seconds(std::uint32_t sample) {
    constexpr std::uint32_t kCycles[] = {3, 15, 28, 56, 84, 112, 144, 480};
    return (kCycles[sample & 7U] + 12.0) / injected::kAdcClockHz;
  }

 private:
  R r_;
  Common common_;
};

}  // namespace slimo::hal::odrive_v3
