#include "plant_models/rigid_motor_plant.hpp"

namespace slimo::plant_models {

RigidMotorPlant::RigidMotorPlant(const PlantParameters& p, const Friction& friction)
    : SwitchedPlant(p, 3) {
  add_body(friction, kN);
  start_at_rest();
}

AffineDynamics RigidMotorPlant::dynamics(double u, double m_r) const {
  AffineDynamics d = armature_dynamics(u, kN);  // (5.47)
  const DryFriction& motor = body(0);
  if (motor.stuck()) {
    return d;  // n = 0 held by stiction: dn/dt = dtheta/dt = 0
  }
  d.A(kN, kI) = p_.phi / p_.T_m;  // (5.48)
  d.A(kN, kN) = -motor.viscous() / p_.T_m;
  d.g(kN) = -(m_r + motor.coulomb_torque()) / p_.T_m;
  d.A(kTheta, kN) = 1.0 / p_.T_theta;  // (5.49)
  return d;
}

SensedMotion RigidMotorPlant::motion() const {
  return {x_(kTheta), x_(kTheta), x_(kN), x_(kN)};
}

DrivingTorque RigidMotorPlant::driving_torque(int /*k*/, double m_r) const {
  DrivingTorque net{StateRow::Zero(3), -m_r};  // phi i - m_r
  net.a(kI) = p_.phi;
  return net;
}

}  // namespace slimo::plant_models
