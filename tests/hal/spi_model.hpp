// A register-level model of an STM32F405 SPI master (RM0090 chapter 28) with one device on its
// bus: SPE, MSTR, the 16-bit frame (DFF), the clock mode (CPOL, CPHA) the device must be
// spoken in, DR written when TXE, the device's answer in DR with RXNE until DR is read, and the
// chip select the device sees (a frame counts only while it is selected). A frame in the wrong
// mode or width reaches the device garbled (bit-reversed halves): a driver error shows.
#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>

#include "hal/odrive_v3/spi.hpp"
#include "tests/hal/model_registers.hpp"

namespace slimo::testing {

class SpiModel {
 public:
  explicit SpiModel(std::function<std::uint16_t(std::uint16_t)> device)
      : device_(std::move(device)) {}

  std::uint32_t read(std::uint32_t offset) {
    namespace s = hal::odrive_v3::spi;
    if (offset == s::kCr1) {
      return cr1_;
    }
    if (offset == s::kSr) {
      return s::kSrTxEmpty | (rx_full_ ? s::kSrRxNotEmpty : 0U);
    }
    if (offset == s::kDr) {
      rx_full_ = false;
      return dr_;
    }
    throw std::out_of_range("SPI model: read of an unmodelled register");
  }
  void write(std::uint32_t offset, std::uint32_t v) {
    namespace s = hal::odrive_v3::spi;
    if (offset == s::kCr1) {
      cr1_ = v & 0xFFFFU;
      return;
    }
    if (offset != s::kDr) {
      throw std::out_of_range("SPI model: write of an unmodelled register");
    }
    if ((cr1_ & s::kCr1Enable) == 0U || (cr1_ & s::kCr1Master) == 0U) {
      return;  // not a running master: nothing is clocked
    }
    const bool right = (cr1_ & (s::kCr1Frame16 | s::kCr1Cpha | 2U)) ==
                       (s::kCr1Frame16 | s::kCr1Cpha);  // 16 bits, mode 1
    const auto out = static_cast<std::uint16_t>(v);
    const auto sent = right ? out : static_cast<std::uint16_t>((out << 8U) | (out >> 8U));
    dr_ = selected ? device_(sent) : 0xFFFF;
    rx_full_ = true;
    ++frames;
  }

  bool selected = false;  // the chip select as the device sees it
  int frames = 0;

 private:
  std::function<std::uint16_t(std::uint16_t)> device_;
  std::uint32_t cr1_ = 0, dr_ = 0;
  bool rx_full_ = false;
};

using SpiRegisters = ModelRegisters<SpiModel>;

struct ModelChipSelect {
  SpiModel* model;
  void select(bool on) const { model->selected = on; }
};

}  // namespace slimo::testing
