// TIM1, the advanced-control timer (RM0090 chapter 17), as the H-bridge of a DC motor between
// phases B and C of one ODrive inverter: channels 2 and 3 drive the two half-bridges through
// the DRV8301's six inputs, each with its complementary output and a dead time between the
// high and the low side; the fast current interrupt forces the channels (fast_current_loop.hpp)
// and the timer itself only paces the current's sampling: counting up and down (centre-aligned
// mode 1), it issues an update at each end (TRGO, MMS = 010) that starts ADC1's injected
// conversion, so the current is sampled every ARR ticks of the 168 MHz timer clock. The
// bridge is enabled by the main output enable (BDTR.MOE); off, every output rests low (OSSI,
// OISx = 0): all four transistors off. The fixed-frequency variant (start_fixed_frequency,
// pwm_current_loop.hpp) runs the channels as a bipolar PWM instead: channel 2 in PWM mode 1
// and channel 3 in PWM mode 2 on the same compare value, so that phase B is high and C low
// (u_max) while the counter is below CCR — a pulse of CCR / ARR of each period centred on the
// counter's bottom — and the opposite around its top; CCR preloaded, loaded at each update. Phase
// A's channel 1 stays disabled and its pins are GPIO outputs held low (gpio.hpp): its two
// transistors never conduct.
//
// A template over the register access (hal/cortex_m/register_block.hpp).
#pragma once

#include <cmath>
#include <cstdint>

#include "hal/cortex_m/register_block.hpp"
#include "hal/odrive_v3/fast_current_loop.hpp"

namespace slimo::hal::odrive_v3 {

namespace tim1 {
inline constexpr std::uint32_t kCr1 = 0x00;
inline constexpr std::uint32_t kCr2 = 0x04;
inline constexpr std::uint32_t kEgr = 0x14;
inline constexpr std::uint32_t kCcer = 0x20;
inline constexpr std::uint32_t kArr = 0x2C;
inline constexpr std::uint32_t kCcr2 = 0x38;
inline constexpr std::uint32_t kCcr3 = 0x3C;
inline constexpr std::uint32_t kCr1Down = 1U << 4U;  // DIR, read only in centre-aligned mode
// Channel 2 in PWM mode 1 (OC2M = 110) and channel 3 in PWM mode 2 (OC3M = 111), preloaded.
inline constexpr std::uint32_t kCcmr1PhaseBPwm = (6U << 12U) | (1U << 11U);
inline constexpr std::uint32_t kCcmr2PhaseCPwm = (7U << 4U) | (1U << 3U);
inline constexpr std::uint32_t kBdtr = 0x44;
inline constexpr std::uint32_t kCr1Enable = 1U << 0U;
inline constexpr std::uint32_t kCr1CentreAligned1 = 1U << 5U;  // CMS = 01
inline constexpr std::uint32_t kCr2UpdateTrgo = 2U << 4U;      // MMS = 010
inline constexpr std::uint32_t kCcerBridge =
    (1U << 4U) | (1U << 6U) | (1U << 8U) | (1U << 10U);  // CC2E/NE, CC3E/NE
inline constexpr std::uint32_t kBdtrOssi = 1U << 10U;
inline constexpr std::uint32_t kBdtrOssr = 1U << 11U;
inline constexpr std::uint32_t kBdtrMoe = 1U << 15U;
inline constexpr float kClockHz = 168e6F;  // APB2's 84 MHz, doubled for its timers
}  // namespace tim1

template <cortex_m::RegisterBlock R>
class BridgePwm {
 public:
  explicit BridgePwm(R regs) : r_(regs) {}

  // The dead time's DTG code (RM0090 17.4.18): up to 127 quanta of 1/168 MHz directly, then
  // the coarser ranges; the nearest at or above `seconds`, capped at the largest.
  static constexpr std::uint32_t dead_time_code(float seconds) {
    // Whole quanta, rounded up (a thousandth of a quantum of float noise is none).
    const float exact = seconds * tim1::kClockHz;
    auto q = static_cast<std::uint32_t>(exact);
    q += static_cast<float>(q) + 1e-3F < exact ? 1U : 0U;
    const auto up = [q](std::uint32_t step) { return (q + step - 1U) / step; };
    if (q <= 127U) {
      return q;
    }
    if (q <= 2U * (64U + 63U)) {
      return 0x80U | (up(2) - 64U);  // 2 x (64 + DTG[5:0])
    }
    if (q <= 8U * (32U + 31U)) {
      return 0xC0U | (up(8) - 32U);  // 8 x (32 + DTG[4:0])
    }
    return 0xE0U | (up(16) > 63U ? 31U : up(16) - 32U);  // 16 x (32 + DTG[4:0])
  }

  // The timer set for sampling at `sample_hz` with `dead_time_s` between a half-bridge's two
  // sides; the bridge off, its channels at u_min (forced) until the fast loop decides.
  void start(float sample_hz, float dead_time_s) {
    r_.write(tim1::kCr1, 0);
    r_.write(tim1::kBdtr, tim1::kBdtrOssi | tim1::kBdtrOssr | dead_time_code(dead_time_s));
    r_.write(tim1::kArr, period_ticks(sample_hz));
    r_.write(pwm::kCcmr1, pwm::kPhaseBLow);  // u_min
    r_.write(pwm::kCcmr2, pwm::kPhaseCHigh);
    r_.write(tim1::kCcer, tim1::kCcerBridge);
    r_.write(tim1::kCr2, tim1::kCr2UpdateTrgo);
    r_.write(tim1::kEgr, 1U);  // UG: ARR and the dead time loaded now
    r_.write(tim1::kCr1, tim1::kCr1CentreAligned1 | tim1::kCr1Enable);
  }

  // The same timer for a bipolar PWM at half `sample_hz` (its updates, at both ends of a
  // period, still start the current's sampling), the compare value `compare` of ARR = 168 MHz /
  // sample_hz ticks; the bridge off.
  void start_fixed_frequency(float sample_hz, float dead_time_s, std::uint32_t compare) {
    r_.write(tim1::kCr1, 0);
    r_.write(tim1::kBdtr, tim1::kBdtrOssi | tim1::kBdtrOssr | dead_time_code(dead_time_s));
    r_.write(tim1::kArr, period_ticks(sample_hz));
    r_.write(pwm::kCcmr1, tim1::kCcmr1PhaseBPwm);
    r_.write(pwm::kCcmr2, tim1::kCcmr2PhaseCPwm);
    r_.write(tim1::kCcr2, compare);
    r_.write(tim1::kCcr3, compare);
    r_.write(tim1::kCcer, tim1::kCcerBridge);
    r_.write(tim1::kCr2, tim1::kCr2UpdateTrgo);
    r_.write(tim1::kEgr, 1U);  // UG: ARR, the compare values and the dead time loaded now
    r_.write(tim1::kCr1, tim1::kCr1CentreAligned1 | tim1::kCr1Enable);
  }
  static std::uint32_t period_ticks(float sample_hz) {
    return static_cast<std::uint32_t>(std::lround(tim1::kClockHz / sample_hz));
  }

  // hal::BridgeEnable: the main output enable.
  void set_enabled(bool on) {
    const std::uint32_t bdtr = r_.read(tim1::kBdtr);
    r_.write(tim1::kBdtr, on ? bdtr | tim1::kBdtrMoe : bdtr & ~tim1::kBdtrMoe);
  }
  [[nodiscard]] bool enabled() { return (r_.read(tim1::kBdtr) & tim1::kBdtrMoe) != 0U; }

 private:
  R r_;
};

}  // namespace slimo::hal::odrive_v3
