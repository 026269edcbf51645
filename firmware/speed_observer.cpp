#include "firmware/speed_observer.hpp"

#include <cmath>

namespace slimo::firmware {

namespace {

using M3 = double[3][3];

void multiply(const M3 a, const M3 b, M3 out) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      out[i][j] = 0.0;
      for (int k = 0; k < 3; ++k) {
        out[i][j] += a[i][k] * b[k][j];
      }
    }
  }
}

// Solves M x = r for a 3x3 M by Cramer's rule (configuration time only).
void solve3(const M3 M, const double r[3], double x[3]) {
  const auto det = [](const M3 m) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  const double d = det(M);
  for (int c = 0; c < 3; ++c) {
    M3 Mc;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        Mc[i][j] = j == c ? r[i] : M[i][j];
      }
    }
    x[c] = det(Mc) / d;
  }
}

}  // namespace

void DigitalSpeedObserver::configure(const ParameterSet& p) {
  const double T = static_cast<double>(p.T_E);
  const double T_th = static_cast<double>(p.T_theta);
  const double T_m = static_cast<double>(p.T_m);
  const double phi = static_cast<double>(p.phi);
  // Exact ZOH of the (nilpotent) model, state theta, n, m_r.
  const M3 F = {
      {1.0, T / T_th, -T * T / (2.0 * T_th * T_m)}, {0.0, 1.0, -T / T_m}, {0.0, 0.0, 1.0}};
  const double h[3] = {phi * T * T / (2.0 * T_th * T_m), phi * T / T_m, 0.0};
  // Current-estimator form: error dynamics F (1 - L c). Ackermann on (F, c) gives the
  // predictor gain L_p with eig(F - L_p c) = z_i; then L = F^-1 L_p.
  const double z[3] = {std::exp(static_cast<double>(p.observer_poles[0]) * T),
                       std::exp(static_cast<double>(p.observer_poles[1]) * T),
                       std::exp(static_cast<double>(p.observer_poles[2]) * T)};
  M3 F2, P = {{0.0}};
  multiply(F, F, F2);
  M3 F3;
  multiply(F2, F, F3);
  const double a2 = -(z[0] + z[1] + z[2]);
  const double a1 = z[0] * z[1] + z[1] * z[2] + z[0] * z[2];
  const double a0 = -z[0] * z[1] * z[2];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      P[i][j] = F3[i][j] + a2 * F2[i][j] + a1 * F[i][j] + (i == j ? a0 : 0.0);
    }
  }
  // Observability matrix O = [c; c F; c F^2] with c = [1 0 0]; L_p = P(F) O^-1 e_3.
  const M3 O = {{1.0, 0.0, 0.0}, {F[0][0], F[0][1], F[0][2]}, {F2[0][0], F2[0][1], F2[0][2]}};
  const double e3[3] = {0.0, 0.0, 1.0};
  double q[3];
  solve3(O, e3, q);
  double Lp[3];
  for (int i = 0; i < 3; ++i) {
    Lp[i] = P[i][0] * q[0] + P[i][1] * q[1] + P[i][2] * q[2];
  }
  double L[3];
  solve3(F, Lp, L);
  for (int i = 0; i < 3; ++i) {
    h_[i] = static_cast<float>(h[i]);
    L_[i] = static_cast<float>(L[i]);
    for (int j = 0; j < 3; ++j) {
      F_[i][j] = static_cast<float>(F[i][j]);
    }
  }
}

void DigitalSpeedObserver::reset(float theta) {
  x_[0] = theta;
  x_[1] = 0.0F;
  x_[2] = 0.0F;
}

float DigitalSpeedObserver::correct(float theta_measured) {
  const float innovation = theta_measured - x_[0];
  for (int i = 0; i < 3; ++i) {
    x_[i] += L_[i] * innovation;
  }
  return x_[1];
}

void DigitalSpeedObserver::predict(float current) {
  float next[3];
  for (int i = 0; i < 3; ++i) {
    next[i] = F_[i][0] * x_[0] + F_[i][1] * x_[1] + F_[i][2] * x_[2] + h_[i] * current;
  }
  for (int i = 0; i < 3; ++i) {
    x_[i] = next[i];
  }
}

}  // namespace slimo::firmware
