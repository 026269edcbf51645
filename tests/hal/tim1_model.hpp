// A register-level model of the STM32F405's TIM1 as an H-bridge (RM0090 chapter 17), for the
// host tests of the bridge driver (hal/odrive_v3/bridge_pwm.hpp) and the fast current
// interrupt: CR1 (CEN, CMS), CR2's MMS, ARR, CCMR1's output modes of channels 1 and 2 (forced
// active, forced inactive, PWM modes counted as not forced), CCER's enables and polarities,
// BDTR's dead time (DTG decoded in its four ranges), OSSI/OSSR and MOE. What it gives: the four
// gate signals (CH1, CH1N, CH2, CH2N) after a given time since the last change, with the dead
// time inserted on each rising edge; the update events (TRGO) of a counter period. Not
// modelled: the break input, lock levels, repetition counter, the other channels.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>

#include "hal/odrive_v3/bridge_pwm.hpp"
#include "tests/hal/model_registers.hpp"

namespace slimo::testing {

struct Gates {
  bool ch1 = false, ch1n = false, ch2 = false, ch2n = false;
};

class Tim1Model {
 public:
  std::uint32_t read(std::uint32_t offset) const {
    if (offset >= regs_.size() * 4) {
      throw std::out_of_range("TIM1 model: read beyond its registers");
    }
    return regs_[offset / 4];
  }
  void write(std::uint32_t offset, std::uint32_t v) {
    if (offset >= regs_.size() * 4) {
      throw std::out_of_range("TIM1 model: write beyond its registers");
    }
    if (offset == hal::odrive_v3::pwm::kCcmr1 && v != regs_[offset / 4]) {
      since_change_ = 0.0;  // the reference of a channel moved: dead time from now
      previous_ = refs();
    }
    regs_[offset / 4] = v;
  }

  void elapse(double seconds) { since_change_ += seconds; }

  // The dead time DTG codes for (RM0090 17.4.18), in seconds at 168 MHz.
  [[nodiscard]] double dead_time() const {
    const std::uint32_t dtg = regs_[hal::odrive_v3::tim1::kBdtr / 4] & 0xFFU;
    double q = 0.0;
    if ((dtg & 0x80U) == 0U) {
      q = dtg;
    } else if ((dtg & 0xC0U) == 0x80U) {
      q = 2.0 * (64 + (dtg & 0x3FU));
    } else if ((dtg & 0xE0U) == 0xC0U) {
      q = 8.0 * (32 + (dtg & 0x1FU));
    } else {
      q = 16.0 * (32 + (dtg & 0x1FU));
    }
    return q / 168e6;
  }

  // The gate signals now.
  [[nodiscard]] Gates gates() const {
    namespace t = hal::odrive_v3::tim1;
    const std::uint32_t bdtr = regs_[t::kBdtr / 4], ccer = regs_[t::kCcer / 4];
    if ((bdtr & t::kBdtrMoe) == 0U || (regs_[t::kCr1 / 4] & t::kCr1Enable) == 0U) {
      return {};  // idle: OISx = 0, all low
    }
    const std::array<bool, 2> now = refs();
    const bool dead = since_change_ < dead_time();
    Gates g;
    for (int ch = 0; ch < 2; ++ch) {
      const bool ref = now[ch];
      const bool moved = ref != previous_[ch];
      const bool high = ref && !(dead && moved);  // the rising edge waits the dead time
      const bool low = !ref && !(dead && moved);
      const bool pos = (ccer & (1U << (4 * ch))) != 0U && high;
      const bool neg = (ccer & (4U << (4 * ch))) != 0U && low;
      (ch == 0 ? g.ch1 : g.ch2) = pos;
      (ch == 0 ? g.ch1n : g.ch2n) = neg;
    }
    return g;
  }

  // Updates (TRGO with MMS = 010) in one counter period: two in centre-aligned mode (at the
  // top and the bottom), one edge-aligned; their spacing in timer ticks.
  [[nodiscard]] double update_interval_ticks() const {
    namespace t = hal::odrive_v3::tim1;
    const bool centre = (regs_[t::kCr1 / 4] & (3U << 5U)) != 0U;
    const double arr = regs_[t::kArr / 4];
    return centre ? arr : arr + 1.0;
  }
  [[nodiscard]] bool triggers_adc() const {
    return ((regs_[hal::odrive_v3::tim1::kCr2 / 4] >> 4U) & 7U) == 2U;
  }

 private:
  // The channels' references: forced active 1, forced inactive 0.
  [[nodiscard]] std::array<bool, 2> refs() const {
    const std::uint32_t ccmr1 = regs_[hal::odrive_v3::pwm::kCcmr1 / 4];
    return {((ccmr1 >> 4U) & 7U) == 5U, ((ccmr1 >> 12U) & 7U) == 5U};
  }

  std::array<std::uint32_t, 0x50 / 4> regs_{};
  std::array<bool, 2> previous_{};
  double since_change_ = 1.0;
};

using Tim1Registers = ModelRegisters<Tim1Model>;

}  // namespace slimo::testing
