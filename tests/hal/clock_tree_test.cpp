// The ODrive v3's clock tree (hal/odrive_v3/clock_tree.hpp) against the register-level model of
// the RCC (rcc_model.hpp): 168 MHz from the crystal with the buses the port counts with, the
// flash's wait states set before the switch, and a missing crystal reported, not waited for.
#include <gtest/gtest.h>

#include "hal/odrive_v3/clock_tree.hpp"
#include "hal/odrive_v3/clocks.hpp"
#include "tests/hal/rcc_model.hpp"

namespace slimo {
namespace {

using Clocks = hal::odrive_v3::ClockTree<testing::RccRegisters, testing::FlashAcr>;

TEST(ClockTree, TheCrystalThroughThePllGivesTheBoardsClocks) {
  testing::RccModel rcc;
  Clocks clocks{testing::RccRegisters{&rcc}, testing::FlashAcr{&rcc}};
  ASSERT_EQ(clocks.start(), hal::odrive_v3::ClockStart::Pll168MHz);
  EXPECT_EQ(rcc.violation, "");
  EXPECT_DOUBLE_EQ(rcc.sysclk(), 168e6);
  EXPECT_DOUBLE_EQ(rcc.apb1(), 42e6);
  EXPECT_DOUBLE_EQ(rcc.apb2(), hal::odrive_v3::kApb2ClockHz);
  EXPECT_DOUBLE_EQ(2.0 * rcc.apb1(), hal::odrive_v3::kTimerClockHz);  // the APB1 timers
  EXPECT_DOUBLE_EQ(rcc.ahb() / 8.0, hal::odrive_v3::kSysTickHz);      // SysTick's reference
  EXPECT_DOUBLE_EQ(rcc.usb(), 48e6);
}

TEST(ClockTree, AMissingCrystalIsReportedAndTheBoardStaysOnTheHsi) {
  testing::RccModel rcc;
  rcc.crystal = false;
  Clocks clocks{testing::RccRegisters{&rcc}, testing::FlashAcr{&rcc}};
  EXPECT_EQ(clocks.start(), hal::odrive_v3::ClockStart::NoCrystal);
  EXPECT_DOUBLE_EQ(rcc.sysclk(), 16e6);
}

}  // namespace
}  // namespace slimo
