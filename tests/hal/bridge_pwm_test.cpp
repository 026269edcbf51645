// TIM1 as the H-bridge (hal/odrive_v3/bridge_pwm.hpp) and the fast current interrupt forcing
// it (fast_current_loop.hpp), against the register-level model of TIM1 (tim1_model.hpp): the
// sampling rate and the dead time set, the bridge off until enabled, the complementary outputs
// of each level on phases B and C with the dead time before each turn-on, phase A never on,
// and never both sides of a half-bridge on; and the fixed-frequency variant's bipolar PWM: the
// duty of its compare value, the dead time at each of its edges, the counter's direction
// telling its bottom from its top, the compare value taken at the updates only.
#include <map>

#include <gtest/gtest.h>

#include "hal/odrive_v3/bridge_pwm.hpp"
#include "hal/odrive_v3/fast_current_loop.hpp"
#include "hal/odrive_v3/pwm_current_loop.hpp"
#include "tests/hal/tim1_model.hpp"

namespace slimo {
namespace {

using hal::odrive_v3::BridgePwm;
using Bridge = BridgePwm<testing::Tim1Registers>;

void expect_no_shoot_through(const testing::Gates& g) {
  EXPECT_FALSE(g.high[0] || g.low[0]) << "phase A, which the motor does not use, is on";
  EXPECT_FALSE(g.high[1] && g.low[1]) << "phase B's two sides on at once";
  EXPECT_FALSE(g.high[2] && g.low[2]) << "phase C's two sides on at once";
}

TEST(BridgePwm, SamplesAtTheRateAskedWithTheDeadTimeAsked) {
  testing::Tim1Model tim1;
  Bridge bridge{testing::Tim1Registers{&tim1}};
  bridge.start(40e3F, 500e-9F);
  EXPECT_TRUE(tim1.triggers_adc());
  EXPECT_NEAR(168e6 / tim1.update_interval_ticks(), 40e3, 1.0);  // two updates a period
  EXPECT_GE(tim1.dead_time(), 500e-9);
  EXPECT_LT(tim1.dead_time(), 500e-9 + 1.0 / 168e6);
  EXPECT_EQ(Bridge::dead_time_code(1e-6F), 0x80U | 20U);  // 2 x (64 + 20) quanta
  EXPECT_EQ(Bridge::dead_time_code(3e-6F), 0xC0U | 31U);  // 8 x 63
  EXPECT_EQ(Bridge::dead_time_code(5e-6F), 0xE0U | 21U);  // 16 x 53 >= 840
}

TEST(BridgePwm, TheBridgeIsOffUntilEnabledThenAtUMin) {
  testing::Tim1Model tim1;
  Bridge bridge{testing::Tim1Registers{&tim1}};
  bridge.start(40e3F, 500e-9F);
  tim1.elapse(1e-6);
  EXPECT_FALSE(tim1.gates().any());  // all six transistors off
  EXPECT_FALSE(bridge.enabled());
  bridge.set_enabled(true);
  EXPECT_TRUE(bridge.enabled());
  const testing::Gates on = tim1.gates();  // u_min: phase B low, phase C high
  EXPECT_TRUE(on.low[1] && on.high[2]);
  EXPECT_FALSE(on.high[1] || on.low[2]);
  expect_no_shoot_through(on);
  bridge.set_enabled(false);
  EXPECT_FALSE(tim1.gates().any());
}

struct AdcRegisters {
  std::map<std::uint32_t, std::uint32_t>* regs;
  std::uint32_t read(std::uint32_t offset) const { return (*regs)[offset]; }
  void write(std::uint32_t offset, std::uint32_t v) const { (*regs)[offset] = v; }
};

TEST(BridgePwm, TheFastLoopsSwitchingWaitsTheDeadTimeAndNeverShootsThrough) {
  testing::Tim1Model tim1;
  Bridge bridge{testing::Tim1Registers{&tim1}};
  bridge.start(40e3F, 500e-9F);
  bridge.set_enabled(true);
  tim1.elapse(1e-6);
  std::map<std::uint32_t, std::uint32_t> adc;
  hal::odrive_v3::FastCurrentLoop loop{
      AdcRegisters{&adc}, testing::Tim1Registers{&tim1}, {0.002F, 2048, 1.0F, 0.1F}};
  for (int k = 0; k < 6; ++k) {
    loop.set_reference(k % 2 == 0 ? 0.5F : -0.5F);  // every sample switches the bridge
    adc[hal::odrive_v3::adc::kJdr1] = 2048;
    adc[hal::odrive_v3::adc::kJdr2] = 2048;
    loop.on_conversion();
    const testing::Gates during = tim1.gates();  // within the dead time: nothing turns on
    expect_no_shoot_through(during);
    EXPECT_FALSE(during.any()) << k;
    tim1.elapse(tim1.dead_time() + 1e-9);
    const testing::Gates after = tim1.gates();
    expect_no_shoot_through(after);
    if (k % 2 == 0) {  // u_max: phase B high, phase C low
      EXPECT_TRUE(after.high[1] && after.low[2]) << k;
    } else {
      EXPECT_TRUE(after.low[1] && after.high[2]) << k;
    }
    tim1.elapse(25e-6);
  }
}

// Ticks of one carrier period (2 ARR at 40 kHz updates: 8 400) with each state of the bridge.
struct PeriodStates {
  int u_max = 0, u_min = 0, off = 0;
};
PeriodStates one_period(testing::Tim1Model& tim1) {
  PeriodStates p;
  for (int k = 0; k < 8400; ++k) {
    tim1.elapse(1.0 / 168e6);
    const testing::Gates g = tim1.gates();
    expect_no_shoot_through(g);
    if (g.high[1] && g.low[2]) {
      ++p.u_max;
    } else if (g.low[1] && g.high[2]) {
      ++p.u_min;
    } else {
      ++p.off;  // a dead time: both sides of a phase off
    }
  }
  return p;
}

TEST(BridgePwm, TheFixedFrequencyBridgeIsABipolarPwmOfItsCompareValue) {
  testing::Tim1Model tim1;
  Bridge bridge{testing::Tim1Registers{&tim1}};
  const auto compare = hal::odrive_v3::PwmCompare::of(Bridge::period_ticks(40e3F), 0.5F);
  EXPECT_EQ(compare.at_max, 3150U);  // 75 % of ARR = 4200
  EXPECT_EQ(compare.at_min, 1050U);
  bridge.start_fixed_frequency(40e3F, 500e-9F, compare.at_max);
  EXPECT_TRUE(tim1.triggers_adc());
  tim1.elapse(1e-6);
  EXPECT_FALSE(tim1.gates().any());  // off until enabled
  bridge.set_enabled(true);
  (void)one_period(tim1);  // past the first edges' dead times
  const long updates = tim1.updates();
  const PeriodStates p = one_period(tim1);
  EXPECT_EQ(tim1.updates() - updates, 2);  // the bottom and the top: two samples a period
  // 75 % at u_max less a dead time (84 ticks of 500 ns) at each edge.
  EXPECT_NEAR(p.u_max, 6300 - 84, 2);
  EXPECT_NEAR(p.u_min, 2100 - 84, 2);
  EXPECT_NEAR(p.off, 2 * 84, 2);
}

TEST(BridgePwm, TheCountersDirectionTellsTheBottomFromTheTopAndANewDutyWaitsForAnUpdate) {
  testing::Tim1Model tim1;
  Bridge bridge{testing::Tim1Registers{&tim1}};
  const auto compare = hal::odrive_v3::PwmCompare::of(Bridge::period_ticks(40e3F), 0.96F);
  bridge.start_fixed_frequency(40e3F, 500e-9F, compare.at_min);
  const auto cr1 = [&] { return tim1.read(hal::odrive_v3::tim1::kCr1); };
  tim1.elapse(10e-6);  // counting up from the bottom
  EXPECT_EQ(cr1() & hal::odrive_v3::tim1::kCr1Down, 0U);
  tim1.elapse(15e-6);  // past the top (4 200 ticks, 25 us): counting down
  EXPECT_NE(cr1() & hal::odrive_v3::tim1::kCr1Down, 0U);
  // A compare value written now is preloaded: the channels keep the old until the bottom.
  tim1.write(hal::odrive_v3::tim1::kCcr2, compare.at_max);
  tim1.write(hal::odrive_v3::tim1::kCcr3, compare.at_max);
  EXPECT_EQ(tim1.compare(1), compare.at_min);
  const long updates = tim1.updates();
  while (tim1.updates() == updates) {
    tim1.elapse(1.0 / 168e6);
  }
  EXPECT_EQ(tim1.compare(1), compare.at_max);
  EXPECT_EQ(tim1.compare(2), compare.at_max);
}

}  // namespace
}  // namespace slimo
