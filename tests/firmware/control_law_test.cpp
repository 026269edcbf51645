// The generic control law: the chain of limiters and the 1/K_R integrator correction
// (thesis 2.2-2.3.4, 4.6.7).
#include "firmware/control_law.hpp"

#include <gtest/gtest.h>

#include "tests/support/firmware_sets.hpp"

namespace slimo::firmware {
namespace {

ParameterSet bench() {
  return testing::firmware_set(testing::bench_spec());
}

TEST(ControlLaw, ChainOutOfLimitationIsTheStateFeedback) {
  const ParameterSet p = bench();
  const Measurements m{0.01F, 0.002F, 0.0F, 0.0F};
  const ControllerState s{0.3F, {}};
  const ControlOutput out = control_step(p, s, m, {0.04F});
  // w_1 = K_w theta_c + K_R x_R - K_theta theta - K_n n (5.130)
  const float expected =
      p.gains.K_w * 0.04F + p.gains.K_R * 0.3F - p.gains.K_theta * 0.01F - p.gains.K_nM * 0.002F;
  EXPECT_NEAR(out.w1, expected, 1e-6F);
  EXPECT_FALSE(out.speed.active);
  EXPECT_FALSE(out.current.active);
  EXPECT_NEAR(out.x_R_next, 0.3F + (0.04F - 0.01F), 1e-7F);  // (4.39), no correction
  EXPECT_EQ(out.correction, 0.0F);
}

TEST(ControlLaw, CorrectionPutsTheActiveLimiterInputOnItsOutput) {
  // A large step saturates the current limiter (and the speed limiter): after correcting x_R
  // by (1/K_R) sum (e_i - w_i) the limiter inputs equal their outputs (2.19-2.22).
  const ParameterSet p = bench();
  const Measurements m{0.2F, 0.1F, 0.0F, 0.0F};
  const ControllerState s{0.0F, {}};
  const ControlInputs in{25.0F};
  const ControlOutput out = control_step(p, s, m, in);
  ASSERT_TRUE(out.current.active);
  ASSERT_TRUE(out.speed.active);
  const ControllerState corrected{s.x_R - out.correction, {}};  // x'_R[k] (2.20)
  const ControlOutput again = control_step(p, corrected, m, in);
  EXPECT_NEAR(again.speed.e, again.speed.w, 1e-4F);
  EXPECT_NEAR(again.current.e, again.current.w, 1e-4F);
  EXPECT_TRUE(!again.speed.active || again.speed.e == again.speed.w);
  // ... and it is taken at k + 1 (remark of 2.3.3): x_R[k+1] = x'_R[k] + e[k] (2.21).
  EXPECT_NEAR(out.x_R_next, corrected.x_R + out.error, 1e-4F);
}

TEST(ControlLaw, SampledIntegratorPoleInLimitationIsAtTheOrigin) {
  // z_0 = 1 - k_ci K_R with k_ci = 1/K_R (4.55): in limitation x_R[k+1] does not depend on
  // x_R[k].
  const ParameterSet p = bench();
  const Measurements m{1.0F, 0.6F, 0.0F, 0.0F};
  const ControlInputs in{25.0F};
  const float base = control_step(p, {2.0F, {}}, m, in).x_R_next;
  const float perturbed = control_step(p, {2.5F, {}}, m, in).x_R_next;
  ASSERT_TRUE(control_step(p, {2.5F, {}}, m, in).speed.active);
  EXPECT_NEAR((perturbed - base) / 0.5F, 0.0F, 1e-4F);
}

TEST(ControlLaw, CurrentReferenceNeverExceedsTheLimit) {
  const ParameterSet p = bench();
  for (const float theta_c : {-100.0F, -1.0F, 0.0F, 1.0F, 100.0F}) {
    const ControlOutput out = control_step(p, {0.0F, {}}, {}, {theta_c});
    EXPECT_LE(std::fabs(out.w1), p.gains.k_i * p.i_max);
  }
}

TEST(ControlLaw, ControlledStopRampsTheSpeedLimitToZero) {
  const ParameterSet p = bench();
  const Measurements m{0.0F, 0.0F, 0.0F, 0.0F};
  ControlInputs in{5.0F};
  in.speed_limit_scale = 0.0F;
  const ControlOutput out = control_step(p, {0.0F, {}}, m, in);
  EXPECT_EQ(out.speed.w, 0.0F);  // no speed allowed: w_n = 0, braking only
  EXPECT_TRUE(out.speed.active);
}

TEST(ControlLaw, TwoMassCompleteFeedsBackTheTransmittedTorque) {
  testing::FirmwareSetSpec spec;
  spec.design.plant = "two-mass";
  spec.design.structure = design::Structure::TwoMassComplete;
  spec.design.poles = testing::aligned5(148);
  const ParameterSet p = testing::firmware_set(spec);
  const Measurements m{0.0F, 0.0F, 0.0F, 0.01F};
  const ControlOutput out = control_step(p, {integrator_at_rest(p, 0.0F), {}}, m, {0.0F});
  EXPECT_NEAR(out.current.e, -p.gains.K_mt * 0.01F, 1e-6F);  // (6.97)
}

TEST(ControlLaw, EnablingAtRestIsBumpless) {
  const ParameterSet p = bench();
  const float theta = 3.7F;
  const ControlOutput out =
      control_step(p, {integrator_at_rest(p, theta), {}}, {theta, 0.0F, 0.0F, 0.0F}, {theta});
  EXPECT_NEAR(out.w1, 0.0F, 1e-5F);
}

}  // namespace
}  // namespace slimo::firmware
