// The fully digital sliding mode (CurrentLoopKind::Digital): the bridge switches on the sample
// grid after the ADC's delay only, at most once a sample (f_c <= FS / 2), on the ADC's reading
// of the current, and tends to the analog comparator as the rate grows.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "sil/hybrid_simulation.hpp"
#include "tests/support/firmware_sets.hpp"

namespace slimo {
namespace {

// The bench move of fig. 5.34 and its rest, with the plant's analog loop.
sil::HybridSetup bench() {
  testing::FirmwareSetSpec spec = testing::bench_spec();
  spec.design.kw = "8.7";
  spec.speed_limit = design::SpeedLimitMode::Segments;  // six segments
  sil::HybridSetup s;
  s.plant = *plant_models::preset("rigid");
  s.parameters = testing::firmware_set(spec);
  s.setpoints = {{0.0, 25.0}};
  s.duration = 0.8;  // the last 20 % at rest (the current ripple's window)
  s.loop.delta_sh = s.plant.delta_sh;
  s.loop.u_max = s.plant.u_max;
  s.loop.u_min = s.plant.u_min();
  s.recording.keep_trace = true;
  return s;
}

sil::HybridSetup digital(double rate, double delay = 2e-6, int bits = 12) {
  sil::HybridSetup s = bench();
  s.loop.kind = sil::CurrentLoopKind::Digital;
  s.loop.digital.sample_rate = rate;
  s.loop.digital.adc_delay = delay;
  s.loop.digital.adc_bits = bits;
  return s;
}

TEST(DigitalCurrentLoop, TheAdcReadsInItsStepsAndClampsAtItsCodes) {
  sil::DigitalCurrentLoop d;
  d.adc_bits = 4;  // codes -8 .. 7, a step of 1/8 over +-1
  d.adc_full_scale = 1.0;
  EXPECT_EQ(d.reading(0.06), 0.0);
  EXPECT_EQ(d.reading(0.07), 0.125);
  EXPECT_EQ(d.reading(-0.3), -0.25);
  EXPECT_EQ(d.reading(5.0), 0.875);
  EXPECT_EQ(d.reading(-5.0), -1.0);
}

TEST(DigitalCurrentLoop, TheBridgeSwitchesOnTheSampleGridAfterTheDelay) {
  const double rate = 20e3, delay = 3e-6;
  const auto r = sil::run_hybrid(digital(rate, delay));
  ASSERT_GT(r.switching_times.size(), 500U);
  const double phase = sil::DigitalCurrentLoop{}.sample_phase;
  for (const double t : r.switching_times) {
    if (t == 0.0) {
      continue;  // the bridge's first level, as the drive enables it
    }
    const double k = (t - delay) * rate - phase;
    EXPECT_NEAR(k, std::round(k), 1e-6) << t;
  }
}

TEST(DigitalCurrentLoop, AtMostOneChangeASampleSoTheSwitchingIsAtMostHalfTheRate) {
  for (const double rate : {3e3, 8e3, 20e3}) {
    const auto r = sil::run_hybrid(digital(rate));
    for (std::size_t k = 1; k < r.switching_times.size(); ++k) {
      EXPECT_GE(r.switching_times[k] - r.switching_times[k - 1], 1.0 / rate - 1e-9) << rate;
    }
    EXPECT_LE(r.metrics.max_switching_hz, rate / 2.0) << rate;
    EXPECT_EQ(r.metrics.rise_time_s.has_value(), true) << rate;
  }
}

TEST(DigitalCurrentLoop, TendsToTheAnalogComparatorAsTheRateGrows) {
  const auto analog = sil::run_hybrid(bench());
  const auto fast = sil::run_hybrid(digital(1e6, 0.0, 24));
  EXPECT_NEAR(*fast.metrics.rise_time_s, *analog.metrics.rise_time_s,
              2e-3 * *analog.metrics.rise_time_s);
  EXPECT_NEAR(*fast.metrics.t_hg_s, *analog.metrics.t_hg_s, 1e-2 * *analog.metrics.t_hg_s);
  EXPECT_NEAR(fast.metrics.peak_current, analog.metrics.peak_current, 0.01);
  ASSERT_TRUE(analog.metrics.current_ripple && fast.metrics.current_ripple);
  // The comparator's band is 2 Delta_sh / k_i (5.6); the fast loop's is that and a sample's rise.
  EXPECT_NEAR(*analog.metrics.current_ripple, 0.2, 1e-6);
  EXPECT_NEAR(*fast.metrics.current_ripple, 0.2, 0.01);
}

TEST(DigitalCurrentLoop, ALowerRateOrACoarserAdcWidensTheRipple) {
  const auto ripple = [](const sil::HybridSetup& s) {
    return sil::run_hybrid(s).metrics.current_ripple.value();
  };
  const double at_20k = ripple(digital(20e3));
  EXPECT_GT(ripple(digital(5e3)), at_20k + 0.1);
  EXPECT_GT(at_20k, ripple(bench()) + 0.05);
  // 4 bits over +-4: a step of 0.5, several times the band; the sampled law sees that.
  EXPECT_GT(ripple(digital(20e3, 2e-6, 4)), at_20k + 0.1);
}

// digital-pwm: the same law selecting the duty of a fixed-frequency, centre-aligned PWM whose
// updates come at FS (the carrier at FS/2), the thesis bench's +-96 %.
sil::HybridSetup digital_pwm(double rate) {
  sil::HybridSetup s = digital(rate);
  s.loop.digital.pwm = true;
  return s;
}

// The carrier's phase of t, [0, 1) from a bottom (an even update).
double carrier_phase(double t, double rate) {
  const double periods = 0.5 * (t * rate - sil::DigitalCurrentLoop{}.sample_phase);
  return periods - std::floor(periods);
}

TEST(DigitalPwmCurrentLoop, TheBridgeSwitchesOnlyAtTheCarriersTwoDutiesEdges) {
  const double rate = 40e3, d = sil::CurrentLoopSettings{}.pwm_duty;
  const auto r = sil::run_hybrid(digital_pwm(rate));
  // Every edge of a period centred on the bottom: (1 + d) / 4 or (1 - d) / 4 either side.
  const std::vector<double> edges{0.25 * (1 - d), 0.25 * (1 + d), 1 - 0.25 * (1 + d),
                                  1 - 0.25 * (1 - d)};
  ASSERT_GT(r.switching_times.size(), 10000U);
  for (const double t : r.switching_times) {
    if (t == 0.0) {
      continue;
    }
    const double phase = carrier_phase(t, rate);
    double nearest = 1.0;
    for (const double e : edges) {
      nearest = std::min(nearest, std::abs(phase - e));
    }
    EXPECT_LT(nearest, 1e-6) << t;
  }
  // A fixed frequency: two edges a carrier period, whatever the law decides.
  EXPECT_NEAR(r.metrics.max_switching_hz, rate / 2.0, 0.01 * rate);
}

TEST(DigitalPwmCurrentLoop, HoldsTheBenchsMoveAndItsCurrentLimit) {
  const auto analog = sil::run_hybrid(bench());
  const auto pwm = sil::run_hybrid(digital_pwm(40e3));
  ASSERT_TRUE(pwm.metrics.rise_time_s && pwm.metrics.in_position_time_s);
  EXPECT_NEAR(*pwm.metrics.rise_time_s, *analog.metrics.rise_time_s,
              0.02 * *analog.metrics.rise_time_s);
  EXPECT_NEAR(*pwm.metrics.t_hg_s, *analog.metrics.t_hg_s, 0.1 * *analog.metrics.t_hg_s);
  EXPECT_LT(pwm.metrics.peak_current, 1.1 * analog.metrics.peak_current);
  // One sample a carrier period, its level applied half a period later: a wider band than the
  // hysteresis loop's at the same rate, narrower at a higher one.
  const double ripple = pwm.metrics.current_ripple.value();
  EXPECT_GT(ripple, sil::run_hybrid(digital(40e3)).metrics.current_ripple.value());
  EXPECT_LT(sil::run_hybrid(digital_pwm(80e3)).metrics.current_ripple.value(), ripple);
}

}  // namespace
}  // namespace slimo
