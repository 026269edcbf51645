// ADC1's injected conversion as the current's sampling (hal/odrive_v3/injected_adc.hpp), against
// the register-level model of the ADC (adc_model.hpp): both shunts converted at each TIM1
// update in their order (JSQ3, JSQ4 with JL = 1; JDR1, JDR2), 12 bits, the end of the sequence
// interrupting, the sequence's duration, and the fast interrupt reading the shunt of the low
// side that conducts.
#include <gtest/gtest.h>

#include "hal/odrive_v3/fast_current_loop.hpp"
#include "hal/odrive_v3/injected_adc.hpp"
#include "tests/hal/adc_model.hpp"

namespace slimo {
namespace {

using Adc = hal::odrive_v3::InjectedAdc<testing::AdcRegisters, testing::AdcCommonRegisters>;

TEST(InjectedAdc, ConvertsBothShuntsInTheirOrderAtEachTim1UpdateAndInterrupts) {
  testing::AdcModel adc;
  Adc sense{testing::AdcRegisters{&adc}, testing::AdcCommonRegisters{&adc}};
  EXPECT_LT(adc.tim1_trgo(), 0.0);  // not started: no conversion
  sense.start(10, 11);              // PC0 (phase B), PC1 (phase C)
  adc.volts[10] = 1.65;             // the amplifier's mid-scale: zero current
  adc.volts[11] = 3.3;              // full scale
  adc.volts[12] = 0.3;              // a channel not in the sequence
  const double duration = adc.tim1_trgo();
  EXPECT_TRUE(adc.interrupt);
  EXPECT_EQ(adc.read(hal::odrive_v3::adc::kJdr1), 2048U);  // 1.65 V of 3.3 on 12 bits
  EXPECT_EQ(adc.read(hal::odrive_v3::adc::kJdr2), 4095U);
  EXPECT_NE(adc.read(hal::odrive_v3::adc::kSr) & hal::odrive_v3::adc::kSrJeoc, 0U);
  const double sequence = Adc::sequence_seconds(hal::odrive_v3::injected::kSample15Cycles);
  EXPECT_NEAR(duration, sequence, 1e-12);
  // With the interrupt's entry (12 cycles) and the handler's path to its decision (34
  // instructions measured in QEMU, 40 counted) at 168 MHz, the bridge switches under 3 us
  // after the trigger: the board's `slimo sil --adc-delay 3e-6`.
  EXPECT_GT(sequence, 2e-6);
  EXPECT_LT(sequence + (12.0 + 40.0) / 168e6, 3e-6);
}

TEST(InjectedAdc, TheFastInterruptReadsTheSampleAndAcknowledgesIt) {
  testing::AdcModel adc;
  Adc sense{testing::AdcRegisters{&adc}, testing::AdcCommonRegisters{&adc}};
  sense.start(10, 11);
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
  // 3.3 V / 4095 a code, 0.002 per-unit a code: 1.0 V on a shunt's amplifier is 2.48 per-unit.
  hal::odrive_v3::FastCurrentLoop loop{
      testing::AdcRegisters{&adc}, Tim1Ref{&tim1}, {0.002F, 2048, 1.0F, 0.1F}};
  loop.set_reference(0.5F);
  // At u_min phase B's low side conducts: a positive motor current flows up through its shunt,
  // below mid-scale. Phase C's reading (idle) must not count.
  adc.volts[10] = 1.65 - 1.0;
  adc.volts[11] = 1.65;
  ASSERT_GT(adc.tim1_trgo(), 0.0);
  loop.on_conversion();
  EXPECT_EQ(loop.level(), firmware::BridgeLevel::Min);  // i = +2.48: s = 0.5 - 2.48 < -0.1
  EXPECT_EQ(adc.read(hal::odrive_v3::adc::kSr) & hal::odrive_v3::adc::kSrJeoc, 0U);
  adc.volts[10] = 1.65 + 1.0;  // i = -2.48 on phase B's shunt: s = 2.98, to u_max
  ASSERT_GT(adc.tim1_trgo(), 0.0);
  loop.on_conversion();
  EXPECT_EQ(loop.level(), firmware::BridgeLevel::Max);
  // At u_max phase C's low side conducts: 1.0 V above mid-scale there is i = +2.48.
  adc.volts[10] = 0.0;
  adc.volts[11] = 1.65 + 1.0;
  ASSERT_GT(adc.tim1_trgo(), 0.0);
  loop.on_conversion();
  EXPECT_EQ(loop.level(), firmware::BridgeLevel::Min);
}

}  // namespace
}  // namespace slimo
