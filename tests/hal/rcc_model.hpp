// A register-level model of the STM32F405's reset and clock control (RM0090 chapter 7) and the
// flash latency it needs (table 10), for the host tests of the clock tree
// (hal/odrive_v3/clock_tree.hpp): HSEON/HSERDY (after a start-up of some reads, or never
// without a crystal), the main PLL's M, N, P, Q and source (written only while it is off),
// PLLON/PLLRDY (lock only with a VCO of 100..432 MHz and an input of 1..2 MHz), SW/SWS, the
// AHB/APB prescalers; the frequencies they give; and a violation recorded when SYSCLK is
// switched above what the flash's wait states allow or APB1/APB2 run above 42/84 MHz; the
// peripheral clock enables AHB1ENR, APB1ENR and APB2ENR (clocked(): whether a peripheral's
// bit is set). Not modelled: the HSI/LSE/LSI controls, the I2S PLL, the clock security
// system, the other buses' enables, resets.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "hal/odrive_v3/clock_tree.hpp"
#include "tests/hal/model_registers.hpp"

namespace slimo::testing {

class RccModel {
 public:
  std::uint32_t read(std::uint32_t offset) {
    namespace c = hal::odrive_v3::rcc_clock;
    if (offset == c::kCr) {
      if ((cr_ & c::kCrHseOn) != 0U && crystal && ++hse_reads_ > 20) {
        cr_ |= c::kCrHseReady;
      }
      if ((cr_ & c::kCrPllOn) != 0U && pll_valid() && ++pll_reads_ > 50) {
        cr_ |= c::kCrPllReady;
      }
      return cr_;
    }
    if (offset == c::kPllcfgr) {
      return pllcfgr_;
    }
    if (offset == c::kCfgr) {
      return cfgr_;
    }
    if (const auto k = enable_index(offset)) {
      return enables_[*k];
    }
    throw std::out_of_range("RCC model: unmodelled register");
  }
  void write(std::uint32_t offset, std::uint32_t v) {
    namespace c = hal::odrive_v3::rcc_clock;
    if (offset == c::kCr) {
      cr_ = (cr_ & (c::kCrHseReady | c::kCrPllReady)) | (v & ~(c::kCrHseReady | c::kCrPllReady));
      return;
    }
    if (offset == c::kPllcfgr) {
      if ((cr_ & c::kCrPllOn) == 0U) {
        pllcfgr_ = v;
      }
      return;
    }
    if (const auto k = enable_index(offset)) {
      enables_[*k] = v;
      return;
    }
    if (offset != c::kCfgr) {
      throw std::out_of_range("RCC model: unmodelled register");
    }
    const bool to_pll = (v & 3U) == 2U && (cr_ & c::kCrPllReady) != 0U;
    cfgr_ = (v & ~c::kCfgrSwsMask) | (to_pll ? c::kCfgrSwsPll : 0U);
    check();
  }

  // The flash interface's ACR (its LATENCY read by check()).
  std::uint32_t acr = 0;

  [[nodiscard]] double sysclk() const {
    return (cfgr_ & hal::odrive_v3::rcc_clock::kCfgrSwsMask) ==
                   hal::odrive_v3::rcc_clock::kCfgrSwsPll
               ? pll_out()
               : 16e6;
  }
  [[nodiscard]] double ahb() const { return sysclk() / ahb_divider(); }
  [[nodiscard]] double apb1() const { return ahb() / apb_divider(10); }
  [[nodiscard]] double apb2() const { return ahb() / apb_divider(13); }
  [[nodiscard]] double usb() const { return vco() / ((pllcfgr_ >> 24U) & 0xFU); }

  bool crystal = true;
  std::string violation;  // empty: none

  // Whether `bit` of the enable register at `offset` (AHB1ENR, APB1ENR, APB2ENR) is set.
  [[nodiscard]] bool clocked(std::uint32_t offset, std::uint32_t bit) const {
    return (enables_.at(*enable_index(offset)) & (1U << bit)) != 0U;
  }

 private:
  static std::optional<std::size_t> enable_index(std::uint32_t offset) {
    namespace c = hal::odrive_v3::rcc_clock;
    if (offset == c::kAhb1Enr) {
      return 0;
    }
    if (offset == c::kApb1Enr) {
      return 1;
    }
    if (offset == c::kApb2Enr) {
      return 2;
    }
    return std::nullopt;
  }

  [[nodiscard]] double vco() const {
    const double m = pllcfgr_ & 0x3FU, n = (pllcfgr_ >> 6U) & 0x1FFU;
    const double in = ((pllcfgr_ >> 22U) & 1U) != 0U ? 8e6 : 16e6;
    return m > 0 ? in / m * n : 0.0;
  }
  [[nodiscard]] double pll_out() const { return vco() / (2.0 * (((pllcfgr_ >> 16U) & 3U) + 1)); }
  [[nodiscard]] bool pll_valid() const {
    const double m = pllcfgr_ & 0x3FU;
    const double in = (((pllcfgr_ >> 22U) & 1U) != 0U ? 8e6 : 16e6) / (m > 0 ? m : 1);
    return m >= 2 && in >= 1e6 && in <= 2e6 && vco() >= 100e6 && vco() <= 432e6;
  }
  [[nodiscard]] double ahb_divider() const {
    const std::uint32_t h = (cfgr_ >> 4U) & 0xFU;
    constexpr std::array<double, 8> kDiv{2, 4, 8, 16, 64, 128, 256, 512};
    return h < 8 ? 1.0 : kDiv[h - 8];
  }
  [[nodiscard]] double apb_divider(std::uint32_t shift) const {
    const std::uint32_t p = (cfgr_ >> shift) & 7U;
    return p < 4 ? 1.0 : static_cast<double>(2U << (p - 4U));
  }
  // RM0090 table 10 at 2.7..3.6 V: 30 MHz a wait state.
  void check() {
    const double hclk = ahb();
    const std::uint32_t needed = static_cast<std::uint32_t>((hclk - 1.0) / 30e6);
    if ((acr & 7U) < needed) {
      violation = "SYSCLK " + std::to_string(hclk / 1e6) + " MHz with too few wait states";
    } else if (apb1() > 42e6 || apb2() > 84e6) {
      violation = "an APB bus above its maximum";
    }
  }

  std::uint32_t cr_ = 0x00000083U, pllcfgr_ = 0x24003010U, cfgr_ = 0;
  std::array<std::uint32_t, 3> enables_{0x00100000U, 0, 0};  // AHB1ENR: CCMDATARAMEN at reset
  int hse_reads_ = 0, pll_reads_ = 0;
};

using RccRegisters = ModelRegisters<RccModel>;
struct FlashAcr {
  RccModel* model;
  std::uint32_t read(std::uint32_t) const { return model->acr; }
  void write(std::uint32_t, std::uint32_t v) const { model->acr = v; }
};

}  // namespace slimo::testing
