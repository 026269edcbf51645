#include "design/reference_gain.hpp"

#include <gtest/gtest.h>

#include "design/design_error.hpp"

namespace slimo::design {
namespace {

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
