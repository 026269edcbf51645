#include "plant_models/switched_plant.hpp"

#include <stdexcept>

#include "plant_models/rigid_motor_plant.hpp"
#include "plant_models/two_mass_plant.hpp"

namespace slimo::plant_models {

SwitchedPlant::SwitchedPlant(const PlantParameters& p, int states)
    : p_(p), x_(StateVector::Zero(states)) {}

void SwitchedPlant::add_body(const Friction& f, int speed_index) {
  bodies_.emplace_back(f, speed_index);
}

AffineDynamics SwitchedPlant::armature_dynamics(double u, int speed_M) const {
  const auto n = x_.size();
  AffineDynamics d{StateMatrix::Zero(n, n), StateVector::Zero(n)};
  d.A(kI, kI) = -1.0 / p_.T_a;  // (5.47, 6.50)
  d.A(kI, speed_M) = -p_.phi / (p_.r_a * p_.T_a);
  d.g(kI) = u * current_input_gain();
  return d;
}

void SwitchedPlant::friction_events(double m_r, int first_id, std::vector<LinearEvent>& out) const {
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    if (!bodies_[k].dry()) {
      continue;  // no events, and no need for the driving torque
    }
    const int body = static_cast<int>(k);
    bodies_[k].events(driving_torque(body, m_r), first_id + body * DryFriction::kEventsPerBody,
                      out);
  }
}

void SwitchedPlant::on_friction_event(int which, double m_r) {
  const bool was_stuck = load_stuck();
  const int k = which / DryFriction::kEventsPerBody;
  bodies_[static_cast<std::size_t>(k)].on_event(which % DryFriction::kEventsPerBody, x_,
                                                driving_torque(k, m_r).at(x_));
  for (std::size_t other = 0; other < bodies_.size(); ++other) {  // their torque changed too
    if (static_cast<int>(other) != k) {
      bodies_[other].settle(x_, driving_torque(static_cast<int>(other), m_r).at(x_));
    }
  }
  note_bodies(was_stuck);
}

void SwitchedPlant::settle_friction(double m_r) {
  const bool was_stuck = load_stuck();
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    bodies_[k].settle(x_, driving_torque(static_cast<int>(k), m_r).at(x_));
  }
  note_bodies(was_stuck);  // a load torque step that breaks the load loose, or holds it
}

void SwitchedPlant::start_at_rest() {
  settle_friction(0.0);
  load_transitions_ = 0;  // the structure at rest is where the run starts, not a transition
}

void SwitchedPlant::note_bodies(bool was_stuck) {
  load_transitions_ += load_stuck() != was_stuck ? 1 : 0;
  structure_ = 0;
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    structure_ |= bodies_[k].stuck() ? 1 << k : 0;
  }
}

std::unique_ptr<SwitchedPlant> make_switched_plant(const PlantParameters& p,
                                                   const Friction& load_friction,
                                                   const Friction& motor_friction) {
  switch (p.kind) {
    case PlantKind::Rigid:
      return std::make_unique<RigidMotorPlant>(p, load_friction);
    case PlantKind::TwoMass:
      return std::make_unique<TwoMassPlant>(p, load_friction, motor_friction);
    case PlantKind::StateSpace:
      break;
  }
  throw std::invalid_argument(
      "the SIL simulates the rigid drive and the two-mass axis; a state-space plant has no "
      "physical model to simulate");
}

}  // namespace slimo::plant_models
