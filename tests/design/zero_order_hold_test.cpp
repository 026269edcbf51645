#include "design/zero_order_hold.hpp"

#include <gtest/gtest.h>

#include "design/design_error.hpp"

namespace slimo::design {
namespace {

TEST(ZeroOrderHold, RigidMechanicsOfThesis_5_128) {
  // A_s singular (position integrator): F = [1 0; T/T_th 1], h = [T phi/T_m; T^2 phi/(2 T_th T_m)].
  const double T = 2.5e-3, T_th = 6.316e-3, T_m = 0.278;
  Eigen::MatrixXd A(2, 2);
  A << 0, 0, 1 / T_th, 0;
  Eigen::MatrixXd B(2, 1);
  B << 1 / T_m, 0;
  const auto d = zero_order_hold(A, B, T);
  EXPECT_NEAR(d.F(0, 0), 1.0, 1e-15);
  EXPECT_NEAR(d.F(1, 0), T / T_th, 1e-15);
  EXPECT_NEAR(d.H(0, 0), T / T_m, 1e-15);
  EXPECT_NEAR(d.H(1, 0), T * T / (2 * T_th * T_m), 1e-15);
}

TEST(ZeroOrderHold, FirstOrderLagIsExact) {
  Eigen::MatrixXd A(1, 1), B(1, 1);
  A << -800;
  B << 800;
  const auto d = zero_order_hold(A, B, 2.5e-3);
  EXPECT_NEAR(d.F(0, 0), std::exp(-2.0), 1e-15);
  EXPECT_NEAR(d.H(0, 0), 1 - std::exp(-2.0), 1e-15);
}

TEST(ZeroOrderHold, SamplingPeriodMustBePositive) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(1, 1), B = Eigen::MatrixXd::Ones(1, 1);
  EXPECT_THROW((void)zero_order_hold(A, B, 0.0), DesignError);
  EXPECT_THROW((void)zero_order_hold(A, B, -1e-3), DesignError);
}

}  // namespace
}  // namespace slimo::design
