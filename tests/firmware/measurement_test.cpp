// Position and speed measurement (thesis 3.2.2, 5.2.4, 5.16).
#include "firmware/measurement.hpp"

#include <gtest/gtest.h>

namespace slimo::firmware {
namespace {

ParameterSet bench(std::uint8_t m) {
  ParameterSet p{};
  p.T_E = 2.5e-3F;
  p.T_theta = 6.316e-3F;
  p.N_cap = 1440.0F;
  p.difference_samples = m;
  return p;
}

TEST(EncoderPosition, DifferencesAreWrapSafe) {
  EncoderPosition e;
  e.reset(0xFFFFFFF0U);
  EXPECT_EQ(e.update(0x00000010U), 32);  // across the 2^32 wrap
  EXPECT_EQ(e.counts(), 32);
  EXPECT_EQ(e.update(0xFFFFFFF8U), -24);  // and back
  EXPECT_EQ(e.counts(), 8);
}

TEST(SpeedByDifference, QuantumIsTthetaOverNcapMTe) {  // (3.9)
  for (const int samples : {1, 2, 4, 8}) {
    const auto m = static_cast<std::uint8_t>(samples);
    const ParameterSet p = bench(m);
    SpeedByDifference s;
    s.configure(p);
    const float expected = p.T_theta / (p.N_cap * static_cast<float>(m) * p.T_E);
    EXPECT_FLOAT_EQ(s.quantum(), expected);
    s.reset(0);
    // One count over m periods is one quantum of speed.
    for (int k = 0; k < m - 1; ++k) {
      EXPECT_EQ(s.update(0), 0.0F);
    }
    EXPECT_FLOAT_EQ(s.update(1), expected);
  }
  EXPECT_NEAR(bench(1).T_theta / (1440.0F * 2.5e-3F), 1.754e-3F, 1e-6F);
}

TEST(SpeedByDifference, AveragesOverMPeriods) {  // (3.7): a moving average of the speed
  const ParameterSet p = bench(4);
  SpeedByDifference s;
  s.configure(p);
  s.reset(100);
  // A constant 3 counts per step: after m steps the estimate is exact.
  float n = 0.0F;
  for (int k = 1; k <= 6; ++k) {
    n = s.update(100 + 3 * k);
  }
  EXPECT_FLOAT_EQ(n, 3.0F * p.T_theta / (p.N_cap * p.T_E));
}

TEST(Position, CountsOverNcap) {  // (5.16)
  EXPECT_FLOAT_EQ(position_of(1440, 1440.0F), 1.0F);
  EXPECT_FLOAT_EQ(position_of(-36, 1440.0F), -0.025F);
}

}  // namespace
}  // namespace slimo::firmware
