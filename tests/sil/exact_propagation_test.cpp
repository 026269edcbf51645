// The plant path integrates exactly: against a very fine fixed-step RK4 reference, the exact
// propagation with its events agrees to the reference's own accuracy.
#include "plant_models/exact_propagation.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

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

// Closed forms inside the lean kernels' patterns: states that relax at their own rates
// (lambda_j, to x_inf,j) and positions that integrate one of them (theta' = k n). The rigid
// drive's pattern (i, n, theta; theta's column zero, 5.47-5.49) and the two-mass axis' (i, m_t,
// n_M, n_L, theta_M, theta_L; 6.48-6.50) both hold such a system.
struct Relaxing {
  std::vector<double> rate, target;             // of the relaxing states 0 ... r-1
  std::vector<std::pair<int, int>> integrates;  // (position, the relaxing state it integrates)
  double k = 0.5;
  [[nodiscard]] int size() const { return static_cast<int>(rate.size() + integrates.size()); }
  [[nodiscard]] AffineDynamics dynamics() const {
    AffineDynamics d{plant_models::StateMatrix::Zero(size(), size()), StateVector::Zero(size())};
    for (std::size_t j = 0; j < rate.size(); ++j) {
      d.A(static_cast<int>(j), static_cast<int>(j)) = -rate[j];
      d.g(static_cast<int>(j)) = rate[j] * target[j];
    }
    for (const auto& [position, state] : integrates) {
      d.A(position, state) = k;
    }
    return d;
  }
  [[nodiscard]] StateVector at(const StateVector& x0, double t) const {
    StateVector x = x0;
    for (std::size_t j = 0; j < rate.size(); ++j) {
      const int i = static_cast<int>(j);
      x(i) = target[j] + (x0(i) - target[j]) * std::exp(-rate[j] * t);
    }
    for (const auto& [position, state] : integrates) {
      const auto j = static_cast<std::size_t>(state);
      x(position) =
          x0(position) +
          k * (target[j] * t + (x0(state) - target[j]) * (1.0 - std::exp(-rate[j] * t)) / rate[j]);
    }
    return x;
  }
};

Relaxing rigid_pattern(double tau) {
  return {{1.0 / tau, 0.5 / tau}, {2.0, 0.3}, {{2, 1}}};
}
Relaxing two_mass_pattern(double tau) {
  return {{1.0 / tau, 0.7 / tau, 0.5 / tau, 0.3 / tau}, {2.0, -0.4, 0.3, -0.6}, {{4, 2}, {5, 3}}};
}

plant_models::LinearEvent threshold_event(int size, int state, double threshold, int direction,
                                          int id) {
  plant_models::LinearEvent e;
  e.a = plant_models::StateRow::Zero(size);
  e.a(state) = 1.0;
  e.b = -threshold;
  e.direction = direction;
  e.id = id;
  return e;
}

// advance() takes a lean path for the rigid drive's and the two-mass axis' kernels: rising and
// falling crossings, of the current and of a second state, from barely past the start to near
// the end of the horizon, are located within the 1e-12 s tolerance and past the crossing, the
// earliest of two ends the pass, the state there is the closed form's, a crossing beyond the
// span leaves the state at its end, and the general path (start, first_event, state_at) gives
// the same passes.
TEST(ExactPropagation, TheLeanPathIsExactAndAgreesWithTheGeneralOne) {
  using End = plant_models::ExactPropagator::Pass::End;
  for (const double tau : {1e-4, 1e-3, 0.1}) {
    for (const Relaxing& system : {rigid_pattern(tau), two_mass_pattern(tau)}) {
      const AffineDynamics d = system.dynamics();
      const int n = system.size();
      const int second = n == 3 ? 1 : 3;    // the speed (rigid) or the load's speed (two-mass)
      for (const double i0 : {0.5, 3.0}) {  // rising to the target 2, or falling
        StateVector x0 = StateVector::Zero(n);
        x0(0) = i0;
        x0(second) = 1.0;  // falling to its target
        x0(n - 1) = -1.0;
        plant_models::ExactPropagator prop;
        prop.set_matrix(d.A);
        const double h = prop.horizon();
        for (const double fraction : {1e-6, 0.01, 0.3, 0.7, 0.99, 1.5}) {
          for (const double other : {0.5, 2.0}) {  // the second event's time, in fractions
            const double t_star = fraction * h, t_other = other * h;
            const auto e =
                threshold_event(n, 0, system.at(x0, t_star)(0), i0 < system.target[0] ? +1 : -1, 7);
            const auto e2 = threshold_event(n, second, system.at(x0, t_other)(second), -1, 8);
            StateVector x = x0;
            const long lean = prop.lean_passes();
            const auto pass = prop.advance(d.g, x, h, {e, e2});
            EXPECT_EQ(prop.lean_passes(), lean + 1);
            plant_models::ExactPropagator general;
            general.start(d, x0, h);
            const auto hit = general.first_event({e, e2}, h);
            const std::string where = std::to_string(tau) + " " + std::to_string(n) + " " +
                                      std::to_string(i0) + " " + std::to_string(fraction) + " " +
                                      std::to_string(other);
            ASSERT_EQ(pass.end == End::Event, hit.has_value()) << where;
            EXPECT_NEAR(pass.t, hit ? hit->t : h, 1e-12) << where;
            EXPECT_LT((x - general.state_at(pass.t)).lpNorm<Eigen::Infinity>(), 1e-13) << where;
            EXPECT_LT((x - system.at(x0, pass.t)).lpNorm<Eigen::Infinity>(), 1e-13) << where;
            const double first = std::min(t_star, t_other);
            if (first > h) {
              EXPECT_EQ(pass.end, End::Span) << where;
              EXPECT_EQ(pass.t, h) << where;
              continue;
            }
            ASSERT_EQ(pass.end, End::Event) << where;
            EXPECT_EQ(pass.id, t_star < t_other ? 7 : 8) << where;
            EXPECT_EQ(hit->id, pass.id) << where;
            EXPECT_NEAR(pass.t, first, 1e-12) << where;
            const auto& fired = t_star < t_other ? e : e2;
            EXPECT_GE(fired.direction * (fired.a.dot(x) + fired.b), 0.0) << where;  // crossed
          }
        }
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
