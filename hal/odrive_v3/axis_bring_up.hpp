// Axis M0's bring-up in the drive image, in the order the hardware needs: the 168 MHz clock
// (a board on the HSI must not drive its bridge: its timing is not T_E's), the peripherals'
// clocks, every pin (phase A's gates, EN_GATE low and the chip selects high from their first
// instant), TIM1 with the bridge off (MOE = 0: all gate inputs low), the two shunts' injected
// conversions, the encoders, then EN_GATE high and the DRV8301 configured over SPI — its
// registers only hold while EN_GATE is high, and it answers some milliseconds after it rises,
// so the configuration is retried a bounded number of times — and its status read. Any
// failure takes EN_GATE low again and is returned: the drive HAL then reports a power-stage
// trip at every step (fault inputs), so the bridge is never enabled.
//
// A template over the parts (each a driver of this folder, on MemoryMapped registers on the
// board, on the register-level models of tests/hal/ on the host).
#pragma once

#include <cstdint>

#include "hal/odrive_v3/axis_settings.hpp"
#include "hal/odrive_v3/clock_tree.hpp"
#include "hal/odrive_v3/gpio.hpp"

namespace slimo::hal::odrive_v3 {

enum class BringUp : std::uint8_t {
  Ready,
  NoCrystal,
  NoPllLock,
  NoClockSwitch,
  GateDriverSilent,  // the DRV8301 never held its settings (not powered: no DC bus?)
  GateDriverFault,   // it answered with a fault (under-voltage, over-temperature, ...)
};

inline constexpr std::uint32_t kEnGatePin = 12;  // port B
// The DRV8301's start after EN_GATE (datasheet: ~10 ms) in configuration attempts, each six
// SPI frames (two writes, two reads of two frames) of about 4 us: 5 000 is some 120 ms.
inline constexpr std::uint32_t kGateDriverAttempts = 5000;

template <class Parts>
BringUp bring_up_axis(Parts& p, const AxisSettings& s = kAxis) {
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
  for (const PinSetting& pin : m0_pins::kPortA) {
    p.port_a.configure(pin);
  }
  for (const PinSetting& pin : m0_pins::kPortB) {
    p.port_b.configure(pin);
  }
  for (const PinSetting& pin : m0_pins::kPortC) {
    p.port_c.configure(pin);
  }
  for (const PinSetting& pin : m0_pins::kPortD) {
    p.port_d.configure(pin);
  }
  p.pwm.start(s.current_rate_hz, s.dead_time_s);
  p.adc.start(m0_pins::kShuntB, m0_pins::kShuntC);
  p.motor.start();
  p.load.start();
  p.spi.start();
  p.port_b.set(kEnGatePin, true);
  bool configured = false;
  for (std::uint32_t k = 0; k < kGateDriverAttempts && !configured; ++k) {
    configured = p.drv.configure(s.gate_driver);
  }
  const BringUp result = !configured            ? BringUp::GateDriverSilent
                         : p.drv.status().fault ? BringUp::GateDriverFault
                                                : BringUp::Ready;
  if (result != BringUp::Ready) {
    p.port_b.set(kEnGatePin, false);
  }
  return result;
}

}  // namespace slimo::hal::odrive_v3
