#include "firmware/braking_curve.hpp"

#include <cmath>

#include "firmware/measurement.hpp"

namespace slimo::firmware {
namespace {

// The distance over which a sample's braking at a_b stops the axis: a_b T_E^2 / (2 T_theta).
float landing_distance(const ParameterSet& p, float a_b) {
  return a_b * p.T_E * p.T_E / (2.0F * p.T_theta);
}

// The acceleration at the current limit in `direction` with the load held at rest, for the
// inertia time constant T_m: (phi i_max - m_r) / T_m (5.85).
float limit_acceleration(const ParameterSet& p, float direction, float i_hold, float T_m) {
  return (p.phi * p.i_max - direction * p.phi * i_hold) / T_m;
}

// Whether the axis, a sample later, is on or beyond the ideal characteristic (5.93): below
// n_max the stage still accelerates it at the current limit during that sample.
bool reaches_curve(const ParameterSet& p, float distance, float speed, float direction, float a_b,
                   const BrakingState& s) {
  const float T = p.T_E;
  const float a_now = speed < 0.98F * p.n_max
                          ? limit_acceleration(p, direction, s.i_hold, planned_inertia(p, s))
                          : 0.0F;
  const float speed_ahead = speed + a_now * T;
  const float ahead = distance - (speed * T + 0.5F * a_now * T * T) / p.T_theta;
  return ahead <= 0.0F || speed_ahead >= std::sqrt(2.0F * p.T_theta * a_b * ahead);  // (5.93)
}

}  // namespace

float planned_inertia(const ParameterSet& p, const BrakingState& s) {
  return p.T_m / s.acceleration_ratio;
}

float planned_deceleration(const ParameterSet& p, float direction, const BrakingState& s) {
  // A load along the motion (m_r with the sign of the speed) helps the braking (5.91, 5.92).
  const float torque = p.phi * p.braking_current + direction * p.phi * s.i_hold;
  const float floor = 0.1F * p.phi * p.braking_current;
  return (torque > floor ? torque : floor) / planned_inertia(p, s);
}

BrakingState learn_acceleration(const ParameterSet& p, BrakingState s, float n, float w1,
                                bool accelerating_stage) {
  const float limit = p.gains.k_i * p.i_max;
  const float direction = n > 0.0F ? 1.0F : -1.0F;
  const bool at_limit = accelerating_stage && direction * w1 >= limit * (1.0F - 1e-6F) &&
                        std::fabs(n) < 0.95F * p.n_max;
  if (at_limit && s.samples_at_limit >= 2) {
    // The change of n over the last sample at the limit, against the design's T_m's (5.85).
    const float measured = direction * (n - s.previous_speed) / p.T_E;
    const float modelled = limit_acceleration(p, direction, s.i_hold, p.T_m);
    if (modelled > 0.0F) {
      float ratio =
          s.acceleration_ratio + kRatioFilter * (measured / modelled - s.acceleration_ratio);
      ratio = ratio < kRatioMin ? kRatioMin : ratio;
      s.acceleration_ratio = ratio > kRatioMax ? kRatioMax : ratio;
    }
  }
  s.samples_at_limit =
      at_limit
          ? static_cast<std::uint8_t>(s.samples_at_limit < 255U ? s.samples_at_limit + 1U : 255U)
          : static_cast<std::uint8_t>(0U);
  s.previous_speed = n;
  return s;
}

BrakingState learn_from_step(const ParameterSet& p, BrakingState s, float e, float n, float w1,
                             bool accelerating_stage, bool stage_limited) {
  const float i_hold = s.i_hold;
  s = learn_acceleration(p, s, n, w1, accelerating_stage);
  if (!stage_limited && at_rest(p, e, n)) {
    s.i_hold += kHoldFilter * (w1 / p.gains.k_i - i_hold);  // (5.61a)
  }
  return s;
}

BrakingDemand no_braking(const BrakingState& state) {
  BrakingDemand d;
  d.next = state;
  d.next.phase = BrakingPhase::Off;
  d.next.landing_current = 0.0F;
  return d;
}

BrakingDemand braking_demand(const ParameterSet& p, float e, float n, const BrakingState& state) {
  BrakingDemand d = no_braking(state);
  if (state.phase == BrakingPhase::Landing) {  // the landing's committed second sample
    d.engaged = true;
    d.current = state.landing_current + state.i_hold;
    d.next.phase = BrakingPhase::Braking;
    return d;
  }
  e -= 0.5F / p.N_cap;  // from the middle of the count read (5.16)
  const bool toward = e * n > 0.0F;
  if (state.phase == BrakingPhase::Braking && (!toward || at_rest(p, e, n))) {
    d.hand_over = true;  // on the target, or past it by a count's fraction
    return d;
  }
  const float speed = std::fabs(n);
  const float direction = n > 0.0F ? 1.0F : -1.0F;
  const float a_b = planned_deceleration(p, direction, state);
  const float T_m = planned_inertia(p, state);
  const float T = p.T_E;
  // A new braking needs an axis moving toward the target faster than a sample's braking
  // stops (the linear loop keeps slower motion, and the noise of a reading at rest).
  if (state.phase == BrakingPhase::Off &&
      (!toward || speed < a_b * T ||
       !reaches_curve(p, std::fabs(e), speed, direction, a_b, state))) {
    return d;
  }
  const float distance = std::fabs(e);
  const float a = speed * speed / (2.0F * p.T_theta * distance);  // (5.88): stop on the target
  d.engaged = true;
  d.next.phase = BrakingPhase::Braking;
  float along = -a;             // the acceleration along the motion
  if (speed <= 2.0F * a * T) {  // the stop within two samples: the dead-beat landing
    along = (p.T_theta * distance - 1.5F * speed * T) / (T * T);
    d.next.phase = BrakingPhase::Landing;
    d.next.landing_current = -direction * T_m * (speed + along * T) / (T * p.phi);
  }
  d.current = direction * T_m * along / p.phi + state.i_hold;  // (5.85)
  return d;
}

bool far_from_target(const ParameterSet& p, float e, const BrakingState& s) {
  const float direction = e > 0.0F ? 1.0F : -1.0F;
  const float landing = landing_distance(p, planned_deceleration(p, direction, s));
  const float floor = 8.0F / p.N_cap;
  return std::fabs(e) > 4.0F * (landing > floor ? landing : floor);
}

bool at_rest(const ParameterSet& p, float e, float n) {
  const float count = 1.0F / p.N_cap;
  return std::fabs(e) <= kRestCounts * count && std::fabs(n) <= speed_quantum(p);  // (3.9)
}

}  // namespace slimo::firmware
