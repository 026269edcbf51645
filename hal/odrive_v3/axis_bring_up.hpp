// Axis M0's bring-up in the drive image, in the order the hardware needs: the 168 MHz clock
// (a board on the HSI must not drive its bridge: its timing is not T_E's), the peripherals'
// clocks, every pin (phase A's gates, EN_GATE low and the chip selects high from their first
// instant), TIM1 with the bridge off (MOE = 0: all gate inputs low), the two shunts' injected
// conversions, the encoders, then EN_GATE high and the DRV8301 configured over SPI — its
// registers only hold while EN_GATE is high, and it answers some milliseconds after it rises,
// so the configuration is retried a bounded number of times — its status read, and the shunt
// amplifiers' zero-current codes measured (the bridge off, the motor at rest: the DRV8301's
// output offset, some codes off mid-scale, would otherwise shift the hysteresis band). Any
// failure takes EN_GATE low again and is returned: the drive HAL then reports the power stage
// not ready (fault 12) when asked to enable, and the bridge is never enabled.
//
// A template over the parts (each a driver of this folder, on MemoryMapped registers on the
// board, on the register-level models of tests/hal/ on the host).
#pragma once

#include <cstdint>
#include <span>

#include "hal/odrive_v3/axis_settings.hpp"
#include "hal/odrive_v3/clock_tree.hpp"
#include "hal/odrive_v3/gpio.hpp"
#include "hal/odrive_v3/injected_adc.hpp"
#include "hal/odrive_v3/pwm_current_loop.hpp"

namespace slimo::hal::odrive_v3 {

enum class BringUp : std::uint8_t {
  Ready,
  NoCrystal,
  NoPllLock,
  NoClockSwitch,
  GateDriverSilent,         // the DRV8301 never held its settings (not powered: no DC bus?)
  GateDriverFault,          // it answered with a fault (under-voltage, over-temperature, ...)
  CurrentSensingSilent,     // ADC1 converted no shunt within its bound (TIM1 not triggering)
  CurrentOffsetOutOfRange,  // a shunt's zero reads beyond kOffsetWindow of mid-scale
};

// The bring-up's outcome, and the shunts' zero-current codes when it reached them.
struct AxisState {
  BringUp result = BringUp::NoCrystal;
  ShuntOffsets offsets{};
};

inline constexpr std::uint32_t kEnGatePin = 12;  // port B
// The DRV8301's start after EN_GATE (datasheet: ~10 ms) in configuration attempts, each six
// SPI frames (two writes, two reads of two frames) of about 4 us: 5 000 is some 120 ms.
inline constexpr std::uint32_t kGateDriverAttempts = 5000;
// The offsets: the mean of 64 sequences (1.6 ms at 40 kHz), each awaited for at most 100 000
// polls of SR (some 2 ms, longer than a period at the slowest rate, 200 us). The DRV8301's
// amplifier sits at V_REF/2 within some millivolts; 200 codes (0.16 V) off mid-scale is a
// broken amplifier, a wrong gain setting or current flowing while the gates are off.
inline constexpr std::uint32_t kOffsetSequences = 64;
inline constexpr std::uint32_t kOffsetPolls = 100000;
inline constexpr std::int32_t kOffsetWindow = 200;

// The clock (a board on the HSI must not drive anything: its timing is not T_E's), the
// peripherals' clocks and every pin of a configuration: what both configurations start with.
template <class Parts>
BringUp start_board(Parts& p, const PinTables& pins) {
  switch (p.clocks.start()) {
    case ClockStart::NoCrystal:
      return BringUp::NoCrystal;
    case ClockStart::NoPllLock:
      return BringUp::NoPllLock;
    case ClockStart::NoSwitch:
      return BringUp::NoClockSwitch;
    case ClockStart::Pll168MHz:
      break;
  }
  p.clocks.enable_drive_peripherals();
  const auto configure = [](auto& port, std::span<const PinSetting> table) {
    for (const PinSetting& pin : table) {
      port.configure(pin);
    }
  };
  configure(p.port_a, pins.a);
  configure(p.port_b, pins.b);
  configure(p.port_c, pins.c);
  configure(p.port_d, pins.d);
  return BringUp::Ready;
}

// EN_GATE high, the DRV8301 configured within its start-up, its status, the shunts' zeros.
template <class Parts>
AxisState start_power_stage(Parts& p, const AxisSettings& s) {
  p.port_b.set(kEnGatePin, true);
  bool configured = false;
  for (std::uint32_t k = 0; k < kGateDriverAttempts && !configured; ++k) {
    configured = p.drv.configure(s.gate_driver);
  }
  if (!configured) {
    return {BringUp::GateDriverSilent, {}};
  }
  if (p.drv.status().fault) {
    return {BringUp::GateDriverFault, {}};
  }
  const ShuntOffsets zero = p.adc.measure_offsets(kOffsetSequences, kOffsetPolls);
  if (!zero.measured) {
    return {BringUp::CurrentSensingSilent, zero};
  }
  const auto off_centre = [&](std::int32_t code) {
    return code < s.sensing.offset - kOffsetWindow || code > s.sensing.offset + kOffsetWindow;
  };
  if (off_centre(zero.b) || off_centre(zero.c)) {
    return {BringUp::CurrentOffsetOutOfRange, zero};
  }
  return {BringUp::Ready, zero};
}

template <class Parts>
AxisState bring_up_axis(Parts& p, const AxisSettings& s = kAxis) {
  if (const BringUp board = start_board(p, kM0Pins); board != BringUp::Ready) {
    return {board, {}};
  }
  if (s.pwm_duty > 0.0F) {  // the PWM at u_min's duty until the law decides
    p.pwm.start_fixed_frequency(s.current_rate_hz, s.dead_time_s, pwm_compare(s).at_min);
  } else {
    p.pwm.start(s.current_rate_hz, s.dead_time_s);
  }
  p.adc.start(m0_pins::kShuntB, m0_pins::kShuntC);
  p.motor.start();
  p.load.start();
  p.spi.start();
  const AxisState state = start_power_stage(p, s);
  if (state.result != BringUp::Ready) {
    p.port_b.set(kEnGatePin, false);
  }
  return state;
}

}  // namespace slimo::hal::odrive_v3
