// A register-level model of the STM32F405's TIM1 as an H-bridge (RM0090 chapter 17), for the
// host tests of the bridge driver (hal/odrive_v3/bridge_pwm.hpp) and the fast current
// interrupt: CR1 (CEN, CMS, DIR read back), CR2's MMS, ARR, EGR's UG, CCMR1's and CCMR2's
// output modes of channels 1 to 3 (forced active, forced inactive, PWM modes 1 and 2 with
// OCxPE), CCR1..3 with their shadow registers loaded at each update when preloaded, CCER's
// enables, BDTR's dead time (DTG decoded in its four ranges), OSSI/OSSR and MOE; the counter
// in centre-aligned mode 1 (0 up to ARR - 1, the overflow update, ARR down to 1, the underflow
// update), advanced tick by tick of 168 MHz while a channel is in a PWM mode. What it gives:
// the six gate signals (CHx, CHxN) after a given time since each channel's last change, with
// the dead time inserted on each rising edge; the update events (TRGO), counted. Not
// modelled: the break input, lock levels, repetition counter, polarities, channel 4.
#pragma once

#include <array>
#include <cmath>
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
    namespace t = hal::odrive_v3::tim1;
    if (offset == t::kCr1) {
      return (regs_[0] & ~t::kCr1Down) | (down_ ? t::kCr1Down : 0U);
    }
    return regs_[offset / 4];
  }
  void write(std::uint32_t offset, std::uint32_t v) {
    if (offset >= regs_.size() * 4) {
      throw std::out_of_range("TIM1 model: write beyond its registers");
    }
    const std::array<bool, 3> before = refs();
    regs_[offset / 4] = v;
    namespace t = hal::odrive_v3::tim1;
    if (offset == t::kEgr && (v & 1U) != 0U) {  // UG: the counter restarts, shadows loaded
      cnt_ = 0;
      down_ = false;
      load_shadows();
    } else if (offset >= kCcr1 && offset <= kCcr1 + 8 && !preloaded((offset - kCcr1) / 4)) {
      shadow_[(offset - kCcr1) / 4] = v;
    }
    note_changes(before);
  }

  // Time passes: tick by tick while a channel is in a PWM mode and the counter runs (its
  // references move with it), at once otherwise.
  void elapse(double seconds) {
    namespace t = hal::odrive_v3::tim1;
    const bool counting = (regs_[0] & t::kCr1Enable) != 0U && any_pwm_mode();
    if (!counting) {
      for (double& since : since_change_) {
        since += seconds;
      }
      return;
    }
    const auto ticks = static_cast<long>(std::lround(seconds * kTickHz));
    for (long k = 0; k < ticks; ++k) {
      const std::array<bool, 3> before = refs();
      count();
      for (double& since : since_change_) {
        since += 1.0 / kTickHz;
      }
      note_changes(before);
    }
  }
  [[nodiscard]] std::uint32_t counter() const { return cnt_; }
  [[nodiscard]] long updates() const { return updates_; }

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
  [[nodiscard]] std::uint32_t compare(std::size_t ch) const { return shadow_[ch]; }
  [[nodiscard]] bool triggers_adc() const {
    return ((regs_[hal::odrive_v3::tim1::kCr2 / 4] >> 4U) & 7U) == 2U;
  }

 private:
  static constexpr double kTickHz = 168e6;
  static constexpr std::uint32_t kCcr1 = 0x34;

  // Channel ch's output-compare mode (OCxM) and preload enable (OCxPE).
  [[nodiscard]] std::uint32_t mode(std::size_t ch) const {
    const std::uint32_t ccmr =
        regs_[(ch < 2 ? hal::odrive_v3::pwm::kCcmr1 : hal::odrive_v3::pwm::kCcmr2) / 4];
    return (ccmr >> (ch % 2 == 0 ? 4U : 12U)) & 7U;
  }
  [[nodiscard]] bool preloaded(std::size_t ch) const {
    const std::uint32_t ccmr =
        regs_[(ch < 2 ? hal::odrive_v3::pwm::kCcmr1 : hal::odrive_v3::pwm::kCcmr2) / 4];
    return ((ccmr >> (ch % 2 == 0 ? 3U : 11U)) & 1U) != 0U;
  }
  [[nodiscard]] bool any_pwm_mode() const {
    return mode(0) >= 6U || mode(1) >= 6U || mode(2) >= 6U;
  }
  // The channels' references: forced active 1, forced inactive 0; PWM mode 1 active while the
  // counter is below the compare value, PWM mode 2 the opposite.
  [[nodiscard]] std::array<bool, 3> refs() const {
    std::array<bool, 3> r{};
    for (std::size_t ch = 0; ch < 3; ++ch) {
      const std::uint32_t m = mode(ch);
      r[ch] = m == 5U || (m == 6U && cnt_ < shadow_[ch]) || (m == 7U && cnt_ >= shadow_[ch]);
    }
    return r;
  }
  void note_changes(const std::array<bool, 3>& before) {
    const std::array<bool, 3> after = refs();
    for (std::size_t ch = 0; ch < 3; ++ch) {
      if (after[ch] != before[ch]) {
        since_change_[ch] = 0.0;  // the channel's reference moved: its dead time from now
        previous_[ch] = before[ch];
      }
    }
  }
  void load_shadows() {
    for (std::size_t ch = 0; ch < 3; ++ch) {
      shadow_[ch] = regs_[(kCcr1 + 4 * ch) / 4];
    }
  }
  // One tick of centre-aligned mode 1: up to ARR (the overflow), down to 0 (the underflow).
  void count() {
    const std::uint32_t arr = regs_[hal::odrive_v3::tim1::kArr / 4];
    if (!down_) {
      if (++cnt_ >= arr) {
        down_ = true;
        update();
      }
    } else if (--cnt_ == 0) {
      down_ = false;
      update();
    }
  }
  void update() {
    ++updates_;
    load_shadows();
  }

  std::array<std::uint32_t, 0x50 / 4> regs_{};
  std::array<std::uint32_t, 3> shadow_{};
  std::uint32_t cnt_ = 0;
  bool down_ = false;
  long updates_ = 0;
  std::array<bool, 3> previous_{};
  std::array<double, 3> since_change_{1.0, 1.0, 1.0};
};

using Tim1Registers = ModelRegisters<Tim1Model>;

}  // namespace slimo::testing
