// The STM32F405's independent watchdog (IWDG, RM0090 chapter 19): clocked by the 32 kHz LSI,
// independent of the main clock, it resets the board unless the main loop reloads it in time;
// once started nothing stops it. The drive reloads it after each T_E step: a main loop that
// hangs (a step that never ends, an interrupt storm) resets the board within the timeout, and
// the bridge is off from reset on.
//
// A template over the register access (hal/cortex_m/register_block.hpp): MemoryMapped at
// 0x4000_3000 on the board, the model of tests/hal/ on the host.
#pragma once

#include <cmath>
#include <cstdint>

#include "hal/cortex_m/register_block.hpp"

namespace slimo::hal::odrive_v3 {

namespace iwdg {
inline constexpr std::uintptr_t kIwdg = 0x40003000;
inline constexpr std::uint32_t kKr = 0x00;
inline constexpr std::uint32_t kPr = 0x04;
inline constexpr std::uint32_t kRlr = 0x08;
inline constexpr std::uint32_t kSr = 0x0C;
inline constexpr std::uint32_t kKeyReload = 0xAAAA;
inline constexpr std::uint32_t kKeyUnlock = 0x5555;  // PR and RLR writable
inline constexpr std::uint32_t kKeyStart = 0xCCCC;
inline constexpr std::uint32_t kSrUpdating = 3U;  // PVU, RVU: a write still on its way
inline constexpr float kLsiHz = 32'000.0F;        // RM0090 19.3.1 (17 to 47 kHz over parts)
inline constexpr std::uint32_t kMaxReload = 0x0FFF;
}  // namespace iwdg

template <cortex_m::RegisterBlock R>
class IndependentWatchdog {
 public:
  static constexpr std::uint32_t kMaxPolls = 100'000;  // the update of PR and RLR, bounded

  explicit IndependentWatchdog(R regs) : r_(regs) {}

  // The smallest prescaler (4 x 2^PR, PR = 0..6) whose 12-bit reload reaches `timeout_s`
  // at the nominal LSI, or none (0): beyond 32.8 s.
  static constexpr std::uint32_t prescaler_for(float timeout_s) {
    for (std::uint32_t pr = 0; pr <= 6; ++pr) {
      const float ticks = timeout_s * iwdg::kLsiHz / static_cast<float>(4U << pr);
      if (ticks <= static_cast<float>(iwdg::kMaxReload + 1U)) {
        return pr;
      }
    }
    return 7;
  }

  // Starts the watchdog with the given timeout (nominal LSI); false for a timeout it cannot
  // have (not above 0, or beyond 32.8 s) or when the update is not taken.
  bool start(float timeout_s) {
    const std::uint32_t pr = prescaler_for(timeout_s);
    if (!(timeout_s > 0.0F) || pr > 6) {
      return false;
    }
    const float ticks = timeout_s * iwdg::kLsiHz / static_cast<float>(4U << pr);
    const auto reload = static_cast<std::uint32_t>(std::lround(ticks));
    r_.write(iwdg::kKr, iwdg::kKeyStart);
    r_.write(iwdg::kKr, iwdg::kKeyUnlock);
    r_.write(iwdg::kPr, pr);
    r_.write(iwdg::kRlr, (reload > 0U ? reload : 1U) - 1U);
    for (std::uint32_t k = 0; k < kMaxPolls; ++k) {
      if ((r_.read(iwdg::kSr) & iwdg::kSrUpdating) == 0U) {
        reload_now();
        return true;
      }
    }
    return false;
  }

  // The main loop's proof of life.
  void reload_now() { r_.write(iwdg::kKr, iwdg::kKeyReload); }

 private:
  R r_;
};

}  // namespace slimo::hal::odrive_v3
