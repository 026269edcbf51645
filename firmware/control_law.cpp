#include "firmware/control_law.hpp"

namespace slimo::firmware {

ControlOutput control_step(const ParameterSet& p, const ControllerState& state,
                           const Measurements& m, const ControlInputs& in) {
  ControlOutput out;
  const bool speed_control = is_speed_control(p.structure);
  const bool integrator = has_integrator(p.structure);
  // The controlled quantity: the speed n (5.21) or the position theta_y (5.51, 6.93).
  out.error = in.reference - (speed_control ? m.n_M : m.theta_y);
  const float w_top =
      p.gains.K_w * in.reference + (integrator ? p.gains.K_R * state.x_R : 0.0F);  // (2.4)
  float w_n = w_top;
  if (!speed_control) {
    out.speed.e = w_top - p.gains.K_theta * m.theta_y;  // (2.3)
    if (p.speed_limit_mode == SpeedLimitMode::None && !in.force_speed_limit) {
      out.speed.w = out.speed.e;
    } else {
      const LimiterOutput l =
          apply_limit(out.speed.e, speed_limit(p, out.error) * in.speed_limit_scale);
      out.speed.w = l.w;
      out.speed.active = l.active;
    }
    w_n = out.speed.w;
  }
  out.current.e =
      w_n - p.gains.K_nM * m.n_M - p.gains.K_nL * m.n_L - p.gains.K_mt * m.m_t;  // (2.3)
  const LimiterOutput l1 = apply_limit(out.current.e, p.gains.k_i * p.i_max);
  out.current.w = l1.w;
  out.current.active = l1.active;
  out.w1 = l1.w;
  if (integrator) {
    // (2.22): every limiter's difference e_i - w_i, weighted by 1/K_R (k_ci = 1/K_R, 2.20).
    out.correction = ((out.speed.e - out.speed.w) + (out.current.e - out.current.w)) / p.gains.K_R;
    out.x_R_next = state.x_R + out.error - out.correction;
  }
  return out;
}

float integrator_at_rest(const ParameterSet& p, float theta_y) {
  if (!has_integrator(p.structure)) {
    return 0.0F;
  }
  return (p.gains.K_theta - p.gains.K_w) * theta_y / p.gains.K_R;  // (5.114d), i^s = 0
}

}  // namespace slimo::firmware
