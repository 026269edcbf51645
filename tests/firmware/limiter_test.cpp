// Limiters with fixed and variable (segment) limits (thesis 2.2, 2.4.2).
#include "firmware/limiter.hpp"

#include <gtest/gtest.h>

namespace slimo::firmware {
namespace {

TEST(Limiter, FixedLimitClipsSymmetrically) {  // (2.2)
  EXPECT_EQ(apply_limit(0.5F, 1.0F).w, 0.5F);
  EXPECT_FALSE(apply_limit(0.5F, 1.0F).active);
  EXPECT_EQ(apply_limit(1.5F, 1.0F).w, 1.0F);
  EXPECT_TRUE(apply_limit(1.5F, 1.0F).active);
  EXPECT_EQ(apply_limit(-1.5F, 1.0F).w, -1.0F);
  EXPECT_TRUE(apply_limit(-1.5F, 1.0F).active);
  EXPECT_FALSE(apply_limit(1.0F, 1.0F).active);  // on the limit: not clipped
}

ParameterSet segments_of_fig_5_22() {
  // The six segments of fig. 5.22 (corners (0, 0.025), (0.061, 0.05), (0.24, 0.1), (1, 0.2),
  // (3.9, 0.4), (15.5, 0.8)), flat at 0.8 beyond.
  const float e[] = {0.0F, 0.061F, 0.24F, 1.0F, 3.9F, 15.5F};
  const float n[] = {0.025F, 0.05F, 0.1F, 0.2F, 0.4F, 0.8F};
  ParameterSet p{};
  p.speed_limit_mode = SpeedLimitMode::Segments;
  p.segment_count = 6;
  for (int j = 0; j < 5; ++j) {
    const float slope = (n[j + 1] - n[j]) / (e[j + 1] - e[j]);
    p.segments[j] = {e[j], n[j] - slope * e[j], slope};
  }
  p.segments[5] = {15.5F, 0.8F, 0.0F};
  p.k_mn = 2.0F;
  p.n_max = 0.8F;
  return p;
}

TEST(Limiter, SegmentsFollowTheTableAndItsCorners) {  // (2.23), (2.27)
  const ParameterSet p = segments_of_fig_5_22();
  EXPECT_FLOAT_EQ(segment_limit(p.segments, 6, 0.0F), 0.025F);
  EXPECT_FLOAT_EQ(segment_limit(p.segments, 6, 0.061F), 0.05F);      // boundary: next segment
  EXPECT_NEAR(segment_limit(p.segments, 6, 0.0609F), 0.05F, 1e-4F);  // continuous
  EXPECT_FLOAT_EQ(segment_limit(p.segments, 6, 3.9F), 0.4F);
  EXPECT_FLOAT_EQ(segment_limit(p.segments, 6, 15.5F), 0.8F);
  EXPECT_FLOAT_EQ(segment_limit(p.segments, 6, 100.0F), 0.8F);    // flat top
  EXPECT_NEAR(segment_limit(p.segments, 6, 2.45F), 0.3F, 1e-6F);  // middle of 1.0..3.9
}

TEST(Limiter, DoubleSymmetryInTheError) {  // (2.25), (2.26)
  const ParameterSet p = segments_of_fig_5_22();
  for (const float e : {0.03F, 0.5F, 7.0F, 40.0F}) {
    EXPECT_EQ(segment_limit(p.segments, 6, e), segment_limit(p.segments, 6, -e)) << e;
    const float w_lim = speed_limit(p, e);
    EXPECT_EQ(apply_limit(10.0F, w_lim).w, -apply_limit(-10.0F, w_lim).w);
  }
}

TEST(Limiter, SpeedLimitIsScaledByK_mi) {  // w_lim = k_mi x_lim (2.24)
  ParameterSet p = segments_of_fig_5_22();
  EXPECT_FLOAT_EQ(speed_limit(p, 3.9F), 2.0F * 0.4F);
  p.k_mn = 39.91F;
  EXPECT_FLOAT_EQ(speed_limit(p, 100.0F), 39.91F * 0.8F);
  p.speed_limit_mode = SpeedLimitMode::Fixed;
  p.n_max = 0.6F;
  EXPECT_FLOAT_EQ(speed_limit(p, 0.01F), 39.91F * 0.6F);
}

}  // namespace
}  // namespace slimo::firmware
