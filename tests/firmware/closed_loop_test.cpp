// The firmware's control law in a closed loop with the reduced sampled plant of 5.7.8 and the
// gains of 5.7.12.3: out of limitation it reproduces the linear closed loop (5.131)-(5.132).
#include <gtest/gtest.h>

#include "firmware/control_law.hpp"
#include "tests/support/firmware_sets.hpp"

namespace slimo::firmware {
namespace {

TEST(Thesis_5_131, FirmwareLawReproducesTheLinearDiscreteClosedLoop) {
  const auto d = testing::make_design({.poles = testing::aligned3(160.0 / 3.0)});
  testing::FirmwareSetSpec spec = testing::bench_spec();
  spec.i_max = 100.0;  // no limiter active for the small step
  spec.n_max = 100.0;
  const ParameterSet p = testing::firmware_set(spec);
  const auto& loop = d.loop;  // x = [n, theta, x_R], F, h, h_w of (4.40)-(4.42)
  const Eigen::MatrixXd F_G = loop.closed_loop();                 // (5.132a)
  Eigen::VectorXd h_Gw = loop.h_w + loop.h * d.gains.record.K_w;  // (5.132b)
  const double theta_c = 0.04;
  Eigen::VectorXd linear = Eigen::VectorXd::Zero(3);
  Eigen::VectorXd plant = Eigen::VectorXd::Zero(2);  // n, theta driven by the firmware's w_1
  ControllerState state;
  double worst = 0.0;
  for (int k = 0; k < 400; ++k) {  // 1 s
    const Measurements m{static_cast<float>(plant(1)), static_cast<float>(plant(0)), 0.0F, 0.0F};
    const ControlOutput out = control_step(p, state, m, {static_cast<float>(theta_c)});
    ASSERT_FALSE(out.current.active || out.speed.active);
    state.x_R = out.x_R_next;
    plant = loop.F.topLeftCorner(2, 2) * plant + loop.h.head(2) * static_cast<double>(out.w1);
    linear = F_G * linear + h_Gw * theta_c;  // (5.131)
    worst = std::max(worst, std::abs(plant(1) - linear(1)) / theta_c);
    worst = std::max(worst, std::abs(static_cast<double>(state.x_R) - linear(2)) /
                                std::max(1.0, std::abs(linear(2))));
  }
  EXPECT_LT(worst, 1e-5);
  EXPECT_NEAR(plant(1), theta_c, 1e-4 * theta_c);  // at rest on the set point
}

}  // namespace
}  // namespace slimo::firmware
