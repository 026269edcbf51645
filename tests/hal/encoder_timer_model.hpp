// A register-level model of a 16-bit general-purpose timer (TIM3/TIM4 of the STM32F405,
// RM0090 18.3.16 and 18.4) driven by a quadrature encoder, for the host tests of the encoder
// driver (hal/odrive_v3/quadrature_encoder.hpp). Modelled: CEN, the slave mode (SMS 001 and
// 010 count the edges of one input, 011 of both; any other mode does not count the encoder),
// the inputs' mapping (CC1S and CC2S must be 01, TI1 and TI2), CC1P reversing the direction,
// ARR (the counter wraps through it up and down), CNT read and written. Not modelled: the
// input filters' timing, capture, the other slave modes, interrupts.
#pragma once

#include <cstdint>
#include <stdexcept>

#include "hal/odrive_v3/quadrature_encoder.hpp"
#include "tests/hal/model_registers.hpp"

namespace slimo::testing {

class EncoderTimerModel {
 public:
  std::uint32_t read(std::uint32_t offset) const {
    namespace t = hal::odrive_v3::encoder_timer;
    switch (offset) {
      case t::kCr1:
        return cr1_;
      case t::kSmcr:
        return smcr_;
      case t::kCcmr1:
        return ccmr1_;
      case t::kCcer:
        return ccer_;
      case t::kCnt:
        return cnt_;
      case t::kArr:
        return arr_;
      default:
        throw std::out_of_range("timer model: read of an unmodelled register");
    }
  }
  void write(std::uint32_t offset, std::uint32_t v) {
    namespace t = hal::odrive_v3::encoder_timer;
    switch (offset) {
      case t::kCr1:
        cr1_ = v & 0x3FFU;
        return;
      case t::kSmcr:
        smcr_ = v & 0xFFF7U;
        return;
      case t::kCcmr1:
        ccmr1_ = v & 0xFFFFU;
        return;
      case t::kCcer:
        ccer_ = v & 0xBBBBU;
        return;
      case t::kCnt:
        cnt_ = v & 0xFFFFU;
        return;
      case t::kArr:
        arr_ = v & 0xFFFFU;
        return;
      default:
        throw std::out_of_range("timer model: write of an unmodelled register");
    }
  }

  // The shaft turns by `edges` quadrature edges (four a line; negative: backwards).
  void turn(std::int64_t edges) {
    const std::uint32_t sms = smcr_ & 7U;
    const bool inputs = (ccmr1_ & 3U) == 1U && ((ccmr1_ >> 8U) & 3U) == 1U;
    if ((cr1_ & 1U) == 0U || !inputs || sms < 1U || sms > 3U) {
      return;  // not counting the encoder
    }
    std::int64_t counts = sms == 3U ? edges : edges / 2;  // one input: half the edges
    if ((ccer_ & hal::odrive_v3::encoder_timer::kCcerInvertA) != 0U) {
      counts = -counts;
    }
    const std::int64_t period = static_cast<std::int64_t>(arr_) + 1;
    const std::int64_t next = (static_cast<std::int64_t>(cnt_) + counts) % period;
    cnt_ = static_cast<std::uint32_t>(next < 0 ? next + period : next);
  }

 private:
  std::uint32_t cr1_ = 0, smcr_ = 0, ccmr1_ = 0, ccer_ = 0, cnt_ = 0;
  std::uint32_t arr_ = 0xFFFFU;  // RM0090: ARR resets to all ones
};

using TimerRegisters = ModelRegisters<EncoderTimerModel>;

}  // namespace slimo::testing
