// Dry friction with stiction on one moving body (thesis 5.2, 6.9.1): Coulomb friction
// m_c sign(n) while the body moves, and static friction m_s >= m_c that holds it at rest
// while the torque driving it stays within +-m_s. Sticking and breaking loose are changes of
// structure located as events on the exact trajectory, never a stiff approximation.
#pragma once

#include <vector>

#include "plant_models/exact_propagation.hpp"

namespace slimo::plant_models {

struct Friction {
  double viscous = 0.0;   // k_v: per-unit torque per per-unit speed
  double coulomb = 0.0;   // m_c: per-unit torque while moving
  double stiction = 0.0;  // m_s >= m_c: per-unit torque that breaks the body loose
  [[nodiscard]] bool dry() const { return coulomb > 0.0 || stiction > 0.0; }
};

// The torque that drives a body, apart from its own friction: net = a x + b.
struct DrivingTorque {
  StateRow a;
  double b = 0.0;
  [[nodiscard]] double at(const StateVector& x) const { return a.dot(x) + b; }
};

// The friction state of one body whose speed is state `speed_index`.
class DryFriction {
 public:
  static constexpr int kEventsPerBody = 3;  // speed back to zero, breakaway +, breakaway -

  DryFriction(const Friction& f, int speed_index) : f_(f), speed_(speed_index) {}

  [[nodiscard]] bool dry() const { return f_.dry(); }  // without, there are no events
  [[nodiscard]] bool stuck() const { return stuck_; }
  // The friction torque while moving, k_v n excluded: m_c sign(n) (0 at rest or without).
  [[nodiscard]] double coulomb_torque() const { return f_.coulomb * sign_; }
  [[nodiscard]] double viscous() const { return f_.viscous; }

  // The events of the present structure, ids first_id .. first_id + 2 (dry friction only).
  void events(const DrivingTorque& net, int first_id, std::vector<LinearEvent>& out) const;
  // Applies event `which` (0: the speed reached zero; 1, 2: breakaway forwards, backwards).
  void on_event(int which, StateVector& x, double net);
  // Decides the structure at x: moving, stuck, or breaking loose in the torque's direction.
  void settle(const StateVector& x, double net);

 private:
  Friction f_;
  int speed_ = 0;
  bool stuck_ = false;
  double sign_ = 0.0;  // sign(n) while moving with dry friction
};

}  // namespace slimo::plant_models
