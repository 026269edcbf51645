#include "plant_models/dry_friction.hpp"

#include <cmath>

namespace slimo::plant_models {

void DryFriction::events(const DrivingTorque& net, int first_id,
                         std::vector<LinearEvent>& out) const {
  if (!stuck_) {
    LinearEvent e;
    e.a = StateRow::Zero(net.a.size());
    e.a(speed_) = 1.0;
    e.direction = sign_ > 0.0 ? -1 : +1;  // the speed returns to zero
    e.id = first_id;
    out.push_back(e);
    return;
  }
  for (const int sign : {+1, -1}) {  // breakaway: net = +m_s (rising) or -m_s (falling)
    LinearEvent e;
    e.a = net.a;
    e.b = net.b - sign * f_.stiction;
    e.direction = sign;
    e.id = first_id + (sign > 0 ? 1 : 2);
    out.push_back(e);
  }
}

void DryFriction::on_event(int which, StateVector& x, double net) {
  if (which == 0) {
    x(speed_) = 0.0;  // exactly at rest: stick, or reverse against the friction
    settle(x, net);
    return;
  }
  // Breakaway located at |net| = m_s: the body moves off in the torque's direction. Deciding
  // it again from |net| <= m_s would keep it stuck on a rounding of the located instant.
  stuck_ = false;
  sign_ = which == 1 ? 1.0 : -1.0;
}

void DryFriction::settle(const StateVector& x, double net) {
  if (!f_.dry()) {
    stuck_ = false;
    sign_ = 0.0;
    return;
  }
  if (x(speed_) != 0.0) {
    stuck_ = false;
    sign_ = x(speed_) > 0.0 ? 1.0 : -1.0;
    return;
  }
  if (std::abs(net) <= f_.stiction) {
    stuck_ = true;
    sign_ = 0.0;
    return;
  }
  stuck_ = false;
  sign_ = net > 0.0 ? 1.0 : -1.0;  // breaks loose in the direction of the torque
}

}  // namespace slimo::plant_models
