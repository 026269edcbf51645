// A register-level model of the STM32F405's independent watchdog (RM0090 chapter 19): the
// keys (0xCCCC starts it, and nothing stops it; 0x5555 opens PR and RLR to writes, any other
// key closes them; 0xAAAA reloads the counter from RLR), the prescaler 4 x 2^PR, the 12-bit
// down counter at the LSI (32 kHz here), PVU and RVU set for a few reads after a write, and
// the reset when the counter reaches zero. Not modelled: the hardware watchdog option bit,
// the LSI's spread (17 to 47 kHz).
#pragma once

#include <cstdint>
#include <stdexcept>

#include "hal/odrive_v3/independent_watchdog.hpp"
#include "tests/hal/model_registers.hpp"

namespace slimo::testing {

class IwdgModel {
 public:
  std::uint32_t read(std::uint32_t offset) {
    namespace w = hal::odrive_v3::iwdg;
    switch (offset) {
      case w::kPr:
        return pr_;
      case w::kRlr:
        return rlr_;
      case w::kSr:
        if (updating_reads_ > 0) {
          --updating_reads_;
          return w::kSrUpdating;
        }
        return 0;
      default:
        throw std::out_of_range("IWDG model: read of an unmodelled register");
    }
  }
  void write(std::uint32_t offset, std::uint32_t v) {
    namespace w = hal::odrive_v3::iwdg;
    switch (offset) {
      case w::kKr:
        open_ = v == w::kKeyUnlock;
        if (v == w::kKeyStart) {
          running_ = true;
          counter_ = rlr_;  // the reset value, 0xFFF, until reloaded
        } else if (v == w::kKeyReload) {
          counter_ = rlr_;
        }
        return;
      case w::kPr:
      case w::kRlr:
        if (open_) {
          (offset == w::kPr ? pr_ : rlr_) = v & (offset == w::kPr ? 7U : 0xFFFU);
          updating_reads_ = 3;
        }
        return;
      default:
        throw std::out_of_range("IWDG model: write of an unmodelled register");
    }
  }

  // Time passes on the LSI: the counter counts down; at zero the board resets.
  void elapse(double seconds) {
    if (!running_ || reset) {
      return;
    }
    const std::uint32_t divider = 4U << (pr_ > 6U ? 6U : pr_);
    ticks_ += seconds * 32'000.0 / divider;
    while (ticks_ >= 1.0 && !reset) {
      ticks_ -= 1.0;
      if (counter_ == 0) {
        reset = true;
      } else {
        --counter_;
      }
    }
  }

  bool reset = false;
  [[nodiscard]] bool running() const { return running_; }
  [[nodiscard]] std::uint32_t prescaler() const { return pr_; }
  [[nodiscard]] std::uint32_t reload() const { return rlr_; }

 private:
  bool running_ = false, open_ = false;
  std::uint32_t pr_ = 0, rlr_ = 0xFFF, counter_ = 0xFFF;
  int updating_reads_ = 0;
  double ticks_ = 0.0;
};

using IwdgRegisters = ModelRegisters<IwdgModel>;

}  // namespace slimo::testing
