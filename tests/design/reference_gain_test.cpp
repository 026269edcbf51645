#include "design/reference_gain.hpp"

#include <gtest/gtest.h>

#include "design/design_error.hpp"

namespace slimo::design {
namespace {

TEST(ReferenceGainChoice, Modes) {
  EXPECT_EQ(parse_reference_gain("xR").kind, ReferenceGainChoice::Kind::IntegratorAtRest);
  const auto zi = parse_reference_gain("zi");
  EXPECT_EQ(zi.kind, ReferenceGainChoice::Kind::CancelSampled);
  EXPECT_FALSE(zi.pole_given);
  const auto zip = parse_reference_gain("zi:-148");
  EXPECT_TRUE(zip.pole_given);
  EXPECT_EQ(zip.value, -148.0);
  EXPECT_EQ(parse_reference_gain("pi:-53.3").kind, ReferenceGainChoice::Kind::CancelContinuous);
  const auto v = parse_reference_gain("8.7");
  EXPECT_EQ(v.kind, ReferenceGainChoice::Kind::Value);
  EXPECT_EQ(v.value, 8.7);
  EXPECT_THROW((void)parse_reference_gain("zi:148"), DesignError);  // not a stable pole
  EXPECT_THROW((void)parse_reference_gain("zz"), DesignError);
  EXPECT_THROW((void)parse_reference_gain("pi:"), DesignError);
}

TEST(ReferenceGain, SampledStaticGainGivesUnitDcGain) {
  // A first-order loop x+ = 0.5 x + u, y = x, u = -0.2 x + K_w w: y = w at rest.
  Eigen::MatrixXd F_G(1, 1);
  F_G << 0.3;
  Eigen::VectorXd h(1);
  h << 1.0;
  Eigen::RowVectorXd c(1);
  c << 1.0;
  const double K_w = sampled_static_reference_gain(F_G, h, c);
  EXPECT_NEAR(c.dot((Eigen::MatrixXd::Identity(1, 1) - F_G).inverse() * h * K_w), 1.0, 1e-15);
}

}  // namespace
}  // namespace slimo::design
