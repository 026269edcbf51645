// A register-level model of an STM32F405 GPIO port (RM0090 chapter 8): MODER, OTYPER, OSPEEDR,
// PUPDR, IDR (the pins' inputs), ODR (set and reset through BSRR, set winning), AFRL/AFRH; what
// each pin then is (an input, an output at its level, an alternate function and which, analog),
// and every level a pin driven as an output has shown (a glitch shows as a level it should
// never have had). Not modelled: LCKR, the open-drain electrical behaviour.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "hal/odrive_v3/gpio.hpp"
#include "tests/hal/model_registers.hpp"

namespace slimo::testing {

class GpioModel {
 public:
  std::uint32_t read(std::uint32_t offset) const {
    if (offset == hal::odrive_v3::gpio::kIdr) {
      return inputs;
    }
    return regs_.at(offset / 4);
  }
  void write(std::uint32_t offset, std::uint32_t v) {
    namespace g = hal::odrive_v3::gpio;
    if (offset == g::kBsrr) {
      regs_[0x14 / 4] = (regs_[0x14 / 4] & ~(v >> 16U)) | (v & 0xFFFFU);  // set wins
    } else if (offset == g::kIdr) {
      return;  // read only
    } else {
      regs_.at(offset / 4) = v;
    }
    record();
  }

  [[nodiscard]] hal::odrive_v3::PinMode mode(std::uint32_t pin) const {
    return static_cast<hal::odrive_v3::PinMode>((regs_[0] >> (2U * pin)) & 3U);
  }
  [[nodiscard]] std::uint32_t alternate(std::uint32_t pin) const {
    return (regs_[(pin < 8 ? 0x20 : 0x24) / 4] >> (4U * (pin % 8U))) & 0xFU;
  }
  [[nodiscard]] std::uint32_t pull(std::uint32_t pin) const {
    return (regs_[0x0C / 4] >> (2U * pin)) & 3U;
  }
  [[nodiscard]] bool output_level(std::uint32_t pin) const {
    return ((regs_[0x14 / 4] >> pin) & 1U) != 0U;
  }
  // The levels pin showed while an output, in order.
  [[nodiscard]] const std::vector<bool>& levels(std::uint32_t pin) const { return seen_[pin]; }

  std::uint32_t inputs = 0;  // IDR: what the pins read

 private:
  void record() {
    for (std::uint32_t pin = 0; pin < 16; ++pin) {
      if (mode(pin) == hal::odrive_v3::PinMode::Output) {
        const bool level = output_level(pin);
        if (seen_[pin].empty() || seen_[pin].back() != level) {
          seen_[pin].push_back(level);
        }
      }
    }
  }
  std::array<std::uint32_t, 10> regs_{};  // MODER .. AFRH at 0x00 .. 0x24
  std::array<std::vector<bool>, 16> seen_;
};

using GpioRegisters = ModelRegisters<GpioModel>;

}  // namespace slimo::testing
