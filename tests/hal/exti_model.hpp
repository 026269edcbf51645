// A register-level model of the STM32F405's external interrupt lines and their port selection
// (RM0090 chapters 9.2.3 and 12): SYSCFG_EXTICR1..4 (each line's port), EXTI IMR, EMR, RTSR,
// FTSR, SWIER and PR (rc_w1); an edge on a pin sets the line's pending bit when its port is
// the one selected and the edge enabled, and the interrupt is requested while the line is
// pending and unmasked. Not modelled: events, the lines beyond the 16 GPIO ones.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>

#include "tests/hal/model_registers.hpp"

namespace slimo::testing {

class SyscfgModel {
 public:
  std::uint32_t read(std::uint32_t offset) const { return regs_.at(index(offset)); }
  void write(std::uint32_t offset, std::uint32_t v) { regs_.at(index(offset)) = v & 0xFFFFU; }
  // The port (0: A, 1: B, ...) line `line` listens to.
  [[nodiscard]] std::uint32_t port_of(std::uint32_t line) const {
    return (regs_[line / 4] >> (4U * (line % 4))) & 0xFU;
  }

 private:
  static std::size_t index(std::uint32_t offset) {
    if (offset < 0x08 || offset > 0x14 || offset % 4 != 0) {
      throw std::out_of_range("SYSCFG model: only EXTICR1..4");
    }
    return (offset - 0x08) / 4;
  }
  std::array<std::uint32_t, 4> regs_{};
};

class ExtiModel {
 public:
  std::uint32_t read(std::uint32_t offset) const { return regs_.at(index(offset)); }
  void write(std::uint32_t offset, std::uint32_t v) {
    if (offset == 0x14) {  // PR: a 1 clears
      regs_[5] &= ~v;
      return;
    }
    regs_.at(index(offset)) = v;
  }
  // Pin `pin` of port `port` changes level.
  void edge(const SyscfgModel& syscfg, std::uint32_t port, std::uint32_t pin, bool rising) {
    if (syscfg.port_of(pin) != port) {
      return;
    }
    const std::uint32_t trigger = rising ? regs_[2] : regs_[3];  // RTSR, FTSR
    if ((trigger >> pin) & 1U) {
      regs_[5] |= 1U << pin;
    }
  }
  [[nodiscard]] bool interrupt(std::uint32_t line) const {
    return ((regs_[5] & regs_[0]) >> line) & 1U;  // pending and unmasked
  }

 private:
  static std::size_t index(std::uint32_t offset) {
    if (offset > 0x14 || offset % 4 != 0) {
      throw std::out_of_range("EXTI model: no such register");
    }
    return offset / 4;
  }
  std::array<std::uint32_t, 6> regs_{};
};

using SyscfgRegisters = ModelRegisters<SyscfgModel>;
using ExtiRegisters = ModelRegisters<ExtiModel>;

}  // namespace slimo::testing
