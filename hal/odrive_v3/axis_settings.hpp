// Axis M0's settings in the drive image, fixed when the image is built (the CMake cache
// variables of hal/odrive_v3/CMakeLists.txt, each checked there and again here): the current
// loop's sampling rate and the bridge's dead time, the DRV8301's shunt amplifier gain, the
// board's shunt, the per-unit current base, the digital loop's hysteresis half-width and its
// bridge drive (forced, or a fixed-frequency PWM's duty); and
// the second configuration's DAC full scale (external_loop.hpp).
// From them the ADC code's per-unit current: 3.3 V over 4096 codes, over R_shunt G, over I_base;
// zero current at mid-scale (the amplifier's reference is V_REF / 2, DRV8301 datasheet 7.3.6).
// A code above mid-scale is current flowing down through a low side into ground.
#pragma once

#include <cstdint>

#include "firmware/digital_current_loop.hpp"
#include "hal/odrive_v3/drv8301.hpp"

#ifndef SLIMO_ODRIVE_CURRENT_RATE_HZ
#define SLIMO_ODRIVE_CURRENT_RATE_HZ 40000.0
#endif
#ifndef SLIMO_ODRIVE_DEAD_TIME_S
#define SLIMO_ODRIVE_DEAD_TIME_S 500e-9
#endif
#ifndef SLIMO_ODRIVE_SHUNT_GAIN
#define SLIMO_ODRIVE_SHUNT_GAIN 40
#endif
#ifndef SLIMO_ODRIVE_SHUNT_OHM
#define SLIMO_ODRIVE_SHUNT_OHM 0.0005
#endif
#ifndef SLIMO_ODRIVE_CURRENT_BASE_A
#define SLIMO_ODRIVE_CURRENT_BASE_A 10.0
#endif
#ifndef SLIMO_ODRIVE_DELTA_SH
#define SLIMO_ODRIVE_DELTA_SH 0.1
#endif
#ifndef SLIMO_ODRIVE_PWM_DUTY
#define SLIMO_ODRIVE_PWM_DUTY 0.0
#endif
#ifndef SLIMO_ODRIVE_DAC_FULL_SCALE
#define SLIMO_ODRIVE_DAC_FULL_SCALE 1.25
#endif

namespace slimo::hal::odrive_v3 {

struct AxisSettings {
  float current_rate_hz = 0.0F;  // the fast interrupt's rate: one sample a TIM1 update
  float dead_time_s = 0.0F;
  // 0: the law forces the bridge at its samples (fast_current_loop.hpp); in (0, 1): the
  // law selects the duty (1 +- pwm_duty) / 2 of a fixed-frequency PWM (pwm_current_loop.hpp).
  float pwm_duty = 0.0F;
  Drv8301Settings gate_driver{};
  firmware::CurrentSensing sensing{};  // k_i: the parameter set's, set when it arrives
};

constexpr ShuntGain shunt_gain(int gain) {
  return gain == 10   ? ShuntGain::G10
         : gain == 20 ? ShuntGain::G20
         : gain == 40 ? ShuntGain::G40
                      : ShuntGain::G80;
}

inline constexpr double kAdcVolts = 3.3;
inline constexpr std::int32_t kAdcCodes = 4096;

constexpr AxisSettings axis_settings() {
  AxisSettings s;
  s.current_rate_hz = static_cast<float>(SLIMO_ODRIVE_CURRENT_RATE_HZ);
  s.dead_time_s = static_cast<float>(SLIMO_ODRIVE_DEAD_TIME_S);
  s.pwm_duty = static_cast<float>(SLIMO_ODRIVE_PWM_DUTY);
  s.gate_driver.gain = shunt_gain(SLIMO_ODRIVE_SHUNT_GAIN);
  const double amps_per_code =
      kAdcVolts / kAdcCodes / (SLIMO_ODRIVE_SHUNT_OHM * SLIMO_ODRIVE_SHUNT_GAIN);
  s.sensing.amps_per_code = static_cast<float>(amps_per_code / SLIMO_ODRIVE_CURRENT_BASE_A);
  s.sensing.offset = kAdcCodes / 2;
  s.sensing.delta_sh = static_cast<float>(SLIMO_ODRIVE_DELTA_SH);
  return s;
}

inline constexpr AxisSettings kAxis = axis_settings();
// The external-loop image's w_1 at the DAC's upper rail (external_loop.hpp).
inline constexpr float kDacFullScale = static_cast<float>(SLIMO_ODRIVE_DAC_FULL_SCALE);

// The digital loop needs FS well above the bench's 18 kHz (docs/digital_current_loop/) and
// TIM1's 16-bit period (168 MHz / FS ticks) and the ISR's 300 instructions within a period.
static_assert(SLIMO_ODRIVE_CURRENT_RATE_HZ >= 5000.0 && SLIMO_ODRIVE_CURRENT_RATE_HZ <= 100000.0,
              "SLIMO_ODRIVE_CURRENT_RATE_HZ must be within 5 kHz .. 100 kHz");
static_assert(SLIMO_ODRIVE_DEAD_TIME_S >= 50e-9 && SLIMO_ODRIVE_DEAD_TIME_S <= 5e-6,
              "SLIMO_ODRIVE_DEAD_TIME_S must be within 50 ns .. 5 us");
static_assert(SLIMO_ODRIVE_SHUNT_GAIN == 10 || SLIMO_ODRIVE_SHUNT_GAIN == 20 ||
                  SLIMO_ODRIVE_SHUNT_GAIN == 40 || SLIMO_ODRIVE_SHUNT_GAIN == 80,
              "SLIMO_ODRIVE_SHUNT_GAIN must be the DRV8301's 10, 20, 40 or 80 V/V");
static_assert(SLIMO_ODRIVE_SHUNT_OHM > 0.0 && SLIMO_ODRIVE_SHUNT_OHM < 1.0,
              "SLIMO_ODRIVE_SHUNT_OHM must be within 0 .. 1 ohm");
static_assert(SLIMO_ODRIVE_CURRENT_BASE_A > 0.0 && SLIMO_ODRIVE_CURRENT_BASE_A <= 200.0,
              "SLIMO_ODRIVE_CURRENT_BASE_A must be within 0 .. 200 A");
static_assert(SLIMO_ODRIVE_DELTA_SH > 0.0 && SLIMO_ODRIVE_DELTA_SH < 1.0,
              "SLIMO_ODRIVE_DELTA_SH must be within 0 .. 1 (per-unit)");
static_assert(SLIMO_ODRIVE_PWM_DUTY >= 0.0 && SLIMO_ODRIVE_PWM_DUTY < 1.0,
              "SLIMO_ODRIVE_PWM_DUTY must be within 0 .. 1 (0: the bridge forced by the law)");
// The PWM's shorter pulse, (1 - d) / 2 of a carrier period of 2 / FS, must outlast the dead
// time at its two edges, or that state never reaches the motor.
static_assert(SLIMO_ODRIVE_PWM_DUTY == 0.0 ||
                  (1.0 - SLIMO_ODRIVE_PWM_DUTY) / SLIMO_ODRIVE_CURRENT_RATE_HZ >
                      SLIMO_ODRIVE_DEAD_TIME_S,
              "SLIMO_ODRIVE_PWM_DUTY must leave a shorter pulse, (1 - d) / FS, longer than "
              "the dead time: lower the duty, the rate or the dead time");
static_assert(SLIMO_ODRIVE_DAC_FULL_SCALE > 0.0 && SLIMO_ODRIVE_DAC_FULL_SCALE <= 16.0,
              "SLIMO_ODRIVE_DAC_FULL_SCALE must be within 0 .. 16 (per-unit)");

}  // namespace slimo::hal::odrive_v3
