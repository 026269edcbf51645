#include "plant_models/two_mass_plant.hpp"

namespace slimo::plant_models {

TwoMassPlant::TwoMassPlant(const PlantParameters& p, const Friction& load_friction,
                           const Friction& motor_friction)
    : SwitchedPlant(p, 6), alpha_t_(p.alpha_t()) {
  add_body(load_friction, kNL);
  add_body(motor_friction, kNM);
  start_at_rest();
}

AffineDynamics TwoMassPlant::dynamics(double u, double m_r) const {
  AffineDynamics d = armature_dynamics(u, kNM);  // (6.50)
  const DryFriction& motor = body(kMotor);
  if (!motor.stuck()) {  // (6.48b) with m_e = phi i (6.49), (6.48d)
    d.A(kNM, kI) = p_.phi / p_.T_M;
    d.A(kNM, kMt) = -1.0 / p_.T_M;
    d.A(kNM, kNM) = -motor.viscous() / p_.T_M;
    d.g(kNM) = -motor.coulomb_torque() / p_.T_M;
    d.A(kThetaM, kNM) = 1.0 / p_.T_theta;
  }
  const DryFriction& load = body(kLoad);
  if (!load.stuck()) {  // (6.48c), (6.48e); blocked: n_L = 0, dn_L/dt = 0 (6.82, 6.83d)
    d.A(kNL, kMt) = 1.0 / p_.T_L;
    d.A(kNL, kNL) = -load.viscous() / p_.T_L;
    d.g(kNL) = -(m_r + load.coulomb_torque()) / p_.T_L;
    d.A(kThetaL, kNL) = 1.0 / p_.T_theta;
  }
  // dm_t/dt from (6.48f): equal to (6.48a) in free motion, to (6.83a) with the load blocked.
  d.A.row(kMt) =
      alpha_t_ * (d.A.row(kNM) - d.A.row(kNL)) + p_.k_t * (d.A.row(kThetaM) - d.A.row(kThetaL));
  d.g(kMt) = alpha_t_ * (d.g(kNM) - d.g(kNL));
  return d;
}

SensedMotion TwoMassPlant::motion() const {
  return {x_(kThetaM), x_(kThetaL), x_(kNM), x_(kNL)};
}

DrivingTorque TwoMassPlant::driving_torque(int k, double m_r) const {
  DrivingTorque net{StateRow::Zero(6), 0.0};
  if (k == kLoad) {  // m_t - m_r
    net.a(kMt) = 1.0;
    net.b = -m_r;
  } else {  // m_e - m_t
    net.a(kI) = p_.phi;
    net.a(kMt) = -1.0;
  }
  return net;
}

}  // namespace slimo::plant_models
