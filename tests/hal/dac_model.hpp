// A register-level model of the STM32F405's DAC (RM0090 chapter 14), for the host tests of the
// external loop's current reference (hal/odrive_v3/dac.hpp): CR (ENx, BOFFx, TENx of both
// channels), DHR12R1 and DHR12R2 (12-bit right-aligned, the upper bits ignored), the output
// of each channel — DHRx of 4095 of 3.3 V while enabled, not driven while not — and every
// voltage an enabled output has shown, in order (so that a start through another level
// shows). With TENx = 0 the output follows DHRx one APB1 cycle later: here at once. Not
// modelled: the other data formats, triggers, DMA, the noise and triangle generators.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <vector>

#include "hal/odrive_v3/dac.hpp"
#include "tests/hal/model_registers.hpp"

namespace slimo::testing {

class DacModel {
 public:
  std::uint32_t read(std::uint32_t offset) const {
    namespace d = hal::odrive_v3::dac;
    if (offset == d::kCr) {
      return cr_;
    }
    if (offset == d::kDhr12r1 || offset == d::kDhr12r2) {
      return dhr_[channel_of(offset)];
    }
    throw std::out_of_range("DAC model: unmodelled register");
  }
  void write(std::uint32_t offset, std::uint32_t v) {
    namespace d = hal::odrive_v3::dac;
    if (offset == d::kCr) {
      cr_ = v;
    } else if (offset == d::kDhr12r1 || offset == d::kDhr12r2) {
      dhr_[channel_of(offset)] = v & 0xFFFU;
    } else {
      throw std::out_of_range("DAC model: unmodelled register");
    }
    for (std::size_t ch = 0; ch < 2; ++ch) {
      if (const auto v_out = output(ch);
          v_out && (seen_[ch].empty() || seen_[ch].back() != *v_out)) {
        seen_[ch].push_back(*v_out);
      }
    }
  }

  // Channel ch's (0: PA4, 1: PA5) output voltage, none while disabled.
  [[nodiscard]] std::optional<double> output(std::size_t ch) const {
    if (((cr_ >> (16U * ch)) & 1U) == 0U) {
      return std::nullopt;
    }
    return static_cast<double>(dhr_[ch]) / 4095.0 * 3.3;
  }
  [[nodiscard]] bool buffered(std::size_t ch) const {
    return ((cr_ >> (16U * ch + 1U)) & 1U) == 0U;
  }
  [[nodiscard]] bool triggered(std::size_t ch) const {
    return ((cr_ >> (16U * ch + 2U)) & 1U) != 0U;
  }
  [[nodiscard]] const std::vector<double>& shown(std::size_t ch) const { return seen_[ch]; }

 private:
  static std::size_t channel_of(std::uint32_t offset) {
    return offset == hal::odrive_v3::dac::kDhr12r1 ? 0 : 1;
  }
  std::uint32_t cr_ = 0;
  std::array<std::uint32_t, 2> dhr_{};
  std::array<std::vector<double>, 2> seen_;
};

using DacRegisters = ModelRegisters<DacModel>;

}  // namespace slimo::testing
