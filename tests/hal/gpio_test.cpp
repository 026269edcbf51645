// The GPIO driver and axis M0's pin table (hal/odrive_v3/gpio.hpp) against the register-level
// model of a port (gpio_model.hpp): every pin in its mode and alternate function (AFRH for pins
// 8..15), the gate drivers off and the chip selects high from their first instant as outputs,
// nFAULT pulled up and read.
#include <gtest/gtest.h>

#include "hal/odrive_v3/gpio.hpp"
#include "tests/hal/gpio_model.hpp"

namespace slimo {
namespace {

namespace board = hal::odrive_v3;
using Port = board::GpioPort<testing::GpioRegisters>;

template <std::size_t N>
void configure(testing::GpioModel& model, const std::array<board::PinSetting, N>& pins) {
  Port port{testing::GpioRegisters{&model}};
  for (const auto& p : pins) {
    port.configure(p);
  }
}

TEST(Gpio, TheBridgesPinsAreTim1sAndTheEncodersTheTimers) {
  testing::GpioModel a, b, c;
  configure(a, board::m0_pins::kPortA);
  configure(b, board::m0_pins::kPortB);
  configure(c, board::m0_pins::kPortC);
  for (const std::uint32_t pin : {9U, 10U}) {  // phases B and C high
    EXPECT_EQ(a.mode(pin), board::PinMode::Alternate) << pin;
    EXPECT_EQ(a.alternate(pin), 1U) << pin;  // AFRH: pins 8..15
  }
  for (const std::uint32_t pin : {14U, 15U}) {  // and low
    EXPECT_EQ(b.mode(pin), board::PinMode::Alternate) << pin;
    EXPECT_EQ(b.alternate(pin), 1U) << pin;
  }
  for (const std::uint32_t pin : {4U, 5U, 6U, 7U}) {
    EXPECT_EQ(b.alternate(pin), 2U) << pin;  // AFRL
  }
  for (const std::uint32_t pin : {8U, 9U}) {
    EXPECT_EQ(b.alternate(pin), 9U) << pin;  // CAN1
  }
  for (const std::uint32_t pin : {10U, 11U, 12U}) {
    EXPECT_EQ(c.alternate(pin), 6U) << pin;  // SPI3
  }
}

TEST(Gpio, PhaseAWhichTheMotorDoesNotUseIsHeldOffFromTheFirstInstant) {
  testing::GpioModel a, b;
  configure(a, board::m0_pins::kPortA);
  configure(b, board::m0_pins::kPortB);
  EXPECT_EQ(a.mode(8), board::PinMode::Output);
  EXPECT_EQ(a.levels(8), std::vector<bool>{false});
  EXPECT_EQ(b.mode(13), board::PinMode::Output);
  EXPECT_EQ(b.levels(13), std::vector<bool>{false});
}

TEST(Gpio, TheGatesAreOffAndTheChipsDeselectedFromTheFirstInstant) {
  testing::GpioModel b, c;
  configure(b, board::m0_pins::kPortB);
  configure(c, board::m0_pins::kPortC);
  EXPECT_EQ(b.mode(12), board::PinMode::Output);
  EXPECT_EQ(b.levels(12), std::vector<bool>{false});  // EN_GATE never high
  EXPECT_EQ(c.levels(13), std::vector<bool>{true});   // nSCS never low
  EXPECT_EQ(c.levels(14), std::vector<bool>{true});
  EXPECT_EQ(c.mode(0), board::PinMode::Analog);
  EXPECT_EQ(c.mode(1), board::PinMode::Analog);
}

TEST(Gpio, NFaultIsPulledUpAndRead) {
  testing::GpioModel d;
  configure(d, board::m0_pins::kPortD);
  EXPECT_EQ(d.mode(2), board::PinMode::Input);
  EXPECT_EQ(d.pull(2), 1U);
  Port port{testing::GpioRegisters{&d}};
  d.inputs = 1U << 2U;
  EXPECT_TRUE(port.read(2));  // no fault
  d.inputs = 0;
  EXPECT_FALSE(port.read(2));  // the DRV8301 pulls it low on a trip
}

}  // namespace
}  // namespace slimo
