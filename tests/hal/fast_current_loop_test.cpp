// The fast current interrupt's logic (hal/odrive_v3/fast_current_loop.hpp) on recording
// register blocks: the sampled law of 5.6 on the conducting low side's shunt (phase C's at
// u_max, phase B's mirrored at u_min), TIM1's channels 2 and 3 forced only when the level
// changes (u_max: phase B high, C low), the end of conversion acknowledged at every call. (Its
// cost is measured in QEMU: tests/target.)
#include <map>
#include <vector>

#include <gtest/gtest.h>

#include "hal/odrive_v3/fast_current_loop.hpp"
#include "hal/odrive_v3/pwm_current_loop.hpp"

namespace slimo {
namespace {

namespace board = hal::odrive_v3;

struct Recorder {
  std::map<std::uint32_t, std::uint32_t> regs;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> writes;
};

struct RecordingBlock {
  Recorder* r;
  std::uint32_t read(std::uint32_t offset) const { return r->regs[offset]; }
  void write(std::uint32_t offset, std::uint32_t v) const {
    r->regs[offset] = v;
    r->writes.emplace_back(offset, v);
  }
};

struct Bench {
  Recorder adc, tim1;
  // 12-bit codes around 2048, 0.002 per-unit a code, k_i = 1, Delta_sh = 0.1.
  board::FastCurrentLoop<RecordingBlock, RecordingBlock> loop{
      RecordingBlock{&adc}, RecordingBlock{&tim1}, {0.002F, 2048, 1.0F, 0.1F}};
  // The motor current's code: on the shunt that conducts, the other reading nonsense.
  firmware::BridgeLevel sample(std::uint32_t code) {
    const bool at_max = loop.level() == firmware::BridgeLevel::Max;
    adc.regs[at_max ? board::adc::kJdr2 : board::adc::kJdr1] = at_max ? code : 4096 - code;
    adc.regs[at_max ? board::adc::kJdr1 : board::adc::kJdr2] = 4095;
    loop.on_conversion();
    return loop.level();
  }
};

TEST(FastCurrentLoop, SwitchesTheBridgeByTheSampledLawAndHoldsItInTheBand) {
  Bench b;
  b.loop.set_reference(0.5F);
  EXPECT_EQ(b.sample(2048), firmware::BridgeLevel::Max);  // i = 0: s = 0.5 >= 0.1
  EXPECT_EQ(b.tim1.regs[board::pwm::kCcmr1], board::pwm::kPhaseBHigh);
  EXPECT_EQ(b.tim1.regs[board::pwm::kCcmr2], board::pwm::kPhaseCLow);
  EXPECT_EQ(b.sample(2048 + 230), firmware::BridgeLevel::Max);  // i = 0.46: s = 0.04, held
  EXPECT_EQ(b.sample(2048 + 310), firmware::BridgeLevel::Min);  // i = 0.62: s = -0.12
  EXPECT_EQ(b.tim1.regs[board::pwm::kCcmr1], board::pwm::kPhaseBLow);
  EXPECT_EQ(b.tim1.regs[board::pwm::kCcmr2], board::pwm::kPhaseCHigh);
  EXPECT_EQ(b.sample(2048 + 230), firmware::BridgeLevel::Min);  // back in the band: held
  EXPECT_EQ(b.sample(2048 + 140), firmware::BridgeLevel::Max);  // i = 0.28: s = 0.22
}

TEST(FastCurrentLoop, ForcesTim1OnlyWhenTheLevelChangesAndAcknowledgesEveryConversion) {
  Bench b;
  b.loop.set_reference(0.5F);
  for (int k = 0; k < 5; ++k) {
    b.sample(2048);
  }
  EXPECT_EQ(b.tim1.writes.size(), 2U);  // the two channels, once
  EXPECT_EQ(b.adc.writes.size(), 5U);
  for (const auto& [offset, value] : b.adc.writes) {
    EXPECT_EQ(offset, board::adc::kSr);
    EXPECT_EQ(value & board::adc::kSrJeoc, 0U);  // rc_w0: JEOC cleared, the rest left
  }
  // Channel 2 (OC2M, CCMR1 bits 14..12) forced active and channel 3 (OC3M, CCMR2 bits 6..4)
  // inactive for u_max; the opposite for u_min.
  EXPECT_EQ(board::pwm::kPhaseBHigh, 5U << 12U);
  EXPECT_EQ(board::pwm::kPhaseCLow, 4U << 4U);
  EXPECT_EQ(board::pwm::kPhaseBLow, 4U << 12U);
  EXPECT_EQ(board::pwm::kPhaseCHigh, 5U << 4U);
}

// Each shunt read about its own measured zero: phase B's amplifier at 2010, C's at 2085.
TEST(FastCurrentLoop, EachShuntIsReadAboutItsOwnMeasuredZero) {
  Bench b;
  b.loop.set_offsets(2010, 2085);
  b.loop.set_reference(0.5F);
  b.adc.regs[board::adc::kJdr1] = 2010;  // u_min: phase B's shunt at its zero, i = 0
  b.loop.on_conversion();
  ASSERT_EQ(b.loop.level(), firmware::BridgeLevel::Max);  // s = 0.5
  b.adc.regs[board::adc::kJdr2] = 2085 + 230;             // i = 0.46 on C's: s = 0.04, held
  b.loop.on_conversion();
  EXPECT_EQ(b.loop.level(), firmware::BridgeLevel::Max);
  b.adc.regs[board::adc::kJdr2] = 2085 + 310;  // i = 0.62: s = -0.12
  b.loop.on_conversion();
  ASSERT_EQ(b.loop.level(), firmware::BridgeLevel::Min);
  // At u_min the current flows up through B's shunt: 2010 - 230 is i = +0.46, held.
  b.adc.regs[board::adc::kJdr1] = 2010 - 230;
  b.loop.on_conversion();
  EXPECT_EQ(b.loop.level(), firmware::BridgeLevel::Min);
  b.adc.regs[board::adc::kJdr1] = 2010 - 140;  // i = 0.28: s = 0.22
  b.loop.on_conversion();
  EXPECT_EQ(b.loop.level(), firmware::BridgeLevel::Max);
}

// hal::CurrentSense: the step takes the mean of the currents the interrupt sampled since the
// last take, on the conducting shunt about its zero (0.002 per-unit a code); each take starts
// a new mean, and one without samples says none. The bank the interrupt adds into flips at
// the take: samples after it go to the next mean.
TEST(FastCurrentLoop, TheStepTakesTheMeanOfTheSampledCurrent) {
  Bench b;
  b.loop.set_reference(0.5F);
  static_assert(hal::CurrentSense<decltype(b.loop)>);
  EXPECT_EQ(b.loop.take_mean().samples, 0);
  for (const std::uint32_t code : {2048U + 100U, 2048U + 200U, 2048U + 240U}) {  // at u_max
    (void)b.sample(code);
  }
  const hal::CurrentMean first = b.loop.take_mean();
  EXPECT_EQ(first.samples, 3);
  EXPECT_NEAR(first.mean, 0.002F * 540.0F / 3.0F, 1e-6F);
  EXPECT_EQ(b.sample(2048 + 310), firmware::BridgeLevel::Min);  // i = 0.62, then at u_min
  EXPECT_EQ(b.sample(2048 + 230), firmware::BridgeLevel::Min);  // i = 0.46, read on B's shunt
  const hal::CurrentMean second = b.loop.take_mean();
  EXPECT_EQ(second.samples, 2);
  EXPECT_NEAR(second.mean, 0.002F * 540.0F / 2.0F, 1e-6F);
  EXPECT_EQ(b.loop.take_mean().samples, 0);
}

// The fixed-frequency variant: the law taken once a period, at the middle of the longer pulse
// (TIM1's bottom while at u_max, its top while at u_min, told by DIR), a new level's compare
// value written to both channels' preload; every conversion acknowledged.
struct PwmBench {
  Recorder adc, tim1;
  board::PwmCompare compare{4116, 84};
  board::PwmCurrentLoop<RecordingBlock, RecordingBlock> loop{
      RecordingBlock{&adc}, RecordingBlock{&tim1}, {0.002F, 2048, 1.0F, 0.1F}, compare};
  firmware::BridgeLevel update(bool top, std::uint32_t jdr1, std::uint32_t jdr2) {
    tim1.regs[board::tim1::kCr1] = top ? board::tim1::kCr1Down : 0U;
    adc.regs[board::adc::kJdr1] = jdr1;
    adc.regs[board::adc::kJdr2] = jdr2;
    loop.on_conversion();
    return loop.level();
  }
};

TEST(PwmCurrentLoop, DecidesOnlyAtTheMiddleOfTheLongerPulse) {
  PwmBench b;
  b.loop.set_reference(0.5F);
  // At u_min (the start): the bottom is the short u_max pulse's middle, not sampled.
  EXPECT_EQ(b.update(false, 2048, 2048), firmware::BridgeLevel::Min);
  EXPECT_TRUE(b.tim1.writes.empty());
  // The top: phase B's shunt, mirrored, reads i = 0: s = 0.5, u_max's duty preloaded.
  EXPECT_EQ(b.update(true, 2048, 4095), firmware::BridgeLevel::Max);
  EXPECT_EQ(b.tim1.regs[board::tim1::kCcr2], 4116U);
  EXPECT_EQ(b.tim1.regs[board::tim1::kCcr3], 4116U);
  // At u_max the top is skipped, even with a reading that would switch.
  EXPECT_EQ(b.update(true, 0, 0), firmware::BridgeLevel::Max);
  // The bottom: phase C's shunt, i = 0.62: s = -0.12, u_min's duty.
  EXPECT_EQ(b.update(false, 4095, 2048 + 310), firmware::BridgeLevel::Min);
  EXPECT_EQ(b.tim1.regs[board::tim1::kCcr2], 84U);
  EXPECT_EQ(b.tim1.writes.size(), 4U);  // two channels, twice
  EXPECT_EQ(b.adc.writes.size(), 4U);   // every conversion acknowledged
}

}  // namespace
}  // namespace slimo
