// The fast current interrupt of the ODrive v3 port: the fully digital sliding mode
// (firmware/digital_current_loop.hpp) at the PWM's rate. ADC1's injected conversion, started
// by TIM1 at the centre of each PWM period (the shunts' quiet instant), ends in this handler:
// it reads the current's code (JDR1), applies the sampled law of 5.6 to the T_E step's latest
// w_1, and when the level changes forces TIM1's two channels of the H-bridge: u_max drives
// phase A high and phase B low (OC1M forced active, OC2M forced inactive), u_min the
// opposite; the complementary outputs and their dead time are TIM1's (BDTR). Its cost is
// what issue 18 bounds: measured in QEMU (fast_loop_probe.cpp), at most 300 instructions.
//
// A template over the two register blocks (hal/cortex_m/register_block.hpp).
#pragma once

#include <cstdint>

#include "firmware/digital_current_loop.hpp"
#include "hal/cortex_m/register_block.hpp"

namespace slimo::hal::odrive_v3 {

namespace adc {
inline constexpr std::uintptr_t kAdc1 = 0x40012000;
inline constexpr std::uint32_t kSr = 0x00;
inline constexpr std::uint32_t kJdr1 = 0x3C;
inline constexpr std::uint32_t kSrJeoc = 1U << 2U;  // injected conversions done (rc_w0)
}  // namespace adc

namespace pwm {
inline constexpr std::uintptr_t kTim1 = 0x40010000;
inline constexpr std::uint32_t kCcmr1 = 0x18;
inline constexpr std::uint32_t kForceInactive = 4U;  // OCxM = 100
inline constexpr std::uint32_t kForceActive = 5U;    // OCxM = 101
// OC1M in bits 6..4, OC2M in bits 14..12 (RM0090 17.4.7).
inline constexpr std::uint32_t kBridgeMax = (kForceActive << 4U) | (kForceInactive << 12U);
inline constexpr std::uint32_t kBridgeMin = (kForceInactive << 4U) | (kForceActive << 12U);
}  // namespace pwm

template <cortex_m::RegisterBlock Adc, cortex_m::RegisterBlock Pwm>
class FastCurrentLoop {
 public:
  FastCurrentLoop(Adc adc, Pwm tim1, const firmware::CurrentSensing& sensing)
      : adc_(adc), tim1_(tim1), sensing_(sensing) {}

  // The T_E step's current reference (a float store is one instruction: the interrupt reads
  // the last one whole).
  void set_reference(float w1) { w1_ = w1; }

  // The end of the injected conversion.
  void on_conversion() {
    const auto code = static_cast<std::int32_t>(adc_.read(adc::kJdr1) & 0xFFFFU);
    const firmware::BridgeLevel next =
        firmware::digital_current_decision(sensing_, w1_, code, level_);
    if (next != level_) {
      tim1_.write(pwm::kCcmr1,
                  next == firmware::BridgeLevel::Max ? pwm::kBridgeMax : pwm::kBridgeMin);
      level_ = next;
    }
    adc_.write(adc::kSr, ~adc::kSrJeoc);
  }

  [[nodiscard]] firmware::BridgeLevel level() const { return level_; }

 private:
  Adc adc_;
  Pwm tim1_;
  firmware::CurrentSensing sensing_;
  volatile float w1_ = 0.0F;
  firmware::BridgeLevel level_ = firmware::BridgeLevel::Min;
};

}  // namespace slimo::hal::odrive_v3
