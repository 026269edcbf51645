// Digital speed observer (thesis 3.2.3, after [11]): a discrete Luenberger observer of the
// rigid mechanical subsystem driven by the measured position and the known current
// reference (in sliding mode i = w_1 / k_i, 4.11), with the resistant torque as a third,
// constant state:
//   d theta/dt = n / T_theta,  d n/dt = (phi i - m_r) / T_m,  d m_r/dt = 0.
// It gives a quasi-instantaneous speed (3.10) whose quantization noise stays bounded (3.11,
// 3.12). The model is discretized exactly (ZOH) and the gain placed from three s-plane poles
// when the parameters are loaded, never in the control step.
#pragma once

#include "firmware/parameter_set.hpp"

namespace slimo::firmware {

class DigitalSpeedObserver {
 public:
  // Computes F, h and the gain L from the parameters (T_E, T_theta, T_m, phi, poles).
  void configure(const ParameterSet& p);
  void reset(float theta);
  // Correction with the position measured at step k; returns the speed estimate n^[k|k].
  float correct(float theta_measured);
  // Prediction to k + 1 with the current applied during step k.
  void predict(float current);

  [[nodiscard]] float speed() const { return x_[1]; }

 private:
  float F_[3][3] = {};
  float h_[3] = {};
  float L_[3] = {};
  float x_[3] = {};  // theta, n, m_r
};

}  // namespace slimo::firmware
