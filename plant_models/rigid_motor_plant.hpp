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

#include "plant_models/switched_plant.hpp"

namespace slimo::plant_models {

class RigidMotorPlant final : public SwitchedPlant {
 public:
  static constexpr int kN = 1, kTheta = 2;

  RigidMotorPlant(const PlantParameters& p, const Friction& friction);

  [[nodiscard]] bool stuck() const { return load_stuck(); }
  [[nodiscard]] AffineDynamics dynamics(double u, double m_r) const override;
  [[nodiscard]] SensedMotion motion() const override;

 private:
  [[nodiscard]] DrivingTorque driving_torque(int k, double m_r) const override;
};

}  // namespace slimo::plant_models
