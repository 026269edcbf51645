#include "identification/twist_oscillator.hpp"

#include <cmath>

namespace slimo::identification {

TwistOscillator::TwistOscillator(double omega_0, double delta_0, double T_E)
    : omega_(omega_0), delta_(delta_0), T_E_(T_E) {
  A_ << 0.0, 1.0, -omega_ * omega_, -2.0 * delta_ * omega_;
  A_inverse_ << -2.0 * delta_ / omega_, -1.0 / (omega_ * omega_), 1.0, 0.0;
  const Transition t = over(T_E_);
  phi_ = t.phi;
  gamma_0_ = t.gamma_0;
}

// e^{At} = e^{-delta omega t} (C I + S (A + delta omega I)) with C, S the cosine and the sine
// over the damped frequency (their hyperbolic forms past critical damping), B = (0, 1);
// gamma_0 = A^-1 (e^{At} - I) B and gamma_2 = A^-1 (gamma_0 - t B), their integrals.
TwistOscillator::Transition TwistOscillator::over(double t) const {
  const double sigma = delta_ * omega_;
  const double kappa = omega_ * omega_ * (1.0 - delta_ * delta_);
  double C = 1.0, S = t;  // critical damping
  if (kappa > 0.0) {
    const double w = std::sqrt(kappa);
    C = std::cos(w * t);
    S = std::sin(w * t) / w;
  } else if (kappa < 0.0) {
    const double w = std::sqrt(-kappa);
    C = std::cosh(w * t);
    S = std::sinh(w * t) / w;
  }
  Transition out;
  out.phi = std::exp(-sigma * t) *
            (C * Eigen::Matrix2d::Identity() + S * (A_ + sigma * Eigen::Matrix2d::Identity()));
  const Eigen::Vector2d B(0.0, 1.0);
  out.gamma_0 = A_inverse_ * ((out.phi - Eigen::Matrix2d::Identity()) * B);
  out.gamma_2 = A_inverse_ * (out.gamma_0 - t * B);
  return out;
}

TwistOscillator::State TwistOscillator::ramp_then_hold(const State& z, double start, double rise,
                                                       double slope, double end) const {
  if (rise <= 0.0) {
    return hold(z, end);
  }
  if (rise >= T_E_) {
    const Transition r = over(T_E_);
    return r.phi * z + r.gamma_0 * start + r.gamma_2 * slope;
  }
  const Transition r = over(rise);
  const Transition h = over(T_E_ - rise);
  const State mid = r.phi * z + r.gamma_0 * start + r.gamma_2 * slope;
  return h.phi * mid + h.gamma_0 * end;
}

}  // namespace slimo::identification
