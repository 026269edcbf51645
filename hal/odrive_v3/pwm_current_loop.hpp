// The fixed-frequency variant of the fast current interrupt: the thesis bench drive's PWM
// (1.6.3, the comparator selecting +-96 % duty), on samples. TIM1 runs a bipolar, centre-
// aligned PWM (bridge_pwm.hpp, start_fixed_frequency) whose duty at u_max is (1 + c d) / 2,
// c = +-1 the level the sampled law (5.6, firmware/digital_current_loop.hpp) last decided and
// d the duty's magnitude; the bridge switches at the carrier's fixed frequency, half the rate
// of TIM1's updates, whatever the law decides.
//
// Each update (the counter's bottom and top) starts the shunts' conversion and ends in this
// handler. The current is taken once a period, at the middle of the longer pulse — the
// bottom (TIM1's DIR 0, counting up again) while c = +1, the top (DIR 1) while c = -1 —
// where its low side has conducted longest and the sample is the pulse's mean; there the law
// decides, and a new level's compare value goes to CCR2 and CCR3's preload, taken by TIM1 at
// the next update, half a period later. The SIL runs the same law with the same timing
// (`slimo sil --current-loop digital-pwm:FS`, sil/hysteresis_current_loop.hpp).
//
// A template over the two register blocks (hal/cortex_m/register_block.hpp).
#pragma once

#include <cmath>
#include <cstdint>

#include "firmware/digital_current_loop.hpp"
#include "hal/cortex_m/register_block.hpp"
#include "hal/odrive_v3/axis_settings.hpp"
#include "hal/odrive_v3/bridge_pwm.hpp"
#include "hal/odrive_v3/fast_current_loop.hpp"

namespace slimo::hal::odrive_v3 {

// The compare values of the two duties for a period of `arr` ticks: (1 + c d) / 2 of it.
struct PwmCompare {
  std::uint32_t at_max = 0, at_min = 0;
  static PwmCompare of(std::uint32_t arr, float duty) {
    const auto ticks = [arr](float fraction) {
      return static_cast<std::uint32_t>(std::lround(fraction * static_cast<float>(arr)));
    };
    return {ticks(0.5F * (1.0F + duty)), ticks(0.5F * (1.0F - duty))};
  }
};

// The compare values a build's settings give (axis_settings.hpp): the bring-up starts TIM1 at
// u_min's, the fast interrupt switches between the two.
inline PwmCompare pwm_compare(const AxisSettings& s) {
  return PwmCompare::of(BridgePwm<cortex_m::MemoryMapped>::period_ticks(s.current_rate_hz),
                        s.pwm_duty);
}

template <cortex_m::RegisterBlock Adc, cortex_m::RegisterBlock Pwm>
class PwmCurrentLoop : public SampledCurrentLaw<Adc> {
 public:
  PwmCurrentLoop(Adc adc, Pwm tim1, const firmware::CurrentSensing& sensing, PwmCompare compare)
      : SampledCurrentLaw<Adc>(adc, sensing), tim1_(tim1), compare_(compare) {}

  // The end of the injected conversion of an update.
  void on_conversion() {
    const bool bottom = (tim1_.read(tim1::kCr1) & tim1::kCr1Down) == 0U;
    if (bottom == (this->level_ == firmware::BridgeLevel::Max)) {
      const firmware::BridgeLevel next = this->decide();
      if (next != this->level_) {
        const std::uint32_t ccr =
            next == firmware::BridgeLevel::Max ? compare_.at_max : compare_.at_min;
        tim1_.write(tim1::kCcr2, ccr);
        tim1_.write(tim1::kCcr3, ccr);
        this->level_ = next;
      }
    }
    this->acknowledge();
  }

 private:
  Pwm tim1_;
  PwmCompare compare_;
};

}  // namespace slimo::hal::odrive_v3
