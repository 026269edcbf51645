// An SPI master of the STM32F405 (RM0090 chapter 28) for the DRV8301s: 16-bit frames, mode 1
// (CPOL 0, CPHA 1: the DRV8301's, SLOS719 8.5.1), software chip select on a GPIO pin, at most
// 10 MHz (f_PCLK / 8 from APB1's 42 MHz: 5.25 MHz). One frame at a time, polled: the DRV8301
// is set up at start-up and read when its nFAULT pin trips, never in the control step; each
// wait is bounded, and a transfer that never completes answers 0xFFFF (as a line nobody
// drives, which the DRV8301 driver refuses).
//
// A template over the SPI's registers (hal/cortex_m/register_block.hpp) and the chip-select
// pin (select(bool)).
#pragma once

#include <concepts>
#include <cstdint>

#include "hal/cortex_m/register_block.hpp"

namespace slimo::hal::odrive_v3 {

namespace spi {
inline constexpr std::uintptr_t kSpi3 = 0x40003C00;
inline constexpr std::uint32_t kCr1 = 0x00;
inline constexpr std::uint32_t kSr = 0x08;
inline constexpr std::uint32_t kDr = 0x0C;
inline constexpr std::uint32_t kCr1Cpha = 1U << 0U;
inline constexpr std::uint32_t kCr1Master = 1U << 2U;
inline constexpr std::uint32_t kCr1BaudDiv8 = 2U << 3U;
inline constexpr std::uint32_t kCr1Enable = 1U << 6U;
inline constexpr std::uint32_t kCr1Ssi = 1U << 8U;  // with SSM: NSS held high, master kept
inline constexpr std::uint32_t kCr1Ssm = 1U << 9U;
inline constexpr std::uint32_t kCr1Frame16 = 1U << 11U;
inline constexpr std::uint32_t kSrRxNotEmpty = 1U << 0U;
inline constexpr std::uint32_t kSrTxEmpty = 1U << 1U;
inline constexpr std::uint32_t kSrBusy = 1U << 7U;
inline constexpr std::uint32_t kCr1Mode1 =
    kCr1Cpha | kCr1Master | kCr1BaudDiv8 | kCr1Ssi | kCr1Ssm | kCr1Frame16;
}  // namespace spi

template <class P>
concept ChipSelect = requires(P& p) {
  {p.select(true)};
};

// A GPIO output through its port's bit set/reset register (RM0090 8.4.7): atomic, no
// read-modify-write. `active_low`: the chip is selected with the pin low (the DRV8301's nSCS).
struct GpioPin {
  std::uintptr_t port;
  std::uint32_t pin;
  bool active_low = true;
  void select(bool on) const {
    const bool high = on != active_low;
    cortex_m::reg(port + 0x18U) = high ? 1U << pin : 1U << (pin + 16U);
  }
};

template <cortex_m::RegisterBlock R, ChipSelect Cs>
class SpiMaster {
 public:
  static constexpr std::uint32_t kMaxPolls = 10'000;  // a 16-bit frame is 3 us at 5.25 MHz

  SpiMaster(R regs, Cs cs) : r_(regs), cs_(cs) {}

  void start() {
    cs_.select(false);
    r_.write(spi::kCr1, spi::kCr1Mode1);
    r_.write(spi::kCr1, spi::kCr1Mode1 | spi::kCr1Enable);
  }

  std::uint16_t transfer(std::uint16_t out) {
    cs_.select(true);
    (void)r_.read(spi::kDr);  // a stale byte from before: not this frame's answer
    std::uint16_t in = 0xFFFF;
    if (wait(spi::kSrTxEmpty)) {
      r_.write(spi::kDr, out);
      if (wait(spi::kSrRxNotEmpty)) {
        in = static_cast<std::uint16_t>(r_.read(spi::kDr));
      }
    }
    for (std::uint32_t k = 0; k < kMaxPolls && (r_.read(spi::kSr) & spi::kSrBusy) != 0U; ++k) {
    }
    cs_.select(false);  // the DRV8301 takes the frame at nSCS's rising edge
    return in;
  }

 private:
  bool wait(std::uint32_t flag) {
    for (std::uint32_t k = 0; k < kMaxPolls; ++k) {
      if ((r_.read(spi::kSr) & flag) != 0U) {
        return true;
      }
    }
    return false;
  }

  R r_;
  Cs cs_;
};

}  // namespace slimo::hal::odrive_v3
