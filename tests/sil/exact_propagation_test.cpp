// The plant path integrates exactly: against a very fine fixed-step RK4 reference, the exact
// propagation with its events agrees to the reference's own accuracy.
#include "plant_models/exact_propagation.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "plant_models/plant_parameters.hpp"
#include "plant_models/rigid_motor_plant.hpp"
#include "plant_models/two_mass_plant.hpp"
#include "sil/continuous_simulation.hpp"
#include "sil/hysteresis_current_loop.hpp"
#include "sil/simulation_types.hpp"
#include "tests/support/enum_names_check.hpp"

namespace slimo {
namespace {

using plant_models::AffineDynamics;
using plant_models::StateVector;

// Fine RK4 of dx/dt = A x + g over [0, t] (the reference, not used by the product).
StateVector rk4(const AffineDynamics& d, StateVector x, double t, int steps) {
  const double h = t / steps;
  for (int k = 0; k < steps; ++k) {
    const StateVector k1 = d.A * x + d.g;
    const StateVector k2 = d.A * (x + 0.5 * h * k1) + d.g;
    const StateVector k3 = d.A * (x + 0.5 * h * k2) + d.g;
    const StateVector k4 = d.A * (x + h * k3) + d.g;
    x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}

TEST(ExactPropagation, MatchesFineRk4OnTheRigidPlant) {
  const auto p = *plant_models::preset("rigid");
  plant_models::RigidMotorPlant plant(p, {});
  const AffineDynamics d = plant.dynamics(1.0, 0.2);
  StateVector x0(3);
  x0 << 0.3, 0.05, 1.0;
  plant_models::ExactPropagator prop;
  prop.start(d, x0, 1e-4);
  const double h = std::min(1e-4, prop.horizon());
  const StateVector exact = prop.state_at(h);
  const StateVector reference = rk4(d, x0, h, 20000);
  EXPECT_LT((exact - reference).norm(), 1e-13);
}

// The per-unit two-mass axis mixes rates of very different size (k_t / T_theta, 1/(r_a T_a),
// 1/T_M): balanced by powers of two, the horizon of one series is several times the
// unbalanced 1 / (4 ||A||_inf), and the state over that longer span is still the exact one.
TEST(ExactPropagation, BalancingLengthensTheHorizonAndKeepsTheTrajectory) {
  const auto p = *plant_models::preset("two-mass");
  plant_models::TwoMassPlant plant(p, {}, {});
  const AffineDynamics d = plant.dynamics(1.0, 0.0);
  const double unbalanced = 0.25 / d.A.cwiseAbs().rowwise().sum().maxCoeff();
  StateVector x0(6);
  x0 << 0.4, 0.1, 0.02, 0.01, 0.3, 0.29;
  plant_models::ExactPropagator prop;
  prop.start(d, x0, 1.0);
  EXPECT_GT(prop.horizon(), 3.0 * unbalanced);
  const StateVector exact = prop.state_at(prop.horizon());
  const StateVector reference = rk4(d, x0, prop.horizon(), 20000);
  EXPECT_LT((exact - reference).lpNorm<Eigen::Infinity>(), 1e-12);
}

TEST(ExactPropagation, LocatesACrossingToBetterThanANanosecond) {
  // di/dt under u_max: the current reaches a threshold; compare the located time with the
  // fine RK4 trajectory interpolated at the crossing.
  const auto p = *plant_models::preset("rigid");
  plant_models::RigidMotorPlant plant(p, {});
  const AffineDynamics d = plant.dynamics(1.0, 0.0);
  StateVector x0 = StateVector::Zero(3);
  plant_models::ExactPropagator prop;
  prop.start(d, x0, 1.0);
  plant_models::LinearEvent e;
  e.a = plant_models::StateRow::Zero(3);
  e.a(0) = 1.0;
  e.b = -0.1;  // i = 0.1
  e.direction = +1;
  const auto hit = prop.first_event({e}, prop.horizon());
  ASSERT_TRUE(hit);
  // i(t) near 0: t ~ 0.1 r_a T_a; check by bisection on the RK4 reference.
  double lo = 0.0, hi = hit->t * 2;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (rk4(d, x0, mid, 4000)(0) < 0.1 ? lo : hi) = mid;
  }
  EXPECT_NEAR(hit->t, 0.5 * (lo + hi), 1e-9);
  EXPECT_GE(prop.state_at(hit->t)(0), 0.1);  // the event has happened at the returned time
}

TEST(ExactPropagation, LocatesClosedFormCrossingsToAPicosecond) {
  // dx/dt = (x_inf - x) / tau on each of three states: x_1 reaches a threshold at
  // t* = tau ln((x_inf - x0) / (x_inf - threshold)). Thresholds from barely past the start
  // to near the end of the horizon, slow and strongly curved trajectories (||A|| t up to
  // 1/4): the located time is within the 1e-12 s tolerance and past the crossing.
  for (const double tau : {1e-4, 1e-3, 0.1}) {
    AffineDynamics d{plant_models::StateMatrix::Zero(3, 3), StateVector::Zero(3)};
    const double x_inf = 2.0;
    d.A(0, 0) = -1.0 / tau;
    d.A(1, 1) = -0.5 / tau;
    d.A(2, 2) = -0.25 / tau;
    d.g << x_inf / tau, 0.3 / tau, -0.1 / tau;
    StateVector x0(3);
    x0 << 0.5, 1.0, -1.0;
    plant_models::ExactPropagator prop;
    prop.start(d, x0, 1.0);
    const double h = prop.horizon();
    for (const double fraction : {1e-6, 0.01, 0.3, 0.7, 0.99}) {
      const double t_star = fraction * h;
      const double threshold = x_inf - (x_inf - x0(0)) * std::exp(-t_star / tau);
      plant_models::LinearEvent e;
      e.a = plant_models::StateRow::Zero(3);
      e.a(0) = 1.0;
      e.b = -threshold;
      e.direction = +1;
      const auto hit = prop.first_event({e}, h);
      ASSERT_TRUE(hit) << tau << " " << fraction;
      EXPECT_NEAR(hit->t, t_star, 1e-12) << tau << " " << fraction;
      EXPECT_GE(prop.state_at(hit->t)(0), threshold) << tau << " " << fraction;
    }
  }
}

// The rigid drive's pattern (theta's column zero, 5.47-5.49) with a closed form: the current
// and the speed relax with their own time constants, theta integrates the speed.
struct RelaxingDrive {
  double tau = 1e-3, i_inf = 2.0, n_inf = 0.3, k_theta = 0.5;
  [[nodiscard]] AffineDynamics dynamics() const {
    AffineDynamics d{plant_models::StateMatrix::Zero(3, 3), StateVector::Zero(3)};
    d.A(0, 0) = -1.0 / tau;
    d.A(1, 1) = -0.5 / tau;
    d.A(2, 1) = k_theta;
    d.g << i_inf / tau, 0.5 * n_inf / tau, 0.0;
    return d;
  }
  [[nodiscard]] StateVector at(const StateVector& x0, double t) const {
    const double slow = std::exp(-0.5 * t / tau);
    StateVector x(3);
    x << i_inf + (x0(0) - i_inf) * std::exp(-t / tau), n_inf + (x0(1) - n_inf) * slow,
        x0(2) + k_theta * (n_inf * t + (x0(1) - n_inf) * 2.0 * tau * (1.0 - slow));
    return x;
  }
};

// advance() takes its own path for the comparator flip (the rigid pattern, one event on the
// current): rising and falling crossings from barely past the start to near the end of the
// horizon are located within the 1e-12 s tolerance and past the crossing, the state there is
// the closed form's, a crossing beyond the span leaves the state at its end, and the general
// path (the same event beside one that never fires) gives the same passes.
TEST(ExactPropagation, TheComparatorFlipsPathIsExactAndAgreesWithTheGeneralOne) {
  for (const double tau : {1e-4, 1e-3, 0.1}) {
    const RelaxingDrive drive{tau};
    const AffineDynamics d = drive.dynamics();
    for (const double i0 : {0.5, 3.0}) {  // rising to i_inf = 2, or falling
      StateVector x0(3);
      x0 << i0, 1.0, -1.0;
      plant_models::ExactPropagator prop;
      prop.set_matrix(d.A);
      const double h = prop.horizon();
      for (const double fraction : {1e-6, 0.01, 0.3, 0.7, 0.99, 1.5}) {
        const double t_star = fraction * h;
        const double threshold = drive.at(x0, t_star)(0);
        plant_models::LinearEvent e;
        e.a = plant_models::StateRow::Zero(3);
        e.a(0) = 1.0;
        e.b = -threshold;
        e.direction = i0 < drive.i_inf ? +1 : -1;
        e.id = 7;
        plant_models::LinearEvent never = e;
        never.b = -1e6;
        never.id = 8;
        StateVector x = x0, general = x0;
        const long flips = prop.flip_passes();
        const auto pass = prop.advance(d.g, x, h, {e});
        EXPECT_EQ(prop.flip_passes(), flips + 1);
        const auto reference = prop.advance(d.g, general, h, {e, never});
        EXPECT_EQ(prop.flip_passes(), flips + 1);  // two events: the general path
        using End = plant_models::ExactPropagator::Pass::End;
        const std::string where =
            std::to_string(tau) + " " + std::to_string(i0) + " " + std::to_string(fraction);
        EXPECT_EQ(pass.end, reference.end) << where;
        EXPECT_NEAR(pass.t, reference.t, 1e-12) << where;
        const StateVector expected = drive.at(x0, pass.t);
        EXPECT_LT((x - expected).lpNorm<Eigen::Infinity>(), 1e-13) << where;
        if (fraction > 1.0) {
          EXPECT_EQ(pass.end, End::Span) << where;
          EXPECT_EQ(pass.t, h) << where;
          continue;
        }
        ASSERT_EQ(pass.end, End::Event) << where;
        EXPECT_EQ(pass.id, 7);
        EXPECT_NEAR(pass.t, t_star, 1e-12) << where;
        EXPECT_GE(e.direction * (x(0) - threshold), 0.0) << where;  // the crossing has happened
      }
    }
  }
}

// Speed control of the rigid bench (5.4.6) in continuous-real.
sil::ContinuousSetup speed_control(double n_c, double duration) {
  sil::ContinuousSetup s;
  s.plant = *plant_models::preset("rigid");
  s.speed_control = true;
  s.integrator = false;
  s.k_n = 44.48;
  s.k_w = 44.48;
  s.setpoints = {{0.0, n_c}};
  s.duration = duration;
  s.loop.kind = sil::CurrentLoopKind::Real;
  s.recording.keep_trace = true;  // the rows and the switching times are compared
  return s;
}

TEST(ExactPropagation, ARunDoesNotDependOnHowItsIntervalsAreCut) {
  // A continuous-real run has hundreds of events. Cutting its intervals at extra instants
  // (negligible torque steps) must not change the end state: there is no step-size error.
  sil::ContinuousSetup s = speed_control(0.02, 0.05);
  const auto plain = sil::run_continuous(s);
  for (int k = 1; k < 40; ++k) {
    s.resistant_torque.push_back({0.05 * k / 40.0 + 1.3e-5, k % 2 == 0 ? 0.0 : 1e-300});
  }
  const auto cut = sil::run_continuous(s);
  EXPECT_GT(plain.switching_times.size(), 100u);
  EXPECT_EQ(plain.switching_times.size(), cut.switching_times.size());
  // What remains is the event location (switching instants agree to ~1e-11 s, far inside
  // the 1 ns required): ~1e-10 relative on n and theta (tested to 1e-9), and on i, which the bridge
  // moves at ~2500 /s, a few 1e-8.
  EXPECT_NEAR(plain.trace.back().n, cut.trace.back().n, 1e-9 * 0.02);
  EXPECT_NEAR(plain.trace.back().i, cut.trace.back().i, 5e-8);
  EXPECT_NEAR(plain.trace.back().theta, cut.trace.back().theta, 1e-9 * 0.14);
}

TEST(HysteresisCurrentLoop, SwitchingFrequencyFollowsEquation_1_76) {
  // Speed control at n = 0.5 (u_eq = phi n + r_a i): the measured frequency in steady state
  // against f_c = k^T b / (2 Delta_sh) (u_max - u_eq)(u_eq - u_min) / (u_max - u_min).
  const auto p = *plant_models::preset("rigid");
  sil::ContinuousSetup s = speed_control(0.5, 0.4);
  s.i_max = 5.0;
  const auto r = sil::run_continuous(s);
  int transitions = 0;
  for (const double t : r.switching_times) {
    transitions += t > 0.3 ? 1 : 0;
  }
  const double measured = transitions / 2.0 / 0.1;
  const double u_eq = p.phi * r.trace.back().n + p.r_a * r.trace.back().i;
  const double kb = 1.0 / (p.r_a * p.T_a);
  const double expected = kb / (2 * p.delta_sh) * (1 - u_eq) * (u_eq + 1) / 2;  // (1.76)
  EXPECT_NEAR(measured / expected, 1.0, 0.10) << measured << " vs " << expected;
}

TEST(RigidMotorPlant, StictionHoldsThenBreaksLoose) {
  auto p = *plant_models::preset("rigid");
  plant_models::RigidMotorPlant plant(p, {0.0, 0.05, 0.1});
  plant.settle_friction(0.0);
  EXPECT_TRUE(plant.stuck());
  plant.state()(0) = 0.09;  // torque below the stiction
  plant.settle_friction(0.0);
  EXPECT_TRUE(plant.stuck());
  const AffineDynamics held = plant.dynamics(1.0, 0.0);
  EXPECT_TRUE(held.A.row(1).isZero());  // n stays 0
  std::vector<plant_models::LinearEvent> events;
  plant.friction_events(0.0, 0, events);
  ASSERT_EQ(events.size(), 2u);  // breakaway in either direction
  plant.state()(0) = 0.11;
  plant.on_friction_event(1, 0.0);
  EXPECT_FALSE(plant.stuck());
}

TEST(SimulationMode, NamesRoundTrip) {
  testing::expect_round_trip<sil::SimulationMode>();
  EXPECT_EQ(name_of(sil::SimulationMode::HybridPwm), "hybrid-pwm");
}

}  // namespace
}  // namespace slimo
