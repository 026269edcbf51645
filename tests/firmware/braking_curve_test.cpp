// The braking curve's stage (firmware/braking_curve.hpp): when it brakes, with what current,
// how it lands and hands over (thesis 5.6.4, 5.85-5.93, 5.114d).
#include "firmware/braking_curve.hpp"

#include <cmath>
#include <initializer_list>
#include <tuple>
#include <vector>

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

// Accelerating at the current limit, the readings' parabola gives the ratio of the axis'
// acceleration to the design's (5.85): a heavier axis is learned within a few samples, to a
// count's quantization, and it is kept when the stage stops accelerating at the limit.
TEST(BrakingCurve, TheAccelerationRatioIsLearnedFromTheReadingsAtTheCurrentLimit) {
  const ParameterSet p = curve_set();
  const float limit = p.gains.k_i * p.i_max;
  for (const float heavier : {1.25F, 0.8F}) {
    const double a_true = p.phi * p.i_max / (heavier * p.T_m);
    const double T = p.T_E, target = 5.0;
    double theta = 0.37 / p.N_cap, n = 0.0;  // at rest a third of a count into a count
    BrakingState s;
    for (int k = 0; k <= 36; ++k) {
      // The reading is the count's middle (5.16); the first sample's current still rises.
      const double reading = (std::floor(theta * p.N_cap) + 0.5) / p.N_cap;
      learn_acceleration(p, s, static_cast<float>(target - reading), static_cast<float>(n), limit,
                         true);
      if (k == kFitMinimum + 4) {  // a few readings past the first the fit may take
        EXPECT_NEAR(s.acceleration_ratio, 1.0F / heavier, 0.03F / heavier) << heavier;
      }
      const double a = k == 0 ? 0.5 * a_true : a_true;
      theta += (n * T + 0.5 * a * T * T) / p.T_theta;
      n += a * T;
    }
    ASSERT_LT(n, 0.95 * p.n_max);
    EXPECT_NEAR(s.acceleration_ratio, 1.0F / heavier, 0.003F / heavier) << heavier;
  }
  // At T_E = 250 us a sample moves a hundred times less: six readings are no fit (their
  // quantization alone is some 40 % of the acceleration), the ratio waits for enough of them.
  {
    ParameterSet fast = p;
    fast.T_E = 0.25e-3F;
    const double a_true = fast.phi * fast.i_max / (1.25F * fast.T_m);
    const double T = fast.T_E;
    double theta = 0.37 / fast.N_cap, n = 0.0;
    BrakingState s;
    int first = -1;
    for (int k = 0; k <= 120; ++k) {
      const double reading = (std::floor(theta * fast.N_cap) + 0.5) / fast.N_cap;
      learn_acceleration(fast, s, static_cast<float>(5.0 - reading), static_cast<float>(n), limit,
                         true);
      if (first < 0 && s.acceleration_ratio != 1.0F) {
        first = k;
      }
      const double a = k == 0 ? 0.5 * a_true : a_true;
      theta += (n * T + 0.5 * a * T * T) / fast.T_theta;
      n += a * T;
    }
    EXPECT_GT(first, 25);
    EXPECT_NEAR(s.acceleration_ratio, 0.8F, 0.01F);
  }
  // Not at the limit, or the stage not accelerating, or at n_max: nothing is learned.
  BrakingState s;
  s.acceleration_ratio = 0.9F;
  for (const auto& [w1, stage, speed] :
       {std::tuple{0.5F * limit, true, 0.1F}, std::tuple{limit, false, 0.1F},
        std::tuple{limit, true, p.n_max}}) {
    BrakingState kept = s;
    for (int k = 0; k < 10; ++k) {
      learn_acceleration(p, kept, 1.0F - 0.01F * static_cast<float>(k * k), speed, w1, stage);
    }
    EXPECT_FLOAT_EQ(kept.acceleration_ratio, s.acceleration_ratio);
    EXPECT_EQ(kept.samples_at_limit, 0);
  }
  // The ratio stays within an inertia of half to twice the design's, whatever is read; readings
  // that say the axis slows at the limit are no acceleration to learn from.
  for (const auto& [step, ratio] :
       {std::tuple{0.5F, kRatioMax}, std::tuple{3.5e-4F, kRatioMin}, std::tuple{-0.5F, 1.0F}}) {
    BrakingState wild;
    for (int k = 0; k < 40; ++k) {
      learn_acceleration(p, wild, 1.0F - step * static_cast<float>(k * k), 0.1F, limit, true);
    }
    EXPECT_FLOAT_EQ(wild.acceleration_ratio, ratio) << step;
  }
}

// A first move before the drive held its load: at the current limit the load looks like
// inertia (an aiding 0.3 accelerates the axis as a 30 % lighter one); cruising at n_max the
// loop's current holds the speed against it, and once settled it is taken for the load and the
// inertia re-read: the axis is the design's again.
TEST(BrakingCurve, CruisingAtTheSpeedLimitTheLoadIsLearnedAndTheInertiaReRead) {
  const ParameterSet p = curve_set();
  const float limit = p.gains.k_i * p.i_max, load = -0.3F;  // aiding positive motion
  const double a_true = p.phi * (p.i_max - load) / p.T_m, T = p.T_E;
  double theta = 0.0, n = 0.0;
  BrakingState s;
  for (int k = 0; k < 40; ++k) {
    const double reading = (std::floor(theta * p.N_cap) + 0.5) / p.N_cap;
    learn_from_step(p, s, static_cast<float>(25.0 - reading), static_cast<float>(n), limit, true,
                    true, 0.0F);
    const double a = k == 0 ? 0.5 * a_true : a_true;
    theta += (n * T + 0.5 * a * T * T) / p.T_theta;
    n += a * T;
  }
  EXPECT_NEAR(s.acceleration_ratio, 1.3F, 0.02F);  // the load taken for a lighter axis
  EXPECT_FLOAT_EQ(s.i_hold, 0.0F);
  const float cruise_w1 = p.gains.k_i * load;
  for (int k = 0; k < kCruiseSettle + 60; ++k) {
    if (k == kCruiseSettle - 1) {
      EXPECT_FLOAT_EQ(s.i_hold, 0.0F) << "not before it settles";
    }
    learn_from_step(p, s, 20.0F, 0.99F * p.n_max, cruise_w1, true, true, 0.0F);
  }
  EXPECT_NEAR(s.i_hold, load, 0.01F);
  EXPECT_NEAR(s.acceleration_ratio, 1.0F, 0.03F);
  // At the current limit, or below n_max, it is no cruise.
  BrakingState limited;
  for (int k = 0; k < 40; ++k) {
    learn_from_step(p, limited, 20.0F, 0.99F * p.n_max, limit, true, true, 0.0F);
    learn_from_step(p, limited, 20.0F, 0.5F * p.n_max, cruise_w1, true, true, 0.0F);
  }
  EXPECT_FLOAT_EQ(limited.i_hold, 0.0F);
}

// A braking that ends away from its target, pushed back by a load the drive had not held,
// leaves that target to the linear loop (its integrator learns the load): no full-current
// move again until the set point moves.
TEST(BrakingCurve, ABrakingThatEndsAwayFromItsTargetLeavesItToTheLinearLoop) {
  const ParameterSet p = curve_set();
  BrakingState braking;
  braking.phase = BrakingPhase::Braking;
  const float theta_c = 5.0F, away = 60.0F / p.N_cap;
  const ControllerState s{integrator_at_rest(p, theta_c, 0.0F), braking};
  // Short of the target and pushed back (moving away from it): handed over, not at rest.
  const ControlOutput handed =
      control_step(p, s, {theta_c - away, -0.002F, 0.0F, 0.0F, -0.002F}, {theta_c});
  EXPECT_FALSE(handed.braking);
  ASSERT_TRUE(handed.braking_next.linear_only);
  // From there the stage neither accelerates at the limit nor brakes toward that target.
  const ControllerState after{handed.x_R_next, handed.braking_next};
  const ControlOutput next =
      control_step(p, after, {theta_c - away, 0.0F, 0.0F, 0.0F, 0.0F}, {theta_c});
  EXPECT_FALSE(next.braking);
  EXPECT_LT(std::fabs(next.w1), p.gains.k_i * p.i_max);
  EXPECT_TRUE(next.braking_next.linear_only);
  // A new set point gives the curve back.
  const ControlOutput moved =
      control_step(p, after, {theta_c - away, 0.0F, 0.0F, 0.0F, 0.0F}, {theta_c + 1.0F});
  EXPECT_FALSE(moved.braking_next.linear_only);
  EXPECT_FLOAT_EQ(moved.w1, p.gains.k_i * p.i_max);  // far from it: the limit
  // A landing on the target hands over at rest: the curve stays.
  const ControlOutput landed = control_step(p, s, {theta_c, 0.0F, 0.0F, 0.0F, 0.0F}, {theta_c});
  EXPECT_FALSE(landed.braking_next.linear_only);
}

TEST(BrakingCurve, BelowTheCurveTheStageIsLeftToTheSpeedLimit) {
  const ParameterSet p = curve_set();
  const float e = 2.0F;
  const BrakingDemand d = braking_demand(p, e, 0.5F * curve_speed(p, e), 0.0F, {});
  EXPECT_FALSE(d.engaged);
  EXPECT_EQ(d.next.phase, BrakingPhase::Off);
  // Moving away from the target, or slower than a sample's braking stops: never.
  EXPECT_FALSE(braking_demand(p, e, -0.6F, 0.0F, {}).engaged);
  EXPECT_FALSE(braking_demand(p, 1e-3F, 0.003F, 0.0F, {}).engaged);
}

// The braking of whole samples: N - 1 at the deceleration d and the rest of the speed in the
// last (N = ceil(n / (d T_E))) covers (N - 1/2) n T_E - d T_E^2 N (N - 1) / 2 (5.88 summed
// sample by sample).
double sampled_distance(const ParameterSet& p, double n, double d) {
  const double T = p.T_E;
  const double N = std::ceil(n / (d * T));
  return (N - 0.5) * n * T - d * T * T * N * (N - 1.0) / 2.0;
}

TEST(BrakingCurve, OnTheCurveItDemandsTheSampledDecelerationThatStopsOnTheTarget) {
  const ParameterSet p = curve_set();
  for (const float direction : {1.0F, -1.0F}) {
    for (const float e : {2.0F, 0.05F, 0.011F}) {
      const float n = std::fmin(1.01F * curve_speed(p, e), p.n_max);
      const BrakingDemand d = braking_demand(p, direction * e, direction * n, 0.0F, {});
      ASSERT_TRUE(d.engaged) << direction << " " << e;
      EXPECT_EQ(d.next.phase, BrakingPhase::Braking);
      const double a = -direction * d.current * p.phi / p.T_m;  // (5.85)
      // It stops on the target, braking a little harder than the ideal characteristic's
      // n^2 / (2 T_theta e) (5.88): its distance is at most an eighth of a sample's braking
      // longer.
      const double ideal = n * n / (2.0 * p.T_theta * e);
      EXPECT_NEAR(sampled_distance(p, n, a), p.T_theta * e, 2e-6 * p.T_theta * e);
      EXPECT_GE(a, ideal * (1.0 - 1e-6));
      EXPECT_LE(n * n / (2.0 * ideal) - n * n / (2.0 * a), a * p.T_E * p.T_E / 8.0 + 1e-12);
    }
  }
}

// A current that follows its reference through the analog loop's slew (5.46): the axis from
// the speed n at the distance e, sample after sample, the currents given relative to i_hold
// and along the motion, and the last returning to i_hold. Exact kinematics in fine steps.
struct Landed {
  double n = 0.0, e = 0.0;
};

Landed follow(const ParameterSet& p, double current, std::initializer_list<double> references,
              double n, double e, double T_m) {
  const int fine = 20000;
  const double T = p.T_E, dt = T / fine, S = p.current_slew > 0.0F ? p.current_slew : 1e30;
  std::vector<double> schedule(references);
  schedule.push_back(0.0);  // back to i_hold
  for (const double target : schedule) {
    for (int k = 0; k < fine; ++k) {
      const double step = std::fmax(-S * dt, std::fmin(S * dt, target - current));
      const double before = current;
      current += step;
      const double a = p.phi * 0.5 * (before + current) / T_m;
      e -= (n * dt + 0.5 * a * dt * dt) / p.T_theta;
      n += a * dt;
    }
  }
  return {n, e};
}

TEST(BrakingCurve, ItLandsInTwoSamplesThroughTheCurrentsSlewAndHandsOverAtRest) {
  // The landing's two currents, from the current the analog loop holds now, through its rise
  // to each and its return to i_hold: at rest on the target within a thousandth of a count.
  for (const bool slew : {false, true}) {
    ParameterSet p = curve_set();
    if (!slew) {
      p.current_slew = 0.0F;  // the exact two-sample dead beat
    }
    for (const float i_hold : {0.0F, 0.1F, -0.25F}) {
      const float e = 3.0F / p.N_cap, n = 0.008F, now = -0.7F;
      BrakingState braking;
      braking.phase = BrakingPhase::Braking;
      braking.i_hold = i_hold;
      const BrakingDemand first = braking_demand(p, e, n, now, braking);
      ASSERT_TRUE(first.engaged);
      ASSERT_EQ(first.next.phase, BrakingPhase::Landing);
      const Landed end = follow(p, now - i_hold,
                                {first.current - i_hold, first.next.landing_current}, n, e, p.T_m);
      EXPECT_NEAR(end.n, 0.0, 1e-3 * speed_quantum(p)) << slew << " " << i_hold;
      EXPECT_NEAR(end.e * p.N_cap, 0.0, 1e-3) << slew << " " << i_hold;
      // The second sample applies the committed current whatever it reads; then the hand-over.
      const BrakingDemand second = braking_demand(p, 9.0F, 0.5F, 0.0F, first.next);
      EXPECT_TRUE(second.engaged);
      EXPECT_FLOAT_EQ(second.current, first.next.landing_current + i_hold);
      const BrakingDemand third = braking_demand(p, 0.0F, 0.0F, 0.0F, second.next);
      EXPECT_TRUE(third.hand_over);
      EXPECT_FALSE(third.engaged);
      EXPECT_EQ(third.next.phase, BrakingPhase::Off);
    }
  }
}

TEST(BrakingCurve, ALandingBeyondTheCurrentLimitStopsTheSpeedWithinIt) {
  // Too fast for two samples within the limit: the first at the limit, the second stops the
  // speed that leaves (the position is the linear loop's to mend).
  const ParameterSet p = curve_set();
  const float e = 2.0F / p.N_cap, n = 0.02F;
  BrakingState braking;
  braking.phase = BrakingPhase::Braking;
  const BrakingDemand first = braking_demand(p, e, n, -0.9F, braking);
  ASSERT_EQ(first.next.phase, BrakingPhase::Landing);
  EXPECT_FLOAT_EQ(first.current, -p.i_max);
  const Landed end = follow(p, -0.9, {first.current, first.next.landing_current}, n, e, p.T_m);
  EXPECT_NEAR(end.n, 0.0, 1e-3 * speed_quantum(p));
}

TEST(BrakingCurve, SampleBySampleTheBrakingKeepsItsDecelerationAndLandsOnTheTarget) {
  // From n_max, the stage's currents applied exactly (a current that follows at once): one
  // deceleration, within the braking current, from the first sample to the landing; at rest on
  // the target.
  ParameterSet p = curve_set();
  p.current_slew = 0.0F;
  double e = 10.0, n = p.n_max;  // the curve meets n_max 8.8 before the target
  BrakingState state;
  float first = 0.0F;
  int braking = 0;
  for (int k = 0; k < 400; ++k) {
    const BrakingDemand d =
        braking_demand(p, static_cast<float>(e), static_cast<float>(n), 0.0F, state);
    if (d.hand_over) {
      break;
    }
    const double current = d.engaged ? d.current : 0.0;  // cruising at n_max until it brakes
    if (d.engaged && d.next.phase == BrakingPhase::Braking &&
        state.phase != BrakingPhase::Landing) {
      first = braking == 0 ? d.current : first;
      EXPECT_NEAR(d.current, first, 2e-3F * std::fabs(first)) << k;
      ++braking;
    }
    EXPECT_LE(std::fabs(current), p.braking_current * (1.0 + 1e-4)) << k;
    const double a = p.phi * current / p.T_m;
    e -= (n * p.T_E + 0.5 * a * p.T_E * p.T_E) / p.T_theta;
    n += a * p.T_E;
    state = d.next;
  }
  EXPECT_GT(braking, 10);
  EXPECT_NEAR(e * p.N_cap, 0.0, 1e-2);
  EXPECT_NEAR(n, 0.0, 1e-2 * speed_quantum(p));
}

TEST(BrakingCurve, AcceleratingItBrakesASampleEarly) {
  // Below n_max the stage still accelerates at the current limit during the next sample: the
  // braking starts where that sample would carry the axis past the curve.
  const ParameterSet p = curve_set();
  const float e = 0.3F, n = 0.97F * curve_speed(p, e);
  ASSERT_LT(n, p.n_max);
  EXPECT_TRUE(braking_demand(p, e, n, 0.0F, {}).engaged);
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
  const BrakingDemand d = braking_demand(p, e - half_count, n, 0.0F, s.braking);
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
