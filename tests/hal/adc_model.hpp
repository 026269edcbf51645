// A register-level model of ADC1's injected group (RM0090 chapter 13), for the host tests of
// the current sensing (hal/odrive_v3/injected_adc.hpp): ADON, the injected sequence (JL and
// JSQ1..4: with JL = n - 1 the conversions are JSQ(4-n+1)..JSQ4, their results JDR1..JDRn),
// the external trigger (JEXTSEL, JEXTEN) answering TIM1's TRGO, the 12-bit resolution (RES),
// the sample times (SMPR1, SMPR2) and ADCPRE (the common CCR) giving the sequence's duration,
// JDRk with the offset JOFRk taken off, JEOC (rc_w0, set when the whole sequence is done) and
// the interrupt it raises with JEOCIE. The analog
// inputs are volts on 0..3.3 V. Not modelled: the regular group, DMA, the other ADCs,
// watchdogs.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "hal/odrive_v3/injected_adc.hpp"
#include "tests/hal/model_registers.hpp"

namespace slimo::testing {

class AdcModel {
 public:
  std::uint32_t read(std::uint32_t offset) const { return at(offset); }
  void write(std::uint32_t offset, std::uint32_t v) {
    if (offset == 0x00) {  // SR: rc_w0
      at(offset) &= v;
      return;
    }
    at(offset) = v;
  }

  // The ADCs' common registers (CCR).
  struct Common {
    std::uint32_t ccr = 0;
    std::uint32_t read(std::uint32_t offset) const {
      return offset == hal::odrive_v3::injected::kCcr ? ccr : throw std::out_of_range("CCR");
    }
    void write(std::uint32_t offset, std::uint32_t v) {
      if (offset != hal::odrive_v3::injected::kCcr) {
        throw std::out_of_range("ADC common model: only CCR");
      }
      ccr = v;
    }
  } common;

  // TIM1's TRGO rises: the injected sequence converts if the trigger is this one. Returns the
  // sequence's duration, or a negative number when nothing was started.
  double tim1_trgo() {
    namespace a = hal::odrive_v3::injected;
    const std::uint32_t cr2 = at(a::kCr2);
    const bool on = (cr2 & a::kCr2On) != 0U;
    const bool trigger = ((cr2 >> 16U) & 0xFU) == 1U && ((cr2 >> 20U) & 3U) == 1U;
    if (!on || !trigger) {
      return -1.0;
    }
    const std::uint32_t jsqr = at(a::kJsqr);
    const std::uint32_t jl = (jsqr >> 20U) & 3U;
    const std::uint32_t bits = 12U - 2U * ((at(a::kCr1) >> 24U) & 3U);
    const double full = std::ldexp(1.0, static_cast<int>(bits)) - 1.0;
    constexpr std::array<double, 8> kCycles{3, 15, 28, 56, 84, 112, 144, 480};
    const double adcclk = 84e6 / (2.0 * (((common.ccr >> 16U) & 3U) + 1.0));
    double duration = 0.0;
    for (std::uint32_t k = 0; k <= jl; ++k) {
      const std::uint32_t slot = 3U - jl + k;  // JSQ(4 - JL + k), counted 0..3
      const std::uint32_t channel = (jsqr >> (5U * slot)) & 0x1FU;
      const auto code = static_cast<std::int32_t>(std::lround(volts.at(channel) / 3.3 * full));
      const std::uint32_t offset = at(0x14 + 4U * k) & 0xFFFU;  // JOFRk
      at(0x3C + 4U * k) = static_cast<std::uint32_t>(code - static_cast<std::int32_t>(offset));
      const std::uint32_t smp = channel < 10 ? (at(a::kSmpr2) >> (3U * channel)) & 7U
                                             : (at(a::kSmpr1) >> (3U * (channel - 10U))) & 7U;
      duration += (kCycles[smp] + bits) / adcclk;
    }
    at(0x00) |= 1U << 2U;  // JEOC
    interrupt = (at(a::kCr1) & a::kCr1InjectedInterrupt) != 0U;
    return duration;
  }

  std::array<double, 19> volts{};  // the analog inputs
  bool interrupt = false;          // JEOC with JEOCIE: the fast interrupt is taken

 private:
  std::uint32_t& at(std::uint32_t offset) {
    if (offset >= 0x50 || offset % 4 != 0) {
      throw std::out_of_range("ADC model: no such register");
    }
    return regs_[offset / 4];
  }
  [[nodiscard]] std::uint32_t at(std::uint32_t offset) const {
    return const_cast<AdcModel*>(this)->at(offset);
  }
  std::array<std::uint32_t, 0x50 / 4> regs_{};
};

using AdcRegisters = ModelRegisters<AdcModel>;
struct AdcCommonRegisters {
  AdcModel* model;
  std::uint32_t read(std::uint32_t offset) const { return model->common.read(offset); }
  void write(std::uint32_t offset, std::uint32_t v) const { model->common.write(offset, v); }
};

}  // namespace slimo::testing
