// ADC1's injected conversion as the current's sampling (hal/odrive_v3/injected_adc.hpp), against
// the register-level model of the ADC (adc_model.hpp): the channel converted at each TIM1
// update (its JSQ4, not JSQ1), 12 bits, the end of conversion interrupting, the conversion
// within the digital loop's 2 us delay, and the fast interrupt reading the sample it made.
#include <gtest/gtest.h>

#include "hal/odrive_v3/fast_current_loop.hpp"
#include "hal/odrive_v3/injected_adc.hpp"
#include "tests/hal/adc_model.hpp"

namespace slimo {
namespace {

using Adc = hal::odrive_v3::InjectedAdc<testing::AdcRegisters, testing::AdcCommonRegisters>;

TEST(InjectedAdc, ConvertsItsChannelAtEachTim1UpdateAndInterrupts) {
  testing::AdcModel adc;
  Adc sense{testing::AdcRegisters{&adc}, testing::AdcCommonRegisters{&adc}};
  EXPECT_LT(adc.tim1_trgo(), 0.0);  // not started: no conversion
  sense.start(11);
  adc.volts[11] = 1.65;  // the amplifier's mid-scale: zero current
  adc.volts[10] = 0.3;   // another channel
  const double duration = adc.tim1_trgo();
  EXPECT_TRUE(adc.interrupt);
  EXPECT_EQ(adc.read(hal::odrive_v3::adc::kJdr1), 2048U);  // 1.65 V of 3.3 on 12 bits
  EXPECT_NE(adc.read(hal::odrive_v3::adc::kSr) & hal::odrive_v3::adc::kSrJeoc, 0U);
  EXPECT_NEAR(duration, Adc::conversion_seconds(hal::odrive_v3::injected::kSample15Cycles), 1e-12);
  EXPECT_LT(duration, 2e-6);  // inside `slimo sil --adc-delay`'s default
}

TEST(InjectedAdc, TheFastInterruptReadsTheSampleAndAcknowledgesIt) {
  testing::AdcModel adc;
  Adc sense{testing::AdcRegisters{&adc}, testing::AdcCommonRegisters{&adc}};
  sense.start(3);
  struct Tim1 {
    std::uint32_t ccmr1 = 0;
    std::uint32_t read(std::uint32_t) const { return ccmr1; }
    void write(std::uint32_t, std::uint32_t v) { ccmr1 = v; }
  };
  Tim1 tim1;
  struct Tim1Ref {
    Tim1* t;
    std::uint32_t read(std::uint32_t o) const { return t->read(o); }
    void write(std::uint32_t o, std::uint32_t v) const { t->write(o, v); }
  };
  // 3.3 V / 4095 a code, 0.002 per-unit a code: 1.0 V over mid-scale is +2.48 per-unit.
  hal::odrive_v3::FastCurrentLoop loop{
      testing::AdcRegisters{&adc}, Tim1Ref{&tim1}, {0.002F, 2048, 1.0F, 0.1F}};
  loop.set_reference(0.5F);
  adc.volts[3] = 1.65 + 1.0;
  ASSERT_GT(adc.tim1_trgo(), 0.0);
  loop.on_conversion();
  EXPECT_EQ(loop.level(), firmware::BridgeLevel::Min);  // s = 0.5 - 2.48 < -0.1
  EXPECT_EQ(adc.read(hal::odrive_v3::adc::kSr) & hal::odrive_v3::adc::kSrJeoc, 0U);
}

}  // namespace
}  // namespace slimo
