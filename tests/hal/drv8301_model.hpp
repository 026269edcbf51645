// A model of the DRV8301's SPI interface (TI SLOS719, 8.5): 16-bit frames, the answer to each
// frame in the next (bit 15 the previous frame's fault, bits 14..11 its address, bits 10..0
// the register's value); Control 1 and 2 written and read, the status registers read only
// (writes to them a frame fault), addresses beyond 3 a frame fault; the faults the power stage
// latches into Status 1 (FAULT with them), cleared by Control 1's GATE_RESET, which reads back
// as 0. Not modelled: the chip's protection itself (the tests inject its result), the SPI's
// timing, the power-up default values beyond zero.
#pragma once

#include <array>
#include <cstdint>

#include "hal/odrive_v3/drv8301.hpp"

namespace slimo::testing {

class Drv8301Model {
 public:
  std::uint16_t transfer(std::uint16_t in) {
    const std::uint16_t out = answer_;
    namespace d = hal::odrive_v3::drv8301;
    const std::uint16_t address = (in >> 11U) & 0xFU;
    const bool reading = (in & d::kRead) != 0U;
    if (!powered) {
      return 0xFFFF;  // MISO pulled up, nobody driving it
    }
    if (address > 3 || (!reading && address < 2)) {
      answer_ = static_cast<std::uint16_t>(d::kFrameFault | (address << 11U));
      return out;
    }
    if (!reading) {
      std::uint16_t data = in & d::kDataMask;
      if (address == d::kControl1 && (data & d::kControl1GateReset) != 0U) {
        latched_ = 0;
        data = static_cast<std::uint16_t>(data & ~d::kControl1GateReset);
      }
      regs_[address] = data;
    }
    answer_ = static_cast<std::uint16_t>((address << 11U) | value(address));
    return out;
  }

  // The power stage trips: these Status 1 bits latch (FAULT with them).
  void trip(std::uint16_t status1_bits) { latched_ |= status1_bits; }
  // The nFAULT output's level: low while a fault is latched.
  [[nodiscard]] bool n_fault() const { return latched_ == 0U; }

  bool powered = true;
  [[nodiscard]] std::uint16_t control(std::uint16_t address) const { return regs_[address]; }

 private:
  [[nodiscard]] std::uint16_t value(std::uint16_t address) const {
    namespace d = hal::odrive_v3::drv8301;
    if (address == d::kStatus1) {
      return latched_ != 0U ? static_cast<std::uint16_t>(latched_ | d::kStatus1Fault) : 0U;
    }
    if (address == d::kStatus2) {
      return 0x1;  // device id
    }
    return regs_[address];
  }

  std::array<std::uint16_t, 4> regs_{};
  std::uint16_t latched_ = 0;
  std::uint16_t answer_ = 0;
};

struct Drv8301Spi {
  Drv8301Model* model;
  std::uint16_t transfer(std::uint16_t out) const { return model->transfer(out); }
};

}  // namespace slimo::testing
