// The digital part of the hybrid sliding-mode controller: one generic form for every
// structure (thesis fig. 1.4, 5.24, 2.2-2.4), a pure function of the parameters, the
// controller state and the measurements.
//
//   theta_c --K_w--+                         e (2.29) = theta_c - theta_y
//   x_R ----K_R----+-- w_top
//                  |
//       -K_theta theta_y
//                  |  e_n
//            [speed limiter L_n]  w_lim = k_mn x_lim(e)   (2.23-2.27, 6.81)
//                  |  w_n
//   -K_nM n_M - K_nL n_L - K_mt m_t
//                  |  e_1
//           [current limiter L_1]  +-k_i i_max
//                  |
//                  w_1 --> DAC --> analog hysteresis loop s = w_1 - k_i i (1.76, 5.6)
//
//   x_R[k+1] = x_R[k] + e[k] - (1/K_R) sum_i (e_i[k] - w_i[k])          (2.20-2.22)
//
// The correction of the integrator is the one of 2.3.3: computed from the limiters of step k
// and taken into x_R at k + 1, so that the corrected x_R would have put the active limiter's
// input on its output (no windup), and the sampled integrator pole in limitation is at
// z = 1 - K_R / K_R = 0 (4.55).
#pragma once

#include "firmware/braking_curve.hpp"
#include "firmware/limiter.hpp"
#include "firmware/parameter_set.hpp"

namespace slimo::firmware {

struct Measurements {
  float theta_y = 0.0F;  // controlled position: motor (rigid) or load (two-mass)
  float n_M = 0.0F;      // motor speed as measured (rigid: the speed n)
  float n_L = 0.0F;      // load speed as measured
  float m_t = 0.0F;      // transmitted torque k_t (theta_M - theta_L) (6.97)
  float n_plan = 0.0F;   // the braking curve's motion estimate of n (estimate_motion)
  float i_plan = 0.0F;   // the current its model has reached now (predict_motion)
};

struct ControllerState {
  float x_R = 0.0F;      // digital integrator (4.39)
  BrakingState braking;  // the braking curve's (braking_curve.hpp)
};

struct ControlInputs {
  float reference = 0.0F;          // theta_c, or n_c for the speed structure
  float speed_limit_scale = 1.0F;  // 1; ramps to 0 during a controlled stop
  bool force_speed_limit = false;  // apply the fixed n_max limit even when speed limiting is off
};

struct StageSignals {
  float e = 0.0F;  // limiter input
  float w = 0.0F;  // limiter output
  bool active = false;
};

struct ControlOutput {
  float w1 = 0.0F;            // current reference, |w_1| <= k_i i_max
  float x_R_next = 0.0F;      // integrator after the step (2.22)
  BrakingState braking_next;  // the braking curve's state after the step
  float error = 0.0F;         // e = reference - y (2.29)
  float correction = 0.0F;    // (1/K_R) sum (e_i - w_i)
  StageSignals speed;         // L_n (not used by the speed structure)
  bool braking = false;       // the braking curve took the speed stage (speed.active too)
  StageSignals current;       // L_1
};

[[nodiscard]] ControlOutput control_step(const ParameterSet& p, const ControllerState& state,
                                         const Measurements& m, const ControlInputs& in);

// x_R for which the position stage is at rest with theta_c = theta_y holding the current
// i_hold (5.114d): enabling the drive there (i_hold = 0) is bumpless, and so is the braking
// curve's hand-over to the linear loop.
[[nodiscard]] float integrator_at_rest(const ParameterSet& p, float theta_y, float i_hold = 0.0F);

}  // namespace slimo::firmware
