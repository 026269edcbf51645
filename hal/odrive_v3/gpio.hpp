// The STM32F405's GPIO ports (RM0090 chapter 8) and the ODrive v3 axis M0's pins: each pin's
// mode (input, output, alternate function, analog: MODER), its alternate function (AFRL for
// pins 0..7, AFRH for 8..15), pull-up or -down (PUPDR), output speed (OSPEEDR), set and reset
// atomically through BSRR, read through IDR.
//
// The pins (ODrive's v3.5+ board header, read as facts): TIM1's CH1..CH2 high sides PA8/PA9
// and their CH1N..CH2N low sides PB13/PB14 (AF1; phase C, PA10/PB15, the same), the M0
// encoder on PB4/PB5 (TIM3, AF2) with its index on PC9, the M1 encoder on PB6/PB7 (TIM4, AF2),
// the current shunt amplifiers' outputs on PC0/PC1 (analog: ADC channels 10, 11), the
// DRV8301s' chip selects PC13 (M0) and PC14 (M1), EN_GATE on PB12, nFAULT on PD2.
//
// A template over each port's registers (hal/cortex_m/register_block.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "hal/cortex_m/register_block.hpp"

namespace slimo::hal::odrive_v3 {

namespace gpio {
inline constexpr std::uintptr_t kPortA = 0x40020000;
inline constexpr std::uintptr_t kPortB = 0x40020400;
inline constexpr std::uintptr_t kPortC = 0x40020800;
inline constexpr std::uintptr_t kPortD = 0x40020C00;
inline constexpr std::uint32_t kModer = 0x00;
inline constexpr std::uint32_t kOspeedr = 0x08;
inline constexpr std::uint32_t kPupdr = 0x0C;
inline constexpr std::uint32_t kIdr = 0x10;
inline constexpr std::uint32_t kBsrr = 0x18;
inline constexpr std::uint32_t kAfrl = 0x20;
inline constexpr std::uint32_t kAfrh = 0x24;
}  // namespace gpio

enum class PinMode : std::uint32_t { Input = 0, Output = 1, Alternate = 2, Analog = 3 };
enum class Pull : std::uint32_t { None = 0, Up = 1, Down = 2 };

struct PinSetting {
  std::uint32_t pin = 0;  // 0..15
  PinMode mode = PinMode::Input;
  std::uint32_t alternate = 0;  // AF0..AF15, with PinMode::Alternate
  Pull pull = Pull::None;
  bool fast = false;  // OSPEEDR very high (the gate signals)
  bool high = false;  // an output's level before it is driven
};

template <cortex_m::RegisterBlock R>
class GpioPort {
 public:
  explicit GpioPort(R regs) : r_(regs) {}

  // An output's level is set before its mode: it never glitches through the other level.
  void configure(const PinSetting& s) {
    const std::uint32_t two = 2U * s.pin;
    if (s.mode == PinMode::Output) {
      set(s.pin, s.high);
    }
    field(gpio::kPupdr, two, 3U, static_cast<std::uint32_t>(s.pull));
    field(gpio::kOspeedr, two, 3U, s.fast ? 3U : 0U);
    if (s.mode == PinMode::Alternate) {
      field(s.pin < 8 ? gpio::kAfrl : gpio::kAfrh, 4U * (s.pin % 8U), 0xFU, s.alternate);
    }
    field(gpio::kModer, two, 3U, static_cast<std::uint32_t>(s.mode));
  }
  void set(std::uint32_t pin, bool high) {
    r_.write(gpio::kBsrr, high ? 1U << pin : 1U << (pin + 16U));
  }
  [[nodiscard]] bool read(std::uint32_t pin) { return (r_.read(gpio::kIdr) & (1U << pin)) != 0U; }

 private:
  void field(std::uint32_t offset, std::uint32_t shift, std::uint32_t mask, std::uint32_t v) {
    r_.write(offset, (r_.read(offset) & ~(mask << shift)) | ((v & mask) << shift));
  }
  R r_;
};

// Axis M0's pins, port by port, for a DC motor between phases B and C (fast_current_loop.hpp);
// phase A's two gate inputs held low, EN_GATE low (the gate drivers off) and both chip selects
// high (deselected) from the first instant they are outputs.
namespace m0_pins {
inline constexpr std::array<PinSetting, 3> kPortA{{
    {8, PinMode::Output, 0, Pull::None, false, false},     // phase A high: held off
    {9, PinMode::Alternate, 1, Pull::None, true, false},   // TIM1_CH2: phase B high
    {10, PinMode::Alternate, 1, Pull::None, true, false},  // TIM1_CH3: phase C high
}};
inline constexpr std::array<PinSetting, 10> kPortB{{
    {4, PinMode::Alternate, 2, Pull::None, false, false},  // TIM3_CH1: encoder A
    {5, PinMode::Alternate, 2, Pull::None, false, false},  // TIM3_CH2: encoder B
    {6, PinMode::Alternate, 2, Pull::None, false, false},  // TIM4_CH1: M1 encoder A
    {7, PinMode::Alternate, 2, Pull::None, false, false},  // TIM4_CH2: M1 encoder B
    {8, PinMode::Alternate, 9, Pull::None, true, false},   // CAN1_RX (CAN_R)
    {9, PinMode::Alternate, 9, Pull::None, true, false},   // CAN1_TX (CAN_D)
    {12, PinMode::Output, 0, Pull::None, false, false},    // EN_GATE, low: gates off
    {13, PinMode::Output, 0, Pull::None, false, false},    // phase A low: held off
    {14, PinMode::Alternate, 1, Pull::None, true, false},  // TIM1_CH2N: phase B low
    {15, PinMode::Alternate, 1, Pull::None, true, false},  // TIM1_CH3N: phase C low
}};
inline constexpr std::array<PinSetting, 8> kPortC{{
    {0, PinMode::Analog, 0, Pull::None, false, false},     // phase B's shunt amplifier (IN10)
    {1, PinMode::Analog, 0, Pull::None, false, false},     // phase C's (IN11)
    {9, PinMode::Input, 0, Pull::None, false, false},      // encoder index Z (EXTI 9)
    {10, PinMode::Alternate, 6, Pull::None, true, false},  // SPI3_SCK
    {11, PinMode::Alternate, 6, Pull::None, true, false},  // SPI3_MISO
    {12, PinMode::Alternate, 6, Pull::None, true, false},  // SPI3_MOSI
    {13, PinMode::Output, 0, Pull::None, false, true},     // M0 DRV8301 nSCS, high
    {14, PinMode::Output, 0, Pull::None, false, true},     // M1 DRV8301 nSCS, high
}};
inline constexpr std::array<PinSetting, 1> kPortD{{
    {2, PinMode::Input, 0, Pull::Up, false, false},  // nFAULT (open drain), low on a trip
}};
inline constexpr std::uint32_t kShuntB = 10, kShuntC = 11;  // their ADC123 channels
}  // namespace m0_pins

// The second configuration's pins (external_loop.hpp): the board's own power stage kept off
// (EN_GATE, M0's six gate inputs held low, the DRV8301s deselected), w_1 on DAC channel 2
// (PA5: the board's AUX_TEMP net), the external amplifier's enable on GPIO1 (PA0, low: off)
// and its fault output on GPIO2 (PA1, pulled up, low on a fault), the encoders and CAN as M0's.
namespace external_loop_pins {
inline constexpr std::uint32_t kAmplifierEnable = 0, kAmplifierFault = 1;  // port A
inline constexpr std::array<PinSetting, 6> kPortA{{
    {0, PinMode::Output, 0, Pull::None, false, false},  // GPIO1: amplifier enable, low: off
    {1, PinMode::Input, 0, Pull::Up, false, false},     // GPIO2: amplifier fault, low
    {5, PinMode::Analog, 0, Pull::None, false, false},  // DAC_OUT2: w_1
    {8, PinMode::Output, 0, Pull::None, false, false},  // M0's high sides: held off
    {9, PinMode::Output, 0, Pull::None, false, false},
    {10, PinMode::Output, 0, Pull::None, false, false},
}};
inline constexpr std::array<PinSetting, 10> kPortB{{
    {4, PinMode::Alternate, 2, Pull::None, false, false},  // TIM3_CH1: encoder A
    {5, PinMode::Alternate, 2, Pull::None, false, false},  // TIM3_CH2: encoder B
    {6, PinMode::Alternate, 2, Pull::None, false, false},  // TIM4_CH1: load encoder A
    {7, PinMode::Alternate, 2, Pull::None, false, false},  // TIM4_CH2: load encoder B
    {8, PinMode::Alternate, 9, Pull::None, true, false},   // CAN1_RX
    {9, PinMode::Alternate, 9, Pull::None, true, false},   // CAN1_TX
    {12, PinMode::Output, 0, Pull::None, false, false},    // EN_GATE, low: the DRV8301s off
    {13, PinMode::Output, 0, Pull::None, false, false},    // M0's low sides: held off
    {14, PinMode::Output, 0, Pull::None, false, false},
    {15, PinMode::Output, 0, Pull::None, false, false},
}};
inline constexpr std::array<PinSetting, 3> kPortC{{
    {9, PinMode::Input, 0, Pull::None, false, false},   // encoder index Z
    {13, PinMode::Output, 0, Pull::None, false, true},  // M0 DRV8301 nSCS, high
    {14, PinMode::Output, 0, Pull::None, false, true},  // M1 DRV8301 nSCS, high
}};
}  // namespace external_loop_pins

// A configuration's pins, port by port.
struct PinTables {
  std::span<const PinSetting> a, b, c, d;
};
inline constexpr PinTables kM0Pins{m0_pins::kPortA, m0_pins::kPortB, m0_pins::kPortC,
                                   m0_pins::kPortD};
inline constexpr PinTables kExternalLoopPins{
    external_loop_pins::kPortA, external_loop_pins::kPortB, external_loop_pins::kPortC, {}};

}  // namespace slimo::hal::odrive_v3
