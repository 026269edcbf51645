#include "design/zero_order_hold.hpp"

#include <cmath>

#include <unsupported/Eigen/MatrixFunctions>

#include "design/design_error.hpp"

namespace slimo::design {

DiscreteModel zero_order_hold(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double T_E) {
  if (!(T_E > 0.0) || !std::isfinite(T_E)) {
    throw DesignError("the sampling period T_E must be finite and > 0");
  }
  const Eigen::Index n = A.rows();
  const Eigen::Index m = B.cols();
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + m, n + m);
  augmented.topLeftCorner(n, n) = A * T_E;
  augmented.topRightCorner(n, m) = B * T_E;
  const Eigen::MatrixXd e = augmented.exp();
  return {e.topLeftCorner(n, n), e.topRightCorner(n, m)};
}

}  // namespace slimo::design
