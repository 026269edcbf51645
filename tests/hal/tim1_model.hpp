// A register-level model of the STM32F405's TIM1 as an H-bridge (RM0090 chapter 17), for the
// host tests of the bridge driver (hal/odrive_v3/bridge_pwm.hpp) and the fast current
// interrupt: CR1 (CEN, CMS), CR2's MMS, ARR, CCMR1's and CCMR2's output modes of channels 1
// to 3 (forced active, forced inactive, PWM modes counted as not forced), CCER's enables, BDTR's
// dead time (DTG decoded in its four ranges), OSSI/OSSR and MOE. What it gives: the six gate
// signals (CHx, CHxN) after a given time since each channel's last change, with the dead time
// inserted on each rising edge; the update events (TRGO) of a counter period. Not modelled:
// the break input, lock levels, repetition counter, polarities, channel 4.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>

#include "hal/odrive_v3/bridge_pwm.hpp"
#include "tests/hal/model_registers.hpp"

namespace slimo::testing {

// The gate signals, channel by channel (index 0: channel 1, phase A).
struct Gates {
  std::array<bool, 3> high{}, low{};
  [[nodiscard]] bool any() const {
    for (int k = 0; k < 3; ++k) {
      if (high[k] || low[k]) {
        return true;
      }
    }
    return false;
  }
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
    const std::array<bool, 3> before = refs();
    regs_[offset / 4] = v;
    const std::array<bool, 3> after = refs();
    for (std::size_t ch = 0; ch < 3; ++ch) {
      if (after[ch] != before[ch]) {
        since_change_[ch] = 0.0;  // the channel's reference moved: its dead time from now
        previous_[ch] = before[ch];
      }
    }
  }

  void elapse(double seconds) {
    for (double& t : since_change_) {
      t += seconds;
    }
  }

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
    const std::array<bool, 3> now = refs();
    Gates g;
    for (std::size_t ch = 0; ch < 3; ++ch) {
      const bool ref = now[ch];
      const bool waiting = since_change_[ch] < dead_time() && ref != previous_[ch];
      // the rising edge of either side waits the dead time; a disabled output is not driven
      g.high[ch] = (ccer & (1U << (4 * ch))) != 0U && ref && !waiting;
      g.low[ch] = (ccer & (4U << (4 * ch))) != 0U && !ref && !waiting;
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
  [[nodiscard]] std::array<bool, 3> refs() const {
    const std::uint32_t ccmr1 = regs_[hal::odrive_v3::pwm::kCcmr1 / 4];
    const std::uint32_t ccmr2 = regs_[hal::odrive_v3::pwm::kCcmr2 / 4];
    return {((ccmr1 >> 4U) & 7U) == 5U, ((ccmr1 >> 12U) & 7U) == 5U, ((ccmr2 >> 4U) & 7U) == 5U};
  }

  std::array<std::uint32_t, 0x50 / 4> regs_{};
  std::array<bool, 3> previous_{};
  std::array<double, 3> since_change_{1.0, 1.0, 1.0};
};

using Tim1Registers = ModelRegisters<Tim1Model>;

}  // namespace slimo::testing
