// The ODrive v3 port's independent watchdog (hal/odrive_v3/independent_watchdog.hpp) against
// the register-level model of the IWDG (iwdg_model.hpp): the prescaler and reload a timeout
// takes, a main loop reloading it every T_E never reset, one that stops resets the board
// within the timeout.
#include <gtest/gtest.h>

#include "hal/odrive_v3/independent_watchdog.hpp"
#include "tests/hal/iwdg_model.hpp"

namespace slimo {
namespace {

using Watchdog = hal::odrive_v3::IndependentWatchdog<testing::IwdgRegisters>;

TEST(IndependentWatchdog, ATimeoutTakesTheSmallestPrescalerThatReachesIt) {
  testing::IwdgModel m;
  Watchdog w{testing::IwdgRegisters{&m}};
  ASSERT_TRUE(w.start(0.010F));  // 10 ms: 4 T_E
  EXPECT_TRUE(m.running());
  EXPECT_EQ(m.prescaler(), 0U);                   // 8 kHz
  EXPECT_EQ(m.reload(), 79U);                     // 80 ticks of 125 us
  EXPECT_EQ(Watchdog::prescaler_for(1.0F), 1U);   // 1 s: 4000 ticks of 8 / 32 kHz
  EXPECT_EQ(Watchdog::prescaler_for(32.0F), 6U);  // 256 x 4000
  EXPECT_EQ(Watchdog::prescaler_for(40.0F), 7U);  // beyond 32.8 s: none
  testing::IwdgModel other;
  Watchdog never{testing::IwdgRegisters{&other}};
  EXPECT_FALSE(never.start(40.0F));
  EXPECT_FALSE(never.start(0.0F));
  EXPECT_FALSE(other.running());
}

TEST(IndependentWatchdog, AMainLoopThatReloadsEveryStepIsNeverReset) {
  testing::IwdgModel m;
  Watchdog w{testing::IwdgRegisters{&m}};
  ASSERT_TRUE(w.start(0.010F));
  for (int step = 0; step < 4000; ++step) {  // 10 s of T_E = 2.5 ms
    m.elapse(0.0025);
    w.reload_now();
  }
  EXPECT_FALSE(m.reset);
}

TEST(IndependentWatchdog, AMainLoopThatStopsResetsTheBoardWithinTheTimeout) {
  testing::IwdgModel m;
  Watchdog w{testing::IwdgRegisters{&m}};
  ASSERT_TRUE(w.start(0.010F));
  m.elapse(0.0099);
  EXPECT_FALSE(m.reset);
  m.elapse(0.0003);
  EXPECT_TRUE(m.reset);
}

}  // namespace
}  // namespace slimo
