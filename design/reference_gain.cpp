#include "design/reference_gain.hpp"

#include <cmath>

#include <fmt/format.h>

#include "design/design_error.hpp"

namespace slimo::design {

std::string describe(const ReferenceGainChoice& c) {
  switch (c.kind) {
    case ReferenceGainChoice::Kind::IntegratorAtRest:
      return "xR (x_R = 0 at rest, 1.57)";
    case ReferenceGainChoice::Kind::CancelSampled:
      return c.pole_given ? fmt::format("zi:{} (K_R/(1 - e^(P T_E)), 4.46)", c.value)
                          : "zi (cancels the slowest real closed-loop pole, 4.46)";
    case ReferenceGainChoice::Kind::CancelContinuous:
      return c.pole_given ? fmt::format("pi:{} (-k_R/(P T_i), 1.58)", c.value)
                          : "pi (cancels the slowest real pole, 1.58)";
    case ReferenceGainChoice::Kind::Value:
      return fmt::format("explicit {}", c.value);
  }
  return {};
}

double static_reference_gain(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                             const Eigen::RowVectorXd& c, const Eigen::RowVectorXd& k) {
  // x = [x_a; x_n] with x_n the last state whose coefficient is non-zero (1.41-1.42); the
  // permutation brings it last.
  const Eigen::Index n = A.rows();
  Eigen::Index last = n - 1;
  while (last >= 0 && std::abs(k(last)) < 1e-300) {
    --last;
  }
  if (last <= 0) {
    throw DesignError("k_w cannot be computed: no state besides x_1 enters the switching law");
  }
  Eigen::VectorXi order(n);
  for (Eigen::Index i = 0, j = 0; i < n; ++i) {
    if (i != last) {
      order(j++) = static_cast<int>(i);
    }
  }
  order(n - 1) = static_cast<int>(last);
  const Eigen::PermutationMatrix<Eigen::Dynamic> P(order);  // x_original = P x_permuted
  const Eigen::MatrixXd Ap = P.transpose() * A * P;
  const Eigen::VectorXd bp = P.transpose() * b;
  const Eigen::RowVectorXd cp = c * P, kp = k * P;
  const double k_n = kp(n - 1), c_n = cp(n - 1);
  Eigen::MatrixXd A_xa(n, n - 1);  // (1.45)
  A_xa.topRows(n - 1).setIdentity();
  A_xa.row(n - 1) = -kp.head(n - 1) / k_n;
  Eigen::MatrixXd F(n, n);  // (1.48)
  F.leftCols(n - 1) = Ap * A_xa;
  F.col(n - 1) = bp;
  Eigen::RowVectorXd d(n);  // [d_a^T 0] (1.51)
  d.head(n - 1) = cp.head(n - 1) - c_n / k_n * kp.head(n - 1);
  d(n - 1) = 0.0;
  const Eigen::VectorXd a_ns = Ap.col(n - 1);  // (1.52)
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(F);
  if (!lu.isInvertible()) {
    throw DesignError("k_w cannot be computed: F (1.48) is singular");
  }
  const double denominator = c_n - d.dot(lu.solve(a_ns));
  return k_n / denominator;  // (1.50)
}

double integrator_at_rest_reference_gain(const Eigen::MatrixXd& A_s, const Eigen::VectorXd& b_s,
                                         const Eigen::RowVectorXd& c_s,
                                         const Eigen::RowVectorXd& k_s) {
  const Eigen::Index n = A_s.rows();
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(n + 1, n + 1);  // (1.54), T_i = 1
  F.topLeftCorner(n, n) = A_s;
  F.topRightCorner(n, 1) = b_s;
  F.bottomLeftCorner(1, n) = -c_s;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(F);
  if (!lu.isInvertible()) {
    throw DesignError("k_w cannot be computed: F (1.54) is singular");
  }
  const Eigen::MatrixXd Finv = lu.inverse();  // (1.55)
  const Eigen::VectorXd g_s = Finv.topRightCorner(n, 1);
  return -k_s.dot(g_s);  // (1.57)
}

double sampled_static_reference_gain(const Eigen::MatrixXd& F_G, const Eigen::VectorXd& h,
                                     const Eigen::RowVectorXd& c) {
  const Eigen::Index n = F_G.rows();
  const Eigen::MatrixXd M = Eigen::MatrixXd::Identity(n, n) - F_G;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
  if (!lu.isInvertible()) {
    throw DesignError("k_w cannot be computed: the closed loop has a pole at z = 1");
  }
  const double dc_gain = c.dot(lu.solve(h));
  if (std::abs(dc_gain) < 1e-300) {
    throw DesignError("k_w cannot be computed: the set point does not reach the output");
  }
  return 1.0 / dc_gain;
}

double sampled_integrator_at_rest_reference_gain(const Eigen::MatrixXd& F_s,
                                                 const Eigen::VectorXd& h_s,
                                                 const Eigen::RowVectorXd& c_s,
                                                 const Eigen::RowVectorXd& K_s) {
  const Eigen::Index n = F_s.rows();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 1, n + 1);
  M.topLeftCorner(n, n) = F_s - Eigen::MatrixXd::Identity(n, n);
  M.topRightCorner(n, 1) = h_s;
  M.bottomLeftCorner(1, n) = c_s;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + 1);
  rhs(n) = 1.0;  // w = 1
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
  if (!lu.isInvertible()) {
    throw DesignError("k_w cannot be computed: the sampled steady state is singular");
  }
  const Eigen::VectorXd s = lu.solve(rhs);
  return s(n) + K_s.dot(s.head(n));  // u = -K_s x_s + K_w w with x_R = 0
}

}  // namespace slimo::design
