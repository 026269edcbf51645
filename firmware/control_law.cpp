#include "firmware/control_law.hpp"

namespace slimo::firmware {
namespace {

// The braking curve's place in the speed stage (braking_curve.hpp): in normal running only
// (a controlled stop ramps the limit itself), on the rigid drive's position structures.
bool brakes_on_curve(const ParameterSet& p, const ControlInputs& in) {
  return p.speed_limit_mode == SpeedLimitMode::BrakingCurve && in.speed_limit_scale == 1.0F;
}

}  // namespace

ControlOutput control_step(const ParameterSet& p, const ControllerState& state,
                           const Measurements& m, const ControlInputs& in) {
  ControlOutput out;
  const bool speed_control = is_speed_control(p.structure);
  const bool integrator = has_integrator(p.structure);
  // The braking curve's loop regulates the middle of the count read (5.16) to the position it
  // holds for theta_c (braking_curve.hpp), and plans with the motion estimate's speed; it
  // brakes in normal running only (brakes_on_curve).
  const bool curve = uses_braking_curve(p);
  const float theta_y = curve ? m.theta_y + 0.5F / p.N_cap : m.theta_y;
  const float reference =
      curve ? held_target(p, in.reference, state.braking.approach) : in.reference;
  const float n = curve ? m.n_plan : m.n_M;
  // The controlled quantity: the speed n (5.21) or the position theta_y (5.51, 6.93).
  out.error = speed_control ? in.reference - m.n_M : reference - theta_y;
  const bool stage = curve && brakes_on_curve(p, in) &&
                     !(state.braking.linear_only && state.braking.linear_target == reference);
  BrakingDemand braking =
      stage ? braking_demand(p, out.error, n, m.i_plan, state.braking) : no_braking(state.braking);
  if (curve) {
    if (braking.hand_over && !at_rest(p, out.error, n)) {
      braking.next.linear_only = true;
      braking.next.linear_target = reference;
    } else if (braking.next.linear_target != reference) {
      braking.next.linear_only = false;
    }
  }
  // The hand-over gives the axis to the linear loop at rest on the target, with the load held
  // (5.114d), from this very step: the integrator it holds with, not the one braking left.
  const float i_hold = state.braking.i_hold;
  const float x_R = braking.hand_over ? integrator_at_rest(p, reference, i_hold) : state.x_R;
  const float w_top = p.gains.K_w * reference + (integrator ? p.gains.K_R * x_R : 0.0F);  // (2.4)
  const float speed_feedback =
      p.gains.K_nM * m.n_M + p.gains.K_nL * m.n_L + p.gains.K_mt * m.m_t;  // (2.3)
  float w_n = w_top;
  bool accelerating = false;  // the stage demands n_max outright (the braking curve's)
  if (!speed_control) {
    out.speed.e = w_top - p.gains.K_theta * theta_y;  // (2.3)
    if (braking.engaged) {
      // The stage demands the braking current: w_n puts it on the current limiter's input.
      out.speed.w = p.gains.k_i * braking.current + speed_feedback;
      out.speed.active = true;
      out.braking = true;
    } else if (stage && far_from_target(p, out.error, state.braking)) {
      // Far from the target the stage demands the speed limit outright (the braking curve
      // ends the move): the current limit accelerates, as the bound does.
      const float w_lim = speed_limit(p, out.error);
      out.speed.w = out.error > 0.0F ? w_lim : -w_lim;
      out.speed.active = true;
      accelerating = true;
    } else if (p.speed_limit_mode == SpeedLimitMode::None && !in.force_speed_limit) {
      out.speed.w = out.speed.e;
    } else {
      const LimiterOutput l =
          apply_limit(out.speed.e, speed_limit(p, out.error) * in.speed_limit_scale);
      out.speed.w = l.w;
      out.speed.active = l.active;
    }
    w_n = out.speed.w;
  }
  out.current.e = w_n - speed_feedback;  // (2.3)
  const LimiterOutput l1 = apply_limit(out.current.e, p.gains.k_i * p.i_max);
  out.current.w = l1.w;
  out.current.active = l1.active;
  out.w1 = l1.w;
  out.braking_next = braking.next;
  if (curve) {
    // What the integrator holds with at rest on the target (5.114d read backwards).
    const float i_integrator = (w_top - p.gains.K_theta * reference) / p.gains.k_i;
    learn_from_step(p, out.braking_next, out.error, n, out.w1, accelerating, out.speed.active,
                    i_integrator);
  }
  if (integrator) {
    // (2.22): every limiter's difference e_i - w_i, weighted by 1/K_R (k_ci = 1/K_R, 2.20).
    out.correction = ((out.speed.e - out.speed.w) + (out.current.e - out.current.w)) / p.gains.K_R;
    out.x_R_next = x_R + out.error - out.correction;
  }
  return out;
}

float integrator_at_rest(const ParameterSet& p, float theta_y, float i_hold) {
  if (!has_integrator(p.structure)) {
    return 0.0F;
  }
  // (5.114d): at rest e_n = K_w theta + K_R x_R - K_theta theta = k_i i^s.
  return ((p.gains.K_theta - p.gains.K_w) * theta_y + p.gains.k_i * i_hold) / p.gains.K_R;
}

}  // namespace slimo::firmware
