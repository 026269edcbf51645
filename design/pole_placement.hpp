// Pole placement for single-input systems, global and partial (thesis 1.4.2, 1.5).
//
// Both forms use the transformation to the controllable canonical form (1.32)-(1.35):
// e_1^T is the row with e_1^T Q_c = [0 ... 0 1], and E stacks e_1^T A^i. A gain vector is
// then a linear function of the coefficients of the closed-loop characteristic polynomial.
//
// * Switching law of a sliding-mode controller (continuous, chapter 1):
//     k^T = c [alpha_1 ... alpha_{n-1} 1] E               (1.36), c such that k_1 = 1 (1.38)
//   with one pole at the origin implied (A* = M A is singular, 1.19).
// * State feedback u = -k^T x of a (sampled) system (chapter 4, [5, ch. 19]):
//     k^T = [alpha_0 ... alpha_{n-1} 1] [E; e_1^T A^n]     (Ackermann's formula)
//
// Partial feedback (1.59)-(1.75): r coefficients are imposed (usually to zero); the
// characteristic polynomial factors as P = Q R with Q holding the chosen poles and R the r
// poles that result from the imposed coefficients.
//
// When (A, b) has uncontrollable modes, E does not exist. The closed-loop polynomial is
// still affine in the gains, P = P_0 + sum_j k_j g_j (a rank-one update of A), so the
// factorization P = Q R is imposed directly: the remainder of P divided by Q is affine in
// the free gains and must vanish. This is how the two-mass structures with two speed lags
// of equal time constant are designed: their mode at -2/T_E is uncontrollable (6.10.5,
// p_7 = -800 whatever the gains).
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "design/polynomial.hpp"

namespace slimo::design {

// Coefficients to impose: index -> value. Indices not listed are computed.
struct ImposedGain {
  Eigen::Index index = 0;
  double value = 0.0;
};

struct PlacementResult {
  Eigen::RowVectorXd k;     // gain row vector (switching law: k(0) = 1)
  Roots resulting_poles;    // roots of R*, the poles that were not imposed (1.64)
  Roots closed_loop_poles;  // all poles, computed from the closed-loop matrix
};

// Controllability matrix Q_c = [b, A b, ..., A^{n-1} b] (1.35).
[[nodiscard]] Eigen::MatrixXd controllability_matrix(const Eigen::MatrixXd& A,
                                                     const Eigen::VectorXd& b);

// True when Q_c has full rank (relative singular-value test).
[[nodiscard]] bool is_controllable(const Eigen::MatrixXd& A, const Eigen::VectorXd& b);

// Eigenvalues lambda of A with rank [lambda 1 - A, b] < n (Popov-Belevitch-Hautus test).
[[nodiscard]] Roots uncontrollable_modes(const Eigen::MatrixXd& A, const Eigen::VectorXd& b);

// det(s 1 - A + b g^T) = p0(s) + g^T adj(s 1 - A) b: p0 (ascending, length n + 1) and the
// columns adj_b(:, j) = coefficients of [adj(s 1 - A) b]_j (Faddeev-LeVerrier recursion).
struct AffineCharacteristicPolynomial {
  Eigen::VectorXd p0;
  Eigen::MatrixXd adj_b;  // (n + 1) x n, last row zero
};
[[nodiscard]] AffineCharacteristicPolynomial affine_characteristic_polynomial(
    const Eigen::MatrixXd& A, const Eigen::VectorXd& b);

// Rows e_1^T A^i for i = 0 .. rows-1 (1.33, 1.34); throws DesignError when (A, b) is not
// controllable.
[[nodiscard]] Eigen::MatrixXd canonical_transformation(const Eigen::MatrixXd& A,
                                                       const Eigen::VectorXd& b, Eigen::Index rows);

// Sliding-mode switching law: `poles` are the n - 1 - r chosen poles besides the origin.
[[nodiscard]] PlacementResult place_switching_law(const Eigen::MatrixXd& A,
                                                  const Eigen::VectorXd& b, const Roots& poles,
                                                  const std::vector<ImposedGain>& imposed = {});

// State feedback u = -k^T x: `poles` are the n - r chosen poles of A - b k^T.
[[nodiscard]] PlacementResult place_state_feedback(const Eigen::MatrixXd& A,
                                                   const Eigen::VectorXd& b, const Roots& poles,
                                                   const std::vector<ImposedGain>& imposed = {});

// The sliding-mode dynamics matrix A* = (1 - b k^T / (k^T b)) A (1.18, 1.19a).
[[nodiscard]] Eigen::MatrixXd sliding_mode_matrix(const Eigen::MatrixXd& A,
                                                  const Eigen::VectorXd& b,
                                                  const Eigen::RowVectorXd& k);

}  // namespace slimo::design
