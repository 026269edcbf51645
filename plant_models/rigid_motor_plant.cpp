#include "plant_models/rigid_motor_plant.hpp"

#include <cmath>

namespace slimo::plant_models {

RigidMotorPlant::RigidMotorPlant(const PlantParameters& p, const Friction& friction)
    : p_(p), f_(friction) {
  settle_friction(0.0);
}

AffineDynamics RigidMotorPlant::dynamics(double u, double m_r) const {
  AffineDynamics d;
  d.A = StateMatrix::Zero(3, 3);
  d.g = StateVector::Zero(3);
  d.A(kI, kI) = -1.0 / p_.T_a;  // (5.47)
  d.A(kI, kN) = -p_.phi / (p_.r_a * p_.T_a);
  d.g(kI) = u / (p_.r_a * p_.T_a);
  if (stuck_) {
    return d;  // n = 0 held by stiction: dn/dt = dtheta/dt = 0
  }
  d.A(kN, kI) = p_.phi / p_.T_m;  // (5.48)
  d.A(kN, kN) = -f_.viscous / p_.T_m;
  d.g(kN) = -(m_r + f_.coulomb * friction_sign_) / p_.T_m;
  d.A(kTheta, kN) = 1.0 / p_.T_theta;  // (5.49)
  return d;
}

StateRow RigidMotorPlant::current_row() const {
  StateRow r = StateRow::Zero(3);
  r(kI) = -1.0 / p_.T_a;
  r(kN) = -p_.phi / (p_.r_a * p_.T_a);
  return r;
}

void RigidMotorPlant::friction_events(double m_r, int first_id,
                                      std::vector<LinearEvent>& out) const {
  if (!f_.dry()) {
    return;
  }
  if (!stuck_) {
    LinearEvent e;
    e.a = StateRow::Zero(3);
    e.a(kN) = 1.0;
    e.direction = friction_sign_ > 0.0 ? -1 : +1;  // the speed returns to zero
    e.id = first_id;
    out.push_back(e);
    return;
  }
  // Breakaway: phi i - m_r = +m_s (rising) or -m_s (falling).
  for (const int sign : {+1, -1}) {
    LinearEvent e;
    e.a = StateRow::Zero(3);
    e.a(kI) = p_.phi;
    e.b = -m_r - sign * f_.stiction;
    e.direction = sign;
    e.id = first_id + (sign > 0 ? 1 : 2);
    out.push_back(e);
  }
}

void RigidMotorPlant::on_friction_event(int which, double m_r) {
  if (which == 0) {
    x_(kN) = 0.0;  // exactly at rest: stick, or reverse against the friction
  }
  settle_friction(m_r);
}

void RigidMotorPlant::settle_friction(double m_r) {
  if (!f_.dry()) {
    stuck_ = false;
    friction_sign_ = 0.0;
    return;
  }
  if (x_(kN) != 0.0) {
    stuck_ = false;
    friction_sign_ = x_(kN) > 0.0 ? 1.0 : -1.0;
    return;
  }
  const double net = net_torque(m_r);
  if (std::abs(net) <= f_.stiction) {
    stuck_ = true;
    friction_sign_ = 0.0;
    return;
  }
  stuck_ = false;
  friction_sign_ = net > 0.0 ? 1.0 : -1.0;  // breaks loose in the direction of the torque
}

}  // namespace slimo::plant_models
