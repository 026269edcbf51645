#include "design/time_optimal_bound.hpp"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "design/design_error.hpp"

namespace slimo::design {
namespace {

BoundRequest bench(double step = 25.0) {
  BoundRequest r;
  r.plant = plant_models::preset("rigid").value();
  r.step = step;
  r.i_max = 1.0;
  r.n_max = 0.6;
  return r;
}

// The current's rise made instantaneous: the trapezoid or triangle of (5.85-5.88).
BoundRequest without_rise(BoundRequest r) {
  r.plant.T_a = 1e-9;
  return r;
}

// (5.85-5.88) with m = m_r along the step + m_c: the trapezoid when n_max is reached, else
// the triangle whose peak speed brakes to rest on the target.
double closed_form(const BoundRequest& r) {
  const auto& p = r.plant;
  const double m = (r.step > 0 ? 1.0 : -1.0) * r.load_torque + r.coulomb;
  const double up = p.T_m / (p.phi * r.i_max - m), down = p.T_m / (p.phi * r.i_max + m);
  const double L = std::abs(r.step);
  const double n_peak = std::sqrt(2.0 * p.T_theta * L / (up + down));  // (5.88) both ways
  if (n_peak <= *r.n_max) {
    return n_peak * (up + down);
  }
  const double n = *r.n_max;
  return L * p.T_theta / n + n / 2.0 * (up + down);
}

TEST(TimeOptimalBound, IsTheTrapezoidOf5_88WhenTheCurrentRisesAtOnce) {
  for (const double step : {25.0, -25.0, 100.0, 12.0}) {
    for (const double load : {0.0, 0.3, -0.3}) {
      BoundRequest r = without_rise(bench(step));
      r.load_torque = load;
      EXPECT_NEAR(time_optimal_bound(r).time_s, closed_form(r), 1e-6) << step << " " << load;
    }
  }
}

TEST(TimeOptimalBound, IsTheTriangleWhenTheStepIsTooShortForTheSpeedLimit) {
  for (const double step : {0.5, 1.0, 5.0}) {
    BoundRequest r = without_rise(bench(step));
    r.coulomb = 0.05;
    const TimeOptimalBound b = time_optimal_bound(r);
    EXPECT_NEAR(b.time_s, closed_form(r), 1e-6) << step;
    EXPECT_LT(b.peak_speed, *r.n_max) << step;
  }
}

TEST(TimeOptimalBound, TheCurrentsRiseAddsAboutTheTwoRiseTimesOf5_46) {
  const BoundRequest r = bench();
  const double with_rise = time_optimal_bound(r).time_s;
  const double ideal = closed_form(r);
  // (5.46): t_hg = i r_a T_a / u_max per unit of current change, 0.81 ms from 0 to i_max;
  // the reversal (2 i_max, helped by the back-EMF) and the start lose about one t_hg each.
  const double t_hg = r.i_max * r.plant.r_a * r.plant.T_a / r.plant.u_max;
  EXPECT_GT(with_rise - ideal, 0.5 * t_hg);
  EXPECT_LT(with_rise - ideal, 3.0 * t_hg);
  EXPECT_NEAR(with_rise, 0.4305, 1e-3);  // the "about 0.43 s" for the bench
}

TEST(TimeOptimalBound, TheProfileStaysInItsLimitsAndStopsOnTheTarget) {
  for (const double step : {25.0, -3.0}) {
    BoundRequest r = bench(step);
    r.load_torque = 0.2;
    const auto profile = time_optimal_profile(r, 1e-4);
    ASSERT_GT(profile.size(), 100U);
    for (const auto& s : profile) {
      EXPECT_LE(std::abs(s.i), r.i_max + 1e-9) << s.t;
      EXPECT_LE(std::abs(s.n), *r.n_max + 1e-9) << s.t;
      EXPECT_GE(s.theta * step, -1e-12) << s.t;  // never behind the start
    }
    EXPECT_NEAR(profile.back().theta, step, 1e-9);
    EXPECT_NEAR(profile.back().n, 0.0, 1e-12);
    EXPECT_NEAR(profile.back().t, time_optimal_bound(r).time_s, 1e-12);
    EXPECT_TRUE(std::is_sorted(profile.begin(), profile.end(),
                               [](const auto& a, const auto& b) { return a.t < b.t; }));
  }
}

TEST(TimeOptimalBound, ALoadThatResistsTheMoveSlowsItAndOneThatHelpsItIsMirrored) {
  BoundRequest up = bench(25.0), down = bench(-25.0);
  up.load_torque = 0.3;
  down.load_torque = -0.3;
  EXPECT_NEAR(time_optimal_bound(up).time_s, time_optimal_bound(down).time_s, 1e-9);
  EXPECT_GT(time_optimal_bound(up).time_s, time_optimal_bound(bench()).time_s);
}

TEST(TimeOptimalBound, WithoutASpeedLimitTheBridgesVoltageBoundsTheSpeed) {
  BoundRequest r = bench(100.0);
  r.n_max.reset();
  const TimeOptimalBound b = time_optimal_bound(r);
  EXPECT_LT(b.peak_speed, r.plant.u_max / r.plant.phi);
  EXPECT_GT(b.peak_speed, 0.6);
  EXPECT_LT(b.time_s, time_optimal_bound(bench(100.0)).time_s);
}

TEST(TimeOptimalBound, TheTwoMassAxisHasTheBoundOfItsRigidEquivalent) {
  BoundRequest r = bench(0.05);
  r.plant = plant_models::preset("two-mass").value();
  BoundRequest rigid = r;
  rigid.plant.kind = plant_models::PlantKind::Rigid;
  rigid.plant.T_m = r.plant.T_M + r.plant.T_L;
  const TimeOptimalBound b = time_optimal_bound(r);
  EXPECT_TRUE(b.rigid_equivalent);
  EXPECT_FALSE(time_optimal_bound(rigid).rigid_equivalent);
  EXPECT_DOUBLE_EQ(b.time_s, time_optimal_bound(rigid).time_s);
}

TEST(TimeOptimalBound, AnImpossibleMoveSaysWhy) {
  const auto message = [](const BoundRequest& r) {
    try {
      (void)time_optimal_bound(r);
    } catch (const DesignError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  BoundRequest r = bench();
  r.load_torque = 1.2;
  EXPECT_NE(message(r).find("exceeds what the current limit"), std::string::npos) << message(r);
  r = bench();
  r.load_torque = 0.8;
  r.coulomb = 0.3;
  EXPECT_NE(message(r).find("no torque to accelerate"), std::string::npos) << message(r);
  EXPECT_NE(message(bench(0.0)).find("must be finite and not 0"), std::string::npos);
  EXPECT_NE(message(bench(std::nan(""))).find("must be finite"), std::string::npos);
  r = bench();
  r.plant.u_max = 0.02;
  EXPECT_NE(message(r).find("cannot drive"), std::string::npos) << message(r);
}

}  // namespace
}  // namespace slimo::design
