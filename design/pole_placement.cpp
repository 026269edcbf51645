#include "design/pole_placement.hpp"

#include <cmath>
#include <string>

#include <fmt/format.h>

#include "design/design_error.hpp"
#include "design/polynomial.hpp"

namespace slimo::design {

Eigen::MatrixXd controllability_matrix(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  const Eigen::Index n = A.rows();
  Eigen::MatrixXd Qc(n, n);
  Eigen::VectorXd column = b;
  for (Eigen::Index i = 0; i < n; ++i) {
    Qc.col(i) = column;
    column = A * column;
  }
  return Qc;
}

namespace {

bool full_rank(const Eigen::MatrixXd& M, double relative_tolerance) {
  if (M.rows() == 0) {
    return false;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(M);
  const auto& sv = svd.singularValues();
  return sv(sv.size() - 1) > relative_tolerance * sv(0);
}

std::string list(const Roots& roots) {
  std::string out;
  for (const auto& r : roots) {
    out += out.empty() ? "" : ", ";
    out += format_pole(r);
  }
  return out;
}

}  // namespace

bool is_controllable(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  // Column scaling makes the test independent of the time scale of A.
  Eigen::MatrixXd Qc = controllability_matrix(A, b);
  for (Eigen::Index i = 0; i < Qc.cols(); ++i) {
    const double norm = Qc.col(i).norm();
    if (norm > 0.0) {
      Qc.col(i) /= norm;
    }
  }
  return full_rank(Qc, 1e-10);
}

Roots uncontrollable_modes(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  const Eigen::Index n = A.rows();
  Roots out;
  const double scale = std::max(1.0, A.norm());
  for (const Complex& lambda : eigenvalues(A)) {
    Eigen::MatrixXcd M(n, n + 1);
    M.leftCols(n) = lambda * Eigen::MatrixXcd::Identity(n, n) - A.cast<Complex>();
    M.col(n) = b.cast<Complex>() * scale / std::max(1e-300, b.norm());
    const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(M);
    const auto& sv = svd.singularValues();
    if (sv(n - 1) <= 1e-8 * sv(0)) {
      out.push_back(lambda);
    }
  }
  return out;
}

AffineCharacteristicPolynomial affine_characteristic_polynomial(const Eigen::MatrixXd& A,
                                                                const Eigen::VectorXd& b) {
  // Faddeev-LeVerrier: M_0 = 1, a_{n-k} = -tr(A M_{k-1})/k, M_k = A M_{k-1} + a_{n-k} 1, and
  // adj(s 1 - A) = sum_k M_k s^{n-1-k}.
  const Eigen::Index n = A.rows();
  AffineCharacteristicPolynomial out;
  out.p0 = Eigen::VectorXd::Zero(n + 1);
  out.adj_b = Eigen::MatrixXd::Zero(n + 1, n);
  out.p0(n) = 1.0;
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index k = 1; k <= n; ++k) {
    out.adj_b.row(n - k) = (M * b).transpose();
    const Eigen::MatrixXd AM = A * M;
    const double a = -AM.trace() / static_cast<double>(k);
    out.p0(n - k) = a;
    M = AM + a * Eigen::MatrixXd::Identity(n, n);
  }
  return out;
}

Eigen::MatrixXd canonical_transformation(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                         Eigen::Index rows) {
  const Eigen::Index n = A.rows();
  if (!is_controllable(A, b)) {
    throw DesignError(fmt::format(
        "the system is not controllable: Q_c (1.35) is singular (uncontrollable modes: {})",
        list(uncontrollable_modes(A, b))));
  }
  const Eigen::MatrixXd Qc = controllability_matrix(A, b);
  Eigen::RowVectorXd last = Eigen::RowVectorXd::Zero(n);
  last(n - 1) = 1.0;
  Eigen::RowVectorXd e1 = Qc.transpose().fullPivLu().solve(last.transpose()).transpose();  // (1.34)
  Eigen::MatrixXd E(rows, n);
  for (Eigen::Index i = 0; i < rows; ++i) {  // (1.33)
    E.row(i) = e1;
    e1 = e1 * A;
  }
  return E;
}

Eigen::MatrixXd sliding_mode_matrix(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                    const Eigen::RowVectorXd& k) {
  const double kb = k.dot(b);
  if (std::abs(kb) < 1e-300) {
    throw DesignError("k^T b = 0: no sliding mode exists (1.15)");
  }
  const Eigen::MatrixXd M = Eigen::MatrixXd::Identity(A.rows(), A.cols()) - b * k / kb;  // (1.18)
  return M * A;                                                                          // (1.19a)
}

namespace {

void check_imposed(const std::vector<ImposedGain>& imposed, Eigen::Index n) {
  for (std::size_t i = 0; i < imposed.size(); ++i) {
    if (imposed[i].index < 0 || imposed[i].index >= n) {
      throw DesignError(fmt::format("imposed coefficient index {} is outside the state vector",
                                    imposed[i].index));
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (imposed[j].index == imposed[i].index) {
        throw DesignError("a coefficient is imposed twice");
      }
    }
  }
}

void check_pole_count(std::size_t given, Eigen::Index expected, bool origin_implied) {
  if (static_cast<Eigen::Index>(given) != expected) {
    throw DesignError(fmt::format(
        "{} poles were given but the structure has {} free coefficients, so exactly {} poles "
        "are needed{}",
        given, expected, expected,
        origin_implied ? " (the pole at the origin of the switching surface is implied, 1.37)"
                       : ""));
  }
}

// Coefficient vector of Q shifted by j powers of s, padded to length n + 1.
Eigen::VectorXd shifted(const Eigen::VectorXd& Q, Eigen::Index j, Eigen::Index n) {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(n + 1);
  v.segment(j, Q.size()) = Q;
  return v;
}

Eigen::VectorXd solve_square(const Eigen::MatrixXd& M, const Eigen::VectorXd& rhs,
                             const std::string& failure) {
  if (M.rows() == 0) {
    return Eigen::VectorXd(0);
  }
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
  if (!lu.isInvertible()) {
    throw DesignError(failure);
  }
  return lu.solve(rhs);
}

// Monic polynomial with roots of R*(s) given by its lower coefficients delta (1.64).
Roots roots_of_monic(const Eigen::VectorXd& lower) {
  Eigen::VectorXd R(lower.size() + 1);
  R.head(lower.size()) = lower;
  R(lower.size()) = 1.0;
  return polynomial_roots(R);
}

// Gain rows V_j = shift_j(Q)^T G for j = 0..r, where G maps the characteristic polynomial
// coefficients (length n + 1) to a gain row (1.72).
Eigen::MatrixXd combination_rows(const Eigen::VectorXd& Q, const Eigen::MatrixXd& G,
                                 Eigen::Index r) {
  Eigen::MatrixXd V(r + 1, G.cols());
  for (Eigen::Index j = 0; j <= r; ++j) {
    V.row(j) = shifted(Q, j, G.cols()).transpose() * G;
  }
  return V;
}

Eigen::RowVectorXd combine(const Eigen::MatrixXd& V, const Eigen::VectorXd& delta) {
  Eigen::RowVectorXd k = V.row(V.rows() - 1);  // (1.75)
  for (Eigen::Index j = 0; j < delta.size(); ++j) {
    k += delta(j) * V.row(j);
  }
  return k;
}

const char* const kImposedSingular =
    "the imposed coefficients cannot be met with these poles: S E_b (1.74) is singular";

// The thesis' method for a controllable pair: gains = scale * p^T G with p the coefficients
// of P = Q R. `normalise_first` enforces k_1 = 1 through c (1.38) for the switching law.
PlacementResult place_canonical(const Eigen::MatrixXd& G, const Eigen::VectorXd& Q,
                                const std::vector<ImposedGain>& imposed, bool normalise_first) {
  const auto r = static_cast<Eigen::Index>(imposed.size());
  const Eigen::MatrixXd V = combination_rows(Q, G, r);
  Eigen::MatrixXd M(r, r);
  Eigen::VectorXd rhs(r);
  for (Eigen::Index row = 0; row < r; ++row) {
    const auto [index, value] = imposed[static_cast<std::size_t>(row)];
    for (Eigen::Index j = 0; j < r; ++j) {
      // With c fixed by k_1 = 1: delta^T (S E_b - S e_1 k_b^T) = k_b beta^T e_1 - beta^T E_b.
      M(row, j) = V(j, index) - (normalise_first ? value * V(j, 0) : 0.0);
    }
    rhs(row) = (normalise_first ? value * V(r, 0) : value) - V(r, index);  // (1.74)
  }
  const Eigen::VectorXd delta = solve_square(M, rhs, kImposedSingular);
  Eigen::RowVectorXd k = combine(V, delta);
  if (normalise_first) {
    if (std::abs(k(0)) < 1e-300) {
      throw DesignError(
          "c cannot be chosen so that k_1 = 1 (1.38): the first state does "
          "not enter the switching law");
    }
    k /= k(0);  // c = 1/([alpha^T 1] e_1) (1.38)
  }
  PlacementResult result;
  result.k = k;
  result.resulting_poles = roots_of_monic(delta);
  return result;
}

// Remainder of p (ascending, length n + 1) divided by the monic Q of degree m, as a linear
// map: rem(p) = L p with L of size m x (n + 1).
Eigen::MatrixXd remainder_map(const Eigen::VectorXd& Q, Eigen::Index n) {
  const Eigen::Index m = Q.size() - 1;
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(m, n + 1);
  Eigen::VectorXd r = Eigen::VectorXd::Zero(m);  // remainder of s^i
  for (Eigen::Index i = 0; i <= n; ++i) {
    if (i < m) {
      r.setZero();
      r(i) = 1.0;
    } else {
      const double top = r(m - 1);  // s * r(s): the s^m term folds back through Q
      for (Eigen::Index j = m - 1; j > 0; --j) {
        r(j) = r(j - 1) - top * Q(j);
      }
      r(0) = -top * Q(0);
    }
    L.col(i) = r;
  }
  return L;
}

// Quotient of the monic P (degree n) by the monic Q (degree m), ascending coefficients.
Eigen::VectorXd quotient(Eigen::VectorXd P, const Eigen::VectorXd& Q) {
  const Eigen::Index n = P.size() - 1, m = Q.size() - 1;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n - m + 1);
  for (Eigen::Index i = n; i >= m; --i) {
    const double c = P(i);
    q(i - m) = c;
    P.segment(i - m, m + 1) -= c * Q;
  }
  return q;
}

// P(k) = c0 + C k must be divisible by Q; the imposed gains are fixed, the others solved.
PlacementResult place_by_division(const Eigen::VectorXd& c0, const Eigen::MatrixXd& C,
                                  const Eigen::VectorXd& Q, const std::vector<ImposedGain>& imposed,
                                  const std::string& failure) {
  const Eigen::Index n = C.cols();
  std::vector<bool> is_imposed(static_cast<std::size_t>(n), false);
  Eigen::VectorXd constant = c0;
  for (const auto& g : imposed) {
    is_imposed[static_cast<std::size_t>(g.index)] = true;
    constant += C.col(g.index) * g.value;
  }
  std::vector<Eigen::Index> free;
  for (Eigen::Index j = 0; j < n; ++j) {
    if (!is_imposed[static_cast<std::size_t>(j)]) {
      free.push_back(j);
    }
  }
  // P has C.rows() coefficients (degree C.rows() - 1), not one per gain.
  const Eigen::MatrixXd L = remainder_map(Q, C.rows() - 1);
  Eigen::MatrixXd M(L.rows(), static_cast<Eigen::Index>(free.size()));
  for (std::size_t j = 0; j < free.size(); ++j) {
    M.col(static_cast<Eigen::Index>(j)) = L * C.col(free[j]);
  }
  const Eigen::VectorXd x = solve_square(M, -L * constant, failure);
  Eigen::RowVectorXd k = Eigen::RowVectorXd::Zero(n);
  for (const auto& g : imposed) {
    k(g.index) = g.value;
  }
  for (std::size_t j = 0; j < free.size(); ++j) {
    k(free[j]) = x(static_cast<Eigen::Index>(j));
  }
  PlacementResult result;
  result.k = k;
  const Eigen::VectorXd q = quotient(c0 + C * k.transpose(), Q);
  result.resulting_poles = polynomial_roots(q);
  return result;
}

std::string uncontrollable_failure(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  return fmt::format(
      "the system is not controllable (Q_c (1.35) is singular; uncontrollable modes: {}) and "
      "the free coefficients cannot impose the chosen poles",
      list(uncontrollable_modes(A, b)));
}

}  // namespace

PlacementResult place_switching_law(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                    const Roots& poles, const std::vector<ImposedGain>& imposed) {
  const Eigen::Index n = A.rows();
  check_imposed(imposed, n);
  const auto r = static_cast<Eigen::Index>(imposed.size());
  check_pole_count(poles.size(), n - 1 - r, true);
  for (const auto& g : imposed) {
    if (g.index == 0) {
      throw DesignError(
          "the coefficient k_1 of the state driven by the input cannot be "
          "imposed: it only depends on c (1.5.3)");
    }
  }
  Roots q_roots = poles;
  q_roots.insert(q_roots.begin(), Complex(0.0));  // beta_0 = alpha_0 = 0 (1.65)
  const Eigen::VectorXd Q = polynomial_from_roots(q_roots);
  PlacementResult result;
  if (is_controllable(A, b)) {
    // G: row 0 is zero (alpha_0 = 0 is not used), rows 1..n are E (1.36).
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n + 1, n);
    G.bottomRows(n) = canonical_transformation(A, b, n);
    result = place_canonical(G, Q, imposed, true);
  } else {
    // A* = A - b g^T with g = A^T k / (k^T b); affine in k when only x_1 is driven (4.2.3)
    // and k_1 = 1, so k^T b = b_1 is fixed.
    if (b.tail(n - 1).norm() > 0.0 || b(0) == 0.0) {
      throw DesignError(uncontrollable_failure(A, b));
    }
    // P(s) = s P'(s) for every k with k_1 = 1 (A* is singular), so P' is divided by the
    // polynomial of the chosen poles without the origin.
    const auto acp = affine_characteristic_polynomial(A, b);
    const Eigen::MatrixXd C = acp.adj_b * A.transpose() / b(0);
    std::vector<ImposedGain> fixed = imposed;
    fixed.push_back({0, 1.0});
    result = place_by_division(acp.p0.tail(n), C.bottomRows(n), polynomial_from_roots(poles), fixed,
                               uncontrollable_failure(A, b));
  }
  for (const auto& g : imposed) {
    result.k(g.index) = g.value;  // exact, not rounded
  }
  result.closed_loop_poles = eigenvalues(sliding_mode_matrix(A, b, result.k));
  return result;
}

PlacementResult place_state_feedback(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                     const Roots& poles, const std::vector<ImposedGain>& imposed) {
  const Eigen::Index n = A.rows();
  check_imposed(imposed, n);
  const auto r = static_cast<Eigen::Index>(imposed.size());
  check_pole_count(poles.size(), n - r, false);
  const Eigen::VectorXd Q = polynomial_from_roots(poles);
  PlacementResult result;
  if (is_controllable(A, b)) {
    result = place_canonical(canonical_transformation(A, b, n + 1), Q, imposed, false);
  } else {
    const auto acp = affine_characteristic_polynomial(A, b);
    result = place_by_division(acp.p0, acp.adj_b, Q, imposed, uncontrollable_failure(A, b));
  }
  for (const auto& g : imposed) {
    result.k(g.index) = g.value;  // exact, not rounded
  }
  result.closed_loop_poles = eigenvalues(A - b * result.k);
  return result;
}

}  // namespace slimo::design
