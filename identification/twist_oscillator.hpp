// The twist of a two-mass axis as an oscillator, exactly (thesis 6.45-6.48 in modal form):
//   d2(Delta)/dt2 + 2 delta_0 omega_0 d(Delta)/dt + omega_0^2 Delta = u(t),  Delta = theta_M -
//   theta_L,
// with omega_0^2 = k_t (T_M + T_L) / (T_theta T_M T_L) (6.56) and the damping of (6.57b). Its
// response over a sample interval to an input that ramps, then holds (the drive's current,
// current_model.hpp), or to a constant (a friction torque of one sign), from the closed-form
// transition matrix of a 2 x 2 system: no numerical integration, no matrix exponential.
#pragma once

#include <Eigen/Dense>

namespace slimo::identification {

class TwistOscillator {
 public:
  using State = Eigen::Vector2d;  // (Delta, dDelta/dt)

  TwistOscillator(double omega_0, double delta_0, double T_E);

  // The state one interval on, the input u = start + slope t for `rise` seconds, then `end`.
  [[nodiscard]] State ramp_then_hold(const State& z, double start, double rise, double slope,
                                     double end) const;
  // The state one interval on, the input constant.
  [[nodiscard]] State hold(const State& z, double u) const { return phi_ * z + gamma_0_ * u; }

 private:
  struct Transition {
    Eigen::Matrix2d phi;      // e^{A t}
    Eigen::Vector2d gamma_0;  // int_0^t e^{A s} B ds: a constant input's response
    Eigen::Vector2d gamma_2;  // int_0^t e^{A s} B (t - s) ds: a ramp's of slope 1
  };
  [[nodiscard]] Transition over(double t) const;

  double omega_ = 0.0, delta_ = 0.0, T_E_ = 0.0;
  Eigen::Matrix2d A_, A_inverse_;
  Eigen::Matrix2d phi_;  // over T_E
  Eigen::Vector2d gamma_0_;
};

}  // namespace slimo::identification
