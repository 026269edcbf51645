// The rigid DC-motor drive as a piecewise-affine plant (thesis 5.2, eq. 5.47-5.49), with a
// resistant torque, viscous friction and Coulomb friction with stiction.
//
//   di/dt = -i/T_a - phi n/(r_a T_a) + u/(r_a T_a)
//   dn/dt = (phi i - m_r - k_v n - m_c sign(n)) / T_m
//   dtheta/dt = n / T_theta
//
// Stiction is a change of structure, not a stiff approximation: when n reaches 0 and
// |phi i - m_r| <= m_s the motor sticks (dn/dt = 0, n = 0) until |phi i - m_r| reaches m_s,
// each transition located as an event on the exact trajectory.
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "plant_models/exact_propagation.hpp"
#include "plant_models/plant_parameters.hpp"

namespace slimo::plant_models {

struct Friction {
  double viscous = 0.0;   // k_v: per-unit torque per per-unit speed
  double coulomb = 0.0;   // m_c: per-unit torque while moving
  double stiction = 0.0;  // m_s >= m_c: per-unit torque that breaks the motor loose
  [[nodiscard]] bool dry() const { return coulomb > 0.0 || stiction > 0.0; }
};

class RigidMotorPlant {
 public:
  static constexpr int kI = 0, kN = 1, kTheta = 2;

  RigidMotorPlant(const PlantParameters& p, const Friction& friction);

  [[nodiscard]] const StateVector& state() const { return x_; }
  StateVector& state() { return x_; }
  [[nodiscard]] bool stuck() const { return stuck_; }

  // The dynamics under a constant bridge voltage u and resistant torque m_r.
  [[nodiscard]] AffineDynamics dynamics(double u, double m_r) const;
  // d i/dt = rows(i) of A x + g, solved for u with di/dt = 0 (sliding, i held): u_eq.
  [[nodiscard]] StateRow current_row() const;  // di/dt = current_row x + b_u u
  [[nodiscard]] double current_input_gain() const { return 1.0 / (p_.r_a * p_.T_a); }

  // Events of the friction structure, ids from `first_id`: 0 n crosses zero, 1 and 2 breakaway.
  void friction_events(double m_r, int first_id, std::vector<LinearEvent>& out) const;
  // Applies the transition of friction event `which` (0, 1 or 2) at the present state.
  void on_friction_event(int which, double m_r);
  // Decides the friction structure at the present state (start, torque steps).
  void settle_friction(double m_r);

  [[nodiscard]] const PlantParameters& parameters() const { return p_; }

 private:
  [[nodiscard]] double net_torque(double m_r) const { return p_.phi * x_(kI) - m_r; }
  PlantParameters p_;
  Friction f_;
  StateVector x_ = StateVector::Zero(3);
  bool stuck_ = false;
  double friction_sign_ = 0.0;  // sign(n) while moving with dry friction
};

}  // namespace slimo::plant_models
