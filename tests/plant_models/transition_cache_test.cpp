// Phi(h) and Psi(h) g from the cache advance the state as the exact series does; they are
// computed once per matrix and step and once per input level; and the propagator takes a
// cached step only where no event can occur.
#include "plant_models/transition_cache.hpp"

#include <gtest/gtest.h>

#include "plant_models/exact_propagation.hpp"
#include "plant_models/plant_parameters.hpp"
#include "plant_models/rigid_motor_plant.hpp"

namespace slimo::plant_models {
namespace {

AffineDynamics rigid_dynamics(double u) {
  RigidMotorPlant plant(*preset("rigid"), {});
  return plant.dynamics(u, 0.05);
}

void to_matrix(const StateMatrix& A, TransitionCache::Matrix& out) {
  for (int i = 0; i < A.rows(); ++i) {
    for (int j = 0; j < A.cols(); ++j) {
      out[i][j] = A(i, j);
    }
  }
}

StateVector start_state() {
  StateVector x(3);
  x << 0.4, 0.3, 2.0;
  return x;
}

TEST(TransitionCache, StepsAsTheExactSeriesAndComputesEachMatrixAndLevelOnce) {
  TransitionCache cache;
  TransitionCache::Matrix A = {};
  const AffineDynamics high = rigid_dynamics(1.0), low = rigid_dynamics(-1.0);
  to_matrix(high.A, A);
  ExactPropagator series;
  series.set_matrix(high.A);
  const double h = series.horizon();
  for (const AffineDynamics* d : {&high, &low, &high, &low}) {
    StateVector x = start_state();
    series.start(d->g, x, h);
    const StateVector expected = series.state_at(h);
    cache.step(cache.find(A, 3, h), d->g.data(), x.data());
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(x(i), expected(i), 1e-15 * (1.0 + std::abs(expected(i)))) << i;
    }
  }
  EXPECT_EQ(cache.matrices_computed(), 1);  // one matrix, one step length
  EXPECT_EQ(cache.levels_computed(), 2);    // the bridge's two voltages
  (void)cache.find(A, 3, 0.5 * h);          // another step length is another transition
  EXPECT_EQ(cache.matrices_computed(), 2);
}

TEST(TransitionCache, ThePropagatorStepsOnlyWhereNoEventCanOccur) {
  const AffineDynamics d = rigid_dynamics(1.0);
  ExactPropagator prop;
  prop.set_matrix(d.A);
  const double h = prop.horizon();
  LinearEvent current;  // i = threshold, rising
  current.a = StateRow::Zero(3);
  current.a(0) = 1.0;
  current.direction = +1;

  // Far from the threshold: a cached step, the same state as the series.
  current.b = -5.0;
  StateVector x = start_state();
  ASSERT_TRUE(prop.start_or_step(d.g, x, 10.0 * h, {current}));
  ExactPropagator reference;
  reference.start(d, start_state(), h);
  EXPECT_LT((x - reference.state_at(h)).norm(), 1e-14);

  // The threshold within reach: no step, the series is prepared and locates the event.
  const double reached = reference.state_at(0.5 * h)(0);
  current.b = -reached;
  x = start_state();
  EXPECT_FALSE(prop.start_or_step(d.g, x, 10.0 * h, {current}));
  EXPECT_EQ(x, start_state());
  const auto hit = prop.first_event({current}, h);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 0.5 * h, 1e-12);

  // Nor when the span ends within the horizon: the caller needs the state at its end.
  current.b = -5.0;
  EXPECT_FALSE(prop.start_or_step(d.g, x, 0.5 * h, {current}));
}

}  // namespace
}  // namespace slimo::plant_models
