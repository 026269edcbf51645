// The ODrive v3 port's DRV8301 driver (hal/odrive_v3/drv8301.hpp) against a model of the
// chip's SPI interface (drv8301_model.hpp): the settings written and verified, a chip that does
// not answer refused, what tripped read from the status, and the latched faults cleared.
#include <gtest/gtest.h>

#include "hal/odrive_v3/drv8301.hpp"
#include "hal/odrive_v3/spi.hpp"
#include "tests/hal/drv8301_model.hpp"
#include "tests/hal/spi_model.hpp"

namespace slimo {
namespace {

using hal::odrive_v3::Drv8301;
using hal::odrive_v3::Drv8301Settings;
using hal::odrive_v3::ShuntGain;
namespace d = hal::odrive_v3::drv8301;

TEST(Drv8301, TheSettingsAreWrittenAndReadBack) {
  testing::Drv8301Model chip;
  Drv8301 drv{testing::Drv8301Spi{&chip}};
  Drv8301Settings s;
  s.gain = ShuntGain::G40;
  s.oc_adj = 15;
  ASSERT_TRUE(drv.configure(s));
  EXPECT_EQ(chip.control(d::kControl1), (1U << 4U) | (15U << 6U));  // latch-off OCP, six PWM
  EXPECT_EQ(chip.control(d::kControl2), 2U << 2U);                  // 40 V/V
  const auto st = drv.status();
  EXPECT_TRUE(st.answered);
  EXPECT_FALSE(st.fault);
  EXPECT_EQ(st.device_id, 1U);
}

TEST(Drv8301, AChipThatDoesNotAnswerIsRefused) {
  testing::Drv8301Model chip;
  chip.powered = false;
  Drv8301 drv{testing::Drv8301Spi{&chip}};
  EXPECT_FALSE(drv.configure({}));
  EXPECT_FALSE(drv.status().answered);
}

TEST(Drv8301, WhatTrippedIsReadAndTheLatchCleared) {
  testing::Drv8301Model chip;
  Drv8301 drv{testing::Drv8301Spi{&chip}};
  const Drv8301Settings s;
  ASSERT_TRUE(drv.configure(s));
  chip.trip(1U << 5U | 1U << 2U);  // phase A's high side and phase B's low side over current
  auto st = drv.status();
  EXPECT_TRUE(st.fault);
  EXPECT_EQ(st.over_currents, (1U << 5U) | (1U << 2U));
  drv.reset_faults(s);
  st = drv.status();
  EXPECT_FALSE(st.fault);
  EXPECT_EQ(st.over_currents, 0U);
  EXPECT_EQ(chip.control(d::kControl1), s.control1());  // GATE_RESET does not stay set
  chip.trip(d::kStatus1PvddUnder);
  EXPECT_TRUE(drv.status().pvdd_under);
}

// The driver over the SPI master over the SPI's model: the board's path to the chip, end to end.
TEST(Drv8301, TheBoardsSpiCarriesTheFramesInMode1WithTheChipSelected) {
  testing::Drv8301Model chip;
  testing::SpiModel bus([&chip](std::uint16_t frame) { return chip.transfer(frame); });
  hal::odrive_v3::SpiMaster spi{testing::SpiRegisters{&bus}, testing::ModelChipSelect{&bus}};
  spi.start();
  EXPECT_FALSE(bus.selected);
  Drv8301 drv{spi};
  ASSERT_TRUE(drv.configure({}));
  EXPECT_EQ(chip.control(d::kControl2), 2U << 2U);
  EXPECT_FALSE(bus.selected);  // released after every frame
  EXPECT_EQ(bus.frames, 6);    // two writes, two reads of two frames each
}

}  // namespace
}  // namespace slimo
