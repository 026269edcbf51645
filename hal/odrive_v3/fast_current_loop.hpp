// The fast current interrupt of the ODrive v3 port: the fully digital sliding mode
// (firmware/digital_current_loop.hpp) at the PWM's rate. The DC motor is connected between
// phases B and C of one inverter, the two phases with a shunt in their low side (phase A has
// none; its transistors are held off). ADC1's injected sequence, started by TIM1 at the centre
// of each PWM period (the shunts' quiet instant), converts both shunts (JDR1: phase B, JDR2:
// phase C) and ends in this handler, which reads the shunt of the low side that conducts at
// that level: at u_max (phase B high, phase C low) the motor current flows down through C's
// shunt, read as it is; at u_min (B low, C high) it flows up through B's, read mirrored about
// the shunts' offsets (measured at the bring-up: set_offsets). A code above a shunt's offset is
// current flowing down through its low side into ground. The handler applies the sampled law of 5.6
// to the T_E step's latest w_1 and, when the level changes, forces TIM1's channels 2 (phase B,
// CCMR1.OC2M) and 3 (phase C, CCMR2.OC3M); the complementary outputs and their dead time are TIM1's
// (BDTR). Its cost is what issue 18 bounds: measured in QEMU (fast_loop_probe.cpp), at most 300
// instructions.
//
// A template over the two register blocks (hal/cortex_m/register_block.hpp).
#pragma once

#include <cstdint>

#include "firmware/digital_current_loop.hpp"
#include "hal/cortex_m/register_block.hpp"
#include "hal/drive_hal.hpp"
#include "hal/odrive_v3/injected_adc.hpp"

namespace slimo::hal::odrive_v3 {

namespace pwm {
inline constexpr std::uintptr_t kTim1 = 0x40010000;
inline constexpr std::uint32_t kCcmr1 = 0x18;        // OC2M in bits 14..12 (RM0090 17.4.7)
inline constexpr std::uint32_t kCcmr2 = 0x1C;        // OC3M in bits 6..4 (17.4.8)
inline constexpr std::uint32_t kForceInactive = 4U;  // OCxM = 100
inline constexpr std::uint32_t kForceActive = 5U;    // OCxM = 101
// u_max: phase B (channel 2) high, phase C (channel 3) low; u_min the opposite.
inline constexpr std::uint32_t kPhaseBHigh = kForceActive << 12U;
inline constexpr std::uint32_t kPhaseBLow = kForceInactive << 12U;
inline constexpr std::uint32_t kPhaseCHigh = kForceActive << 4U;
inline constexpr std::uint32_t kPhaseCLow = kForceInactive << 4U;
}  // namespace pwm

// What both variants of the fast interrupt share (this one, which forces the bridge, and the
// fixed-frequency PWM of pwm_current_loop.hpp): the T_E step's w_1, the sensing with its k_i
// and the shunts' zeros, the level last decided, and the law on the shunt that conducts at it.
template <cortex_m::RegisterBlock Adc>
class SampledCurrentLaw {
 public:
  SampledCurrentLaw(Adc adc, const firmware::CurrentSensing& sensing)
      : adc_(adc), sensing_(sensing) {}

  // The T_E step's current reference (a float store is one instruction: the interrupt reads
  // the last one whole).
  void set_reference(float w1) { w1_ = w1; }

  // The parameter set's k_i (5.6), set while the bridge is off.
  void set_gain(float k_i) { sensing_.k_i = k_i; }

  // The shunts' zero-current codes (axis_bring_up.hpp measures them with the bridge off):
  // phase C's read as it is, phase B's mirrored onto C's scale, offset_c + (offset_b - code).
  void set_offsets(std::int32_t offset_b, std::int32_t offset_c) {
    sensing_.offset = offset_c;
    mirror_ = offset_b + offset_c;
  }

  [[nodiscard]] firmware::BridgeLevel level() const { return level_; }

  // hal::CurrentSense, for the step at its lower priority: the mean of the currents this
  // interrupt sampled since the last take. The interrupt adds into one of two banks; the take
  // points it at the other (one store), then reads the bank it left: an interrupt between the
  // take's load of bank_ and its store adds to the bank read, and none after the store
  // touches it (the interrupt preempts the step, never the reverse).
  hal::CurrentMean take_mean() {
    const std::uint32_t left = bank_;
    bank_ = left ^ 1U;
    volatile Bank& b = banks_[left];
    const std::int32_t sum = b.sum;
    const std::uint32_t count = b.count;
    b.sum = 0;
    b.count = 0;
    if (count == 0) {
      return {};
    }
    return {static_cast<float>(sum) / static_cast<float>(count) * sensing_.amps_per_code,
            static_cast<std::uint16_t>(count)};
  }

 protected:
  // The sampled law (5.6) on the current of the low side that conducts at level_.
  [[nodiscard]] firmware::BridgeLevel decide() {
    const bool at_max = level_ == firmware::BridgeLevel::Max;
    const auto raw =
        static_cast<std::int32_t>(adc_.read(at_max ? adc::kJdr2 : adc::kJdr1) & 0xFFFFU);
    const std::int32_t code = at_max ? raw : mirror_ - raw;
    accumulate(code);
    return firmware::digital_current_decision(sensing_, w1_, code, level_);
  }
  void acknowledge() { adc_.write(adc::kSr, ~adc::kSrJeoc); }

  Adc adc_;
  firmware::CurrentSensing sensing_;
  std::int32_t mirror_ = 2 * sensing_.offset;
  volatile float w1_ = 0.0F;
  firmware::BridgeLevel level_ = firmware::BridgeLevel::Min;

 private:
  // At most this many samples a bank (a step that stopped taking them): 65535 readings of
  // 12-bit codes about the offset stay within the int32 sum.
  static constexpr std::uint32_t kMostSamples = 65535;
  struct Bank {
    std::int32_t sum = 0;  // of (code - offset)
    std::uint32_t count = 0;
  };

  void accumulate(std::int32_t code) {
    volatile Bank& b = banks_[bank_];
    if (b.count < kMostSamples) {
      b.sum = b.sum + (code - sensing_.offset);
      b.count = b.count + 1U;
    }
  }

  volatile Bank banks_[2] = {};
  volatile std::uint32_t bank_ = 0;  // the bank the interrupt adds into
};

template <cortex_m::RegisterBlock Adc, cortex_m::RegisterBlock Pwm>
class FastCurrentLoop : public SampledCurrentLaw<Adc> {
 public:
  FastCurrentLoop(Adc adc, Pwm tim1, const firmware::CurrentSensing& sensing)
      : SampledCurrentLaw<Adc>(adc, sensing), tim1_(tim1) {}

  // The end of the injected conversion.
  void on_conversion() {
    const firmware::BridgeLevel next = this->decide();
    if (next != this->level_) {
      force(next);
      this->level_ = next;
    }
    this->acknowledge();
  }

 private:
  // TIM1's two channels at `level`.
  void force(firmware::BridgeLevel level) {
    const bool max = level == firmware::BridgeLevel::Max;
    tim1_.write(pwm::kCcmr1, max ? pwm::kPhaseBHigh : pwm::kPhaseBLow);
    tim1_.write(pwm::kCcmr2, max ? pwm::kPhaseCLow : pwm::kPhaseCHigh);
  }

  Pwm tim1_;
};

}  // namespace slimo::hal::odrive_v3
