// Exact zero-order-hold discretization (thesis 4.6.3, eq. 4.36-4.38):
//   F = Phi(T_E) = e^{A T_E},  H = Psi B with Psi = integral_0^T_E Phi(tau) d tau.
// Computed from one matrix exponential of the augmented matrix [[A, B], [0, 0]] so that a
// singular A (the position integrator) needs no special case.
#pragma once

#include <Eigen/Dense>

namespace slimo::design {

struct DiscreteModel {
  Eigen::MatrixXd F;
  Eigen::MatrixXd H;  // one column per input of the continuous model
};

[[nodiscard]] DiscreteModel zero_order_hold(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                            double T_E);

}  // namespace slimo::design
