// The two-mass SIL plant (thesis 6.48-6.50, 6.83) against the linear models of the design
// library, the relation (6.48f) it must keep, and its stick-slip events.
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "plant_models/linear_models.hpp"
#include "plant_models/two_mass_plant.hpp"

namespace slimo::plant_models {
namespace {

using P = TwoMassPlant;

PlantParameters two_mass() {
  return *preset("two-mass");
}

// m_t - (k_t (theta_M - theta_L) + alpha_t (n_M - n_L)): zero when (6.48f) holds.
double relation_6_48f(const PlantParameters& p, const StateVector& x) {
  return x(P::kMt) -
         (p.k_t * (x(P::kThetaM) - x(P::kThetaL)) + p.alpha_t() * (x(P::kNM) - x(P::kNL)));
}

// Propagates under constant u for `duration`, stopping at the first friction event.
double propagate(P& plant, double u, double duration) {
  ExactPropagator propagator;
  double t = 0.0;
  while (t < duration) {
    const AffineDynamics d = plant.dynamics(u, 0.0);
    std::vector<LinearEvent> events;
    plant.friction_events(0.0, 0, events);
    propagator.start(d, plant.state(), duration - t);
    const double h = std::min(duration - t, propagator.horizon());
    const auto hit = propagator.first_event(events, h);
    propagator.state_at(hit ? hit->t : h, plant.state());
    t += hit ? hit->t : h;
    if (hit) {
      plant.on_friction_event(hit->id, 0.0);
      return t;
    }
  }
  return t;
}

TEST(TwoMassPlant, FreeMotionIsTheModelOf_6_48_to_6_50) {
  const PlantParameters p = two_mass();
  const P plant(p, {}, {});
  const LinearModel m = electromechanical_model(p);  // i, m_t, n_M, n_L, theta_L
  const AffineDynamics d = plant.dynamics(1.0, 0.0);
  const int map[] = {P::kI, P::kMt, P::kNM, P::kNL, P::kThetaL};
  for (int r = 0; r < 5; ++r) {
    for (int c = 0; c < 5; ++c) {
      EXPECT_NEAR(d.A(map[r], map[c]), m.A(r, c), 1e-9 * (1.0 + std::abs(m.A(r, c))))
          << m.states[r] << " / " << m.states[c];
    }
    EXPECT_NEAR(d.g(map[r]), m.b(r), 1e-9 * (1.0 + std::abs(m.b(r))));
  }
  EXPECT_DOUBLE_EQ(d.A(P::kThetaM, P::kNM), 1.0 / p.T_theta);  // (6.48d)
}

TEST(TwoMassPlant, BlockedLoadFollows_6_83) {
  const PlantParameters p = two_mass();
  const P plant(p, {0.0, 0.5, 0.5}, {});  // at rest, no torque: stuck
  ASSERT_TRUE(plant.load_stuck());
  const AffineDynamics d = plant.dynamics(0.0, 0.0);
  EXPECT_TRUE(d.A.row(P::kNL).isZero());      // (6.82)
  EXPECT_TRUE(d.A.row(P::kThetaL).isZero());  // (6.83d)
  const double a = p.alpha_t();
  EXPECT_NEAR(d.A(P::kMt, P::kNM), p.k_t / p.T_theta, 1e-9);  // (6.83a), physical alpha_t
  EXPECT_NEAR(d.A(P::kMt, P::kI), a * p.phi / p.T_M, 1e-12);
  EXPECT_NEAR(d.A(P::kMt, P::kMt), -a / p.T_M, 1e-12);
  EXPECT_NEAR(d.A(P::kMt, P::kNL), 0.0, 1e-12);
}

TEST(TwoMassPlant, StictionHoldsUntilTheTransmittedTorqueReachesIt) {
  const PlantParameters p = two_mass();
  P plant(p, {0.0, 0.08, 0.1}, {});
  ASSERT_TRUE(plant.load_stuck());
  const double t = propagate(plant, 0.2, 0.1);  // the motor winds the screw up
  EXPECT_LT(t, 0.1);
  EXPECT_FALSE(plant.load_stuck());
  EXPECT_NEAR(plant.transmitted_torque(), 0.1, 1e-9);  // broke loose at m_t = m_s
  EXPECT_EQ(plant.state()(P::kThetaL), 0.0);           // the load had not moved
  EXPECT_NEAR(relation_6_48f(p, plant.state()), 0.0, 1e-12);
  EXPECT_EQ(plant.load_stick_slip_transitions(), 1);
}

// A load torque step beyond the stiction breaks the stuck load loose at once: a transition
// too, as one reached by an event; the structure at rest is none.
TEST(TwoMassPlant, ALoadTorqueStepBreakingTheLoadLooseIsATransition) {
  P plant(two_mass(), {0.0, 0.08, 0.1}, {});
  ASSERT_TRUE(plant.load_stuck());
  EXPECT_EQ(plant.load_stick_slip_transitions(), 0);
  plant.settle_friction(0.05);  // within the stiction: held
  EXPECT_TRUE(plant.load_stuck());
  plant.settle_friction(0.5);
  EXPECT_FALSE(plant.load_stuck());
  EXPECT_EQ(plant.load_stick_slip_transitions(), 1);
}

TEST(TwoMassPlant, TransmittedTorqueKeeps_6_48f_ThroughStickAndSlip) {
  const PlantParameters p = two_mass();
  P plant(p, {0.01, 0.05, 0.08}, {0.0, 0.01, 0.01});
  for (const double u : {0.3, -0.3, 0.3, -0.3}) {
    propagate(plant, u, 0.05);
    EXPECT_NEAR(relation_6_48f(p, plant.state()), 0.0, 1e-9) << u;
  }
  EXPECT_GE(plant.load_stick_slip_transitions(), 1);
}

TEST(SwitchedPlant, AStateSpacePlantHasNoPhysicalModel) {
  PlantParameters p = two_mass();
  p.kind = PlantKind::StateSpace;
  EXPECT_THROW((void)make_switched_plant(p, {}, {}), std::invalid_argument);
  p.kind = PlantKind::TwoMass;
  EXPECT_EQ(make_switched_plant(p, {}, {})->state().size(), 6);
}

}  // namespace
}  // namespace slimo::plant_models
