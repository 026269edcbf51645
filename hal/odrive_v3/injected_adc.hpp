// ADC1's injected conversion of the two shunt amplifiers' outputs (RM0090 chapter 13), started
// by TIM1's updates (JEXTSEL = TIM1_TRGO, rising edge: bridge_pwm.hpp) and ending in the fast
// current interrupt (JEOCIE; fast_current_loop.hpp reads JDR1 and JDR2). A sequence of two
// conversions a trigger, phase B's shunt then phase C's: with JL = 1 the sequence is JSQ3,
// JSQ4 (RM0090 13.13.12 — JSQ1 and JSQ2 are then ignored), their results JDR1 and JDR2. 12
// bits; ADCCLK = PCLK2 / 4 = 21 MHz (at most 36 MHz); the sample time the amplifiers need, 15
// cycles by default: the sequence then takes 2 (15 + 12) / 21 MHz = 2.6 us, which is the
// digital loop's delay to give the SIL (`slimo sil --adc-delay`, 2 us by default: the
// conversion the interrupt reads is the sequence's second, 2.6 us after the trigger).
//
// A template over ADC1's and the ADCs' common registers (hal/cortex_m/register_block.hpp).
#pragma once

#include <cstdint>

#include "hal/cortex_m/register_block.hpp"

namespace slimo::hal::odrive_v3 {

namespace adc {
inline constexpr std::uintptr_t kAdc1 = 0x40012000;
inline constexpr std::uint32_t kSr = 0x00;
inline constexpr std::uint32_t kJdr1 = 0x3C;        // the sequence's first: phase B's shunt
inline constexpr std::uint32_t kJdr2 = 0x40;        // its second: phase C's
inline constexpr std::uint32_t kSrJeoc = 1U << 2U;  // injected conversions done (rc_w0)
}  // namespace adc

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
inline constexpr int kAdcIrq = 18;  // ADC1..3's global interrupt (RM0090 table 61)
}  // namespace injected

// The two shunts' mean codes over a number of sequences; measured false when the ADC did not
// convert that many within the bound (no trigger: TIM1 not running).
struct ShuntOffsets {
  bool measured = false;
  std::int32_t b = 0;
  std::int32_t c = 0;
};

template <cortex_m::RegisterBlock R, cortex_m::RegisterBlock Common>
class InjectedAdc {
 public:
  InjectedAdc(R adc, Common common) : r_(adc), common_(common) {}

  // Converts `first` then `second` (channels 0..18) at each rising TIM1_TRGO, `sample` the
  // SMP code of both.
  void start(std::uint32_t first, std::uint32_t second,
             std::uint32_t sample = injected::kSample15Cycles) {
    common_.write(injected::kCcr, injected::kCcrPclk2Over4);
    set_sample_time(first, sample);
    set_sample_time(second, sample);
    // JL = 1 (bits 21..20): JSQ3 (bits 14..10) then JSQ4 (bits 19..15).
    r_.write(injected::kJsqr, (1U << 20U) | ((first & 0x1FU) << 10U) | ((second & 0x1FU) << 15U));
    r_.write(injected::kCr1, injected::kCr1InjectedInterrupt);  // RES = 00: 12 bits
    r_.write(injected::kCr2, injected::kCr2On | injected::kCr2Tim1Trgo | injected::kCr2RisingEdge);
  }

  // The mean of `count` sequences' codes, polled (the fast interrupt not yet enabled), each
  // awaited for at most `polls` reads of SR: at the bring-up, the bridge off and the motor at
  // rest, the amplifiers' zero-current outputs.
  ShuntOffsets measure_offsets(std::uint32_t count, std::uint32_t polls) {
    if (count == 0) {
      return {};  // nothing measured
    }
    std::uint64_t sum_b = 0;  // 16-bit codes: no count overflows it
    std::uint64_t sum_c = 0;
    for (std::uint32_t k = 0; k < count; ++k) {
      if (!await_sequence(polls)) {
        return {};
      }
      sum_b += r_.read(adc::kJdr1) & 0xFFFFU;
      sum_c += r_.read(adc::kJdr2) & 0xFFFFU;
      r_.write(adc::kSr, ~adc::kSrJeoc);
    }
    const auto mean = [count](std::uint64_t sum) {
      return static_cast<std::int32_t>((sum + count / 2) / count);  // rounded, at most 65535
    };
    return {true, mean(sum_b), mean(sum_c)};
  }

  // The sequence's duration with SMP code `sample` (3, 15, 28, 56, 84, 112, 144, 480 cycles):
  // two conversions of 12 cycles after the sampling each.
  static constexpr double sequence_seconds(std::uint32_t sample) {
    constexpr std::uint32_t kCycles[] = {3, 15, 28, 56, 84, 112, 144, 480};
    return 2.0 * (kCycles[sample & 7U] + 12.0) / injected::kAdcClockHz;
  }

 private:
  bool await_sequence(std::uint32_t polls) {
    for (std::uint32_t k = 0; k < polls; ++k) {
      if ((r_.read(adc::kSr) & adc::kSrJeoc) != 0U) {
        return true;
      }
    }
    return false;
  }

  void set_sample_time(std::uint32_t channel, std::uint32_t sample) {
    const std::uint32_t smpr = channel < 10 ? injected::kSmpr2 : injected::kSmpr1;
    const std::uint32_t shift = 3U * (channel < 10 ? channel : channel - 10U);
    r_.write(smpr, (r_.read(smpr) & ~(7U << shift)) | ((sample & 7U) << shift));
  }

  R r_;
  Common common_;
};

}  // namespace slimo::hal::odrive_v3
