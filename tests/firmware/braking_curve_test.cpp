// The braking curve's stage (firmware/braking_curve.hpp): when it brakes, with what current,
// how it lands and hands over (thesis 5.6.4, 5.85-5.93, 5.114d).
#include "firmware/braking_curve.hpp"

#include <cmath>
#include <tuple>

#include <gtest/gtest.h>

#include "firmware/control_law.hpp"
#include "firmware/measurement.hpp"
#include "tests/support/firmware_sets.hpp"

namespace slimo::firmware {
namespace {

ParameterSet curve_set() {
  testing::FirmwareSetSpec s = testing::bench_spec();
  s.speed_limit = design::SpeedLimitMode::BrakingCurve;
  return testing::firmware_set(s);
}

// n_lim(e) of (5.93) with a_b = phi i_b / T_m.
float curve_speed(const ParameterSet& p, float e) {
  return std::sqrt(2.0F * p.T_theta * p.phi * p.braking_current / p.T_m * e);
}

BrakingState holding(float i_hold, float ratio = 1.0F) {
  BrakingState s;
  s.i_hold = i_hold;
  s.acceleration_ratio = ratio;
  return s;
}

TEST(BrakingCurve, PlansWithTheBrakingCurrentTheLoadAlongTheMotionAndTheInertiaItSaw) {
  const ParameterSet p = curve_set();
  EXPECT_FLOAT_EQ(planned_deceleration(p, 1.0F, {}), p.phi * 0.9F / p.T_m);  // (5.85)
  // A load held with +0.2 resists positive motion: it helps braking it, hinders the other way.
  EXPECT_FLOAT_EQ(planned_deceleration(p, 1.0F, holding(0.2F)), p.phi * 1.1F / p.T_m);
  EXPECT_FLOAT_EQ(planned_deceleration(p, -1.0F, holding(0.2F)), p.phi * 0.7F / p.T_m);
  EXPECT_FLOAT_EQ(planned_deceleration(p, -1.0F, holding(2.0F)), 0.1F * p.phi * 0.9F / p.T_m);
  // An axis that accelerated 1/1.2 as fast as the design's T_m gives is planned 1.2 heavier.
  EXPECT_FLOAT_EQ(planned_inertia(p, holding(0.0F, 1.0F / 1.2F)), 1.2F * p.T_m);
  EXPECT_FLOAT_EQ(planned_deceleration(p, 1.0F, holding(0.0F, 1.0F / 1.2F)),
                  p.phi * 0.9F / (1.2F * p.T_m));
}

// Accelerating at the current limit, the speed's change per sample gives the ratio of the
// axis' acceleration to the design's (5.85): a heavier axis is learned within tens of samples.
TEST(BrakingCurve, TheAccelerationRatioIsLearnedAtTheCurrentLimit) {
  const ParameterSet p = curve_set();
  const float limit = p.gains.k_i * p.i_max;
  const float a_true = p.phi * p.i_max / (1.25F * p.T_m);  // 25 % heavier than designed
  BrakingState s;
  float n = 0.0F;
  for (int k = 0; k < 60; ++k) {
    learn_acceleration(p, s, n, limit, true);
    n += a_true * p.T_E;
  }
  ASSERT_LT(n, 0.95F * p.n_max);
  EXPECT_NEAR(s.acceleration_ratio, 0.8F, 0.015F);  // 0.95^58 of the first error left
  // Not at the limit, or the stage not accelerating, or at n_max: nothing is learned.
  for (const auto& [w1, stage, speed] :
       {std::tuple{0.5F * limit, true, 0.1F}, std::tuple{limit, false, 0.1F},
        std::tuple{limit, true, p.n_max}}) {
    BrakingState kept = s;
    learn_acceleration(p, kept, speed, w1, stage);
    learn_acceleration(p, kept, speed + 0.05F, w1, stage);
    EXPECT_FLOAT_EQ(kept.acceleration_ratio, s.acceleration_ratio);
    EXPECT_EQ(kept.samples_at_limit, 0);
  }
  // The ratio stays within an inertia of half to twice the design's, whatever is measured.
  BrakingState wild;
  for (int k = 0; k < 200; ++k) {
    learn_acceleration(p, wild, 0.01F * static_cast<float>(k % 2) * 50.0F, limit, true);
  }
  EXPECT_GE(wild.acceleration_ratio, kRatioMin);
  EXPECT_LE(wild.acceleration_ratio, kRatioMax);
}

TEST(BrakingCurve, BelowTheCurveTheStageIsLeftToTheSpeedLimit) {
  const ParameterSet p = curve_set();
  const float e = 2.0F;
  const BrakingDemand d = braking_demand(p, e, 0.5F * curve_speed(p, e), {});
  EXPECT_FALSE(d.engaged);
  EXPECT_EQ(d.next.phase, BrakingPhase::Off);
  // Moving away from the target, or slower than a sample's braking stops: never.
  EXPECT_FALSE(braking_demand(p, e, -0.6F, {}).engaged);
  EXPECT_FALSE(braking_demand(p, 1e-3F, 0.003F, {}).engaged);
}

TEST(BrakingCurve, OnTheCurveItDemandsTheDecelerationThatStopsOnTheTarget) {
  const ParameterSet p = curve_set();
  for (const float direction : {1.0F, -1.0F}) {
    const float e = 2.0F, n = 1.01F * curve_speed(p, e);  // n_max is 0.6: cruising
    const BrakingDemand d = braking_demand(p, direction * e, direction * n, {});
    ASSERT_TRUE(d.engaged) << direction;
    const float a = n * n / (2.0F * p.T_theta * e);                              // (5.88)
    EXPECT_NEAR(d.current, -direction * p.T_m * a / p.phi, 1e-5F) << direction;  // (5.85)
    EXPECT_EQ(d.next.phase, BrakingPhase::Braking);
  }
}

TEST(BrakingCurve, AcceleratingItBrakesASampleEarly) {
  // Below n_max the stage still accelerates at the current limit during the next sample: the
  // braking starts where that sample would carry the axis past the curve.
  const ParameterSet p = curve_set();
  const float e = 0.3F, n = 0.97F * curve_speed(p, e);
  ASSERT_LT(n, p.n_max);
  EXPECT_TRUE(braking_demand(p, e, n, {}).engaged);
}

TEST(BrakingCurve, ItLandsInTwoSamplesAndHandsOverAtRestOnTheTarget) {
  ParameterSet p = curve_set();
  p.current_slew = 0.0F;  // a current that follows at once: the exact dead-beat
  const float T = p.T_E;
  // 3 counts before the target at a speed that stops within two samples.
  const float e = 3.0F / p.N_cap, n = 0.008F;
  BrakingState braking;
  braking.phase = BrakingPhase::Braking;
  const BrakingDemand first = braking_demand(p, e, n, braking);
  ASSERT_TRUE(first.engaged);
  ASSERT_EQ(first.next.phase, BrakingPhase::Landing);
  // The two currents take the axis to rest on the target (dead-beat, exact kinematics).
  const float a1 = first.current * p.phi / p.T_m, a2 = first.next.landing_current * p.phi / p.T_m;
  const float n1 = n + a1 * T;
  const float e1 = e - (n * T + 0.5F * a1 * T * T) / p.T_theta;
  EXPECT_NEAR(n1 + a2 * T, 0.0F, 1e-6F);
  EXPECT_NEAR(e1 - (n1 * T + 0.5F * a2 * T * T) / p.T_theta, 0.0F, 1e-7F);
  // The second sample applies the committed current whatever it reads; then the hand-over.
  const BrakingDemand second = braking_demand(p, 9.0F, 0.5F, first.next);
  EXPECT_TRUE(second.engaged);
  EXPECT_FLOAT_EQ(second.current, first.next.landing_current);
  const BrakingDemand third = braking_demand(p, 0.0F, 0.0F, second.next);
  EXPECT_TRUE(third.hand_over);
  EXPECT_FALSE(third.engaged);
  EXPECT_EQ(third.next.phase, BrakingPhase::Off);
}

TEST(BrakingCurve, TheLandingsLastCurrentMakesUpForTheCurrentsRiseAndReturn) {
  // The analog loop moves its current at current_slew (5.46): the last sample's current rises
  // from the first's and returns to i_hold after it; their impulse is the dead-beat's.
  const ParameterSet p = curve_set();
  ASSERT_GT(p.current_slew, 0.0F);
  ParameterSet instant = p;
  instant.current_slew = 0.0F;
  const float e = 3.0F / p.N_cap, n = 0.008F, i_hold = 0.1F, S = p.current_slew, T = p.T_E;
  BrakingState braking;
  braking.phase = BrakingPhase::Braking;
  braking.i_hold = i_hold;
  const BrakingDemand with_rise = braking_demand(p, e, n, braking);
  const BrakingDemand dead_beat = braking_demand(instant, e, n, braking);
  ASSERT_EQ(with_rise.next.phase, BrakingPhase::Landing);
  EXPECT_FLOAT_EQ(with_rise.current, dead_beat.current);
  const float u1 = with_rise.current - i_hold, u = with_rise.next.landing_current;
  const float rise = u - u1;
  EXPECT_LT(std::fabs(rise), S * T);
  const float impulse = u * T - rise * std::fabs(rise) / (2.0F * S) + u * std::fabs(u) / (2.0F * S);
  EXPECT_NEAR(impulse, dead_beat.next.landing_current * T, 1e-7F);
  EXPECT_GT(std::fabs(u - dead_beat.next.landing_current), 1e-3F);  // it does make up for it
}

TEST(BrakingCurve, TheControlLawPutsTheDemandOnTheCurrentLimiterAndHandsOverBumplessly) {
  const ParameterSet p = curve_set();
  const float theta_c = 25.0F, e = 2.0F, n = 1.01F * curve_speed(p, e);
  BrakingState braking_state;
  braking_state.phase = BrakingPhase::Braking;
  braking_state.i_hold = 0.05F;
  const ControllerState s{100.0F, braking_state};
  const ControlOutput braking = control_step(p, s, {theta_c - e, n, 0.0F, 0.0F, n}, {theta_c});
  ASSERT_TRUE(braking.braking);
  EXPECT_TRUE(braking.speed.active);
  // The error from the middle of the count read (theta_c on a count boundary is held).
  const float half_count = 0.5F / p.N_cap;
  const BrakingDemand d = braking_demand(p, e - half_count, n, s.braking);
  EXPECT_NEAR(braking.w1, p.gains.k_i * d.current, 1e-5F);
  // On the target: the linear loop from the integrator at rest holding i_hold (5.114d), the
  // count's middle half a count past theta_c.
  const ControlOutput held = control_step(p, s, {theta_c, 0.0F, 0.0F, 0.0F}, {theta_c});
  EXPECT_FALSE(held.braking);
  EXPECT_NEAR(held.w1, p.gains.k_i * 0.05F - p.gains.K_theta * half_count, 1e-4F);
  EXPECT_NEAR(held.x_R_next, integrator_at_rest(p, theta_c, 0.05F) - half_count, 1e-4F);
}

TEST(BrakingCurve, AtRestTheHoldingCurrentIsLearnedFromTheIntegrator) {
  const ParameterSet p = curve_set();
  const float theta_c = 1.0F, i_s = 0.3F;
  ControllerState s{integrator_at_rest(p, theta_c, i_s), {}};
  for (int k = 0; k < 100; ++k) {  // the integrator holds the load with k_i i_s (5.114d)
    s.braking = control_step(p, s, {theta_c, 0.0F, 0.0F, 0.0F}, {theta_c}).braking_next;
  }
  EXPECT_NEAR(s.braking.i_hold, i_s, 1e-3F);
  // Moving, nothing is learned.
  const ControlOutput moving = control_step(p, s, {0.5F, 0.1F, 0.0F, 0.0F, 0.1F}, {theta_c});
  EXPECT_FLOAT_EQ(moving.braking_next.i_hold, s.braking.i_hold);
}

TEST(BrakingCurve, TheHeldTargetIsTheMiddleOfWhatReadsInPositionAndIsNotACountPast) {
  const ParameterSet p = curve_set();
  const float count = 1.0F / p.N_cap;  // the expectations within a hundredth of it (float32)
  // On a count boundary three counts read within one count: [theta_c - 1, theta_c + 2) counts,
  // of which the approach's side stops a count past theta_c.
  const float on = 25.0F;
  EXPECT_NEAR(held_target(p, on, 1.0F), on, 0.01F * count);
  EXPECT_NEAR(held_target(p, on, -1.0F), on + 0.5F * count, 0.01F * count);
  // A quarter into a count, two counts read in position: [theta_c - 1/4, theta_c + 7/4).
  const float inside = 25.0F + 0.25F * count;
  EXPECT_NEAR(held_target(p, inside, 1.0F), inside + 0.375F * count, 0.01F * count);
  EXPECT_NEAR(held_target(p, inside, -1.0F), inside + 0.75F * count, 0.01F * count);
  EXPECT_NEAR(held_target(p, -inside, 1.0F), -inside + 0.125F * count,
              0.01F * count);  // 3/4 into one
}

TEST(BrakingCurve, TheMotionEstimateSeesTheSpeedTheCountsHide) {
  // The axis brakes with currents that vary, on an inertia 10 % off the set's and a load the
  // drive does not know: the parabola takes both. Its speed is within a fifth of a count a
  // sample of the truth, where the readings' own difference is a count a sample coarse (3.9).
  ParameterSet p = curve_set();
  p.current_slew = 0.0F;  // the simulated current follows at once, as the model then says
  const double T = p.T_E, T_m = 1.1 * p.T_m, load = 0.05;
  double theta = 0.3, n = 0.05;
  MotionHistory history;
  BrakingState s;
  float worst = 0.0F, worst_difference = 0.0F, previous = 0.0F;
  for (int k = 0; k < 40; ++k) {
    const float reading = std::floor(static_cast<float>(theta) * p.N_cap) / p.N_cap;
    const float difference = k > 0 ? (reading - previous) * p.T_theta / p.T_E : 0.0F;  // (3.7)
    previous = reading;
    const MotionEstimate m = estimate_motion(p, history, reading, difference);
    if (k >= kMotionSamples) {
      ASSERT_TRUE(m.valid);
      worst = std::fmax(worst, std::fabs(m.n - static_cast<float>(n)));
      worst_difference = std::fmax(worst_difference, std::fabs(difference - static_cast<float>(n)));
    }
    const float current = -0.3F - 0.1F * static_cast<float>(k % 3);
    predict_motion(p, history, s, current);
    const double a = (p.phi * current - load) / T_m;  // the true axis (5.13), exactly
    theta += (n * T + 0.5 * a * T * T) / p.T_theta;
    n += a * T;
  }
  EXPECT_LT(worst, 0.2F * speed_quantum(p));
  EXPECT_GT(worst_difference, 0.5F * speed_quantum(p));
}

TEST(BrakingCurve, FarFromTheTargetTheStageDemandsTheSpeedLimit) {
  const ParameterSet p = curve_set();
  const ControlOutput out = control_step(p, {}, {0.0F, 0.0F, 0.0F, 0.0F}, {1.0F});
  EXPECT_TRUE(out.speed.active);
  EXPECT_FLOAT_EQ(out.speed.w, p.k_mn * p.n_max);
  EXPECT_FLOAT_EQ(out.w1, p.gains.k_i * p.i_max);
  EXPECT_FALSE(far_from_target(p, 4.0F / p.N_cap, {}));
}

}  // namespace
}  // namespace slimo::firmware
