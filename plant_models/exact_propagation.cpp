#include "plant_models/exact_propagation.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

namespace slimo::plant_models {

namespace {

// Below this fraction of the state the last term summed, the neglected ones (each at most
// ||A|| h / (k + 1) <= 1/12 of the one before) add less than a rounding of the largest state.
constexpr double kSeriesTolerance = 0x1p-53;

using Coefficients = double[ExactPropagator::kTerms + 1][ExactPropagator::kMaxStates];
using Magnitudes = double[ExactPropagator::kTerms + 2];

// Sparsity patterns of the SIL's plants: bit j of row i is set where A(i, j) may be nonzero.
// A matrix whose nonzeros all lie inside a pattern takes that pattern's kernels, which skip
// the zeros at compile time (13 products of 36 for the two-mass axis); every structure of the
// plant (a body stuck, the loop sliding) stays inside its pattern, and any other matrix takes
// the dense loops.
template <std::size_t N>
using Pattern = std::array<std::uint16_t, N>;
// The rigid drive (5.47-5.49; states i, n, theta).
constexpr Pattern<3> kRigidPattern{0b011, 0b011, 0b010};
// The two-mass axis (6.48-6.50; states i, m_t, n_M, n_L, theta_M, theta_L).
constexpr Pattern<6> kTwoMassPattern{0b000101, 0b001111, 0b000111, 0b001010, 0b000100, 0b001000};

template <std::size_t N>
bool inside(const TransitionCache::Matrix& A, const Pattern<N>& P) {
  for (std::size_t i = 0; i < N; ++i) {
    for (std::size_t j = 0; j < N; ++j) {
      if (A[i][j] != 0.0 && ((P[i] >> j) & 1U) == 0U) {
        return false;
      }
    }
  }
  return true;
}

// Row I of A times v over the pattern's entries only.
template <std::size_t N, Pattern<N> P, std::size_t I, std::size_t... J>
[[gnu::always_inline]] inline double pattern_row(const double (&A)[N][N], const double* v,
                                                 std::index_sequence<J...> /*all*/) {
  double sum = 0.0;
  ((((P[I] >> J) & 1U) != 0U ? void(sum += A[I][J] * v[J]) : void()), ...);
  return sum;
}

// out = scale A v over the pattern, or out = A v + g when g is given.
template <std::size_t N, Pattern<N> P, std::size_t... I>
[[gnu::always_inline]] inline void pattern_product(const double (&A)[N][N],
                                                   const double* __restrict v, double scale,
                                                   const double* g, double* __restrict out,
                                                   std::index_sequence<I...> /*rows*/) {
  constexpr auto columns = std::make_index_sequence<N>{};
  if (g != nullptr) {
    ((out[I] = g[I] + pattern_row<N, P, I>(A, v, columns)), ...);
  } else {
    ((out[I] = pattern_row<N, P, I>(A, v, columns) * scale), ...);
  }
}

// The matrix in locals: the stores to the coefficients cannot alias it, so it stays in
// registers for all the terms.
template <std::size_t N>
struct LocalMatrix {
  explicit LocalMatrix(const TransitionCache::Matrix& matrix) {
    for (std::size_t i = 0; i < N; ++i) {
      for (std::size_t j = 0; j < N; ++j) {
        A[i][j] = matrix[i][j];
      }
    }
  }
  double A[N][N];
};

// c_0 = x0 and c_1 = A x0 + g, the rate, with ||c_1||_inf; product(v, g, out): out = A v + g.
template <typename Product>
void first_terms(int size, const double* g, const double* x0, Coefficients& c,
                 Magnitudes& magnitude, const Product& product) {
  product(x0, g, c[1]);
  double largest = 0.0;
  for (int i = 0; i < size; ++i) {
    c[0][i] = x0[i];
    largest = std::max(largest, std::abs(c[1][i]));
  }
  magnitude[1] = largest;
}

template <int N>
void first_terms(const TransitionCache::Matrix& A, int n, const double* g, const double* x0,
                 Coefficients& c, Magnitudes& magnitude) {
  const int size = N > 0 ? N : n;
  first_terms(size, g, x0, c, magnitude, [&](const double* v, const double* b, double* out) {
    for (int i = 0; i < size; ++i) {
      double sum = b[i];
      for (int j = 0; j < size; ++j) {
        sum += A[i][j] * v[j];
      }
      out[i] = sum;
    }
  });
}

template <std::size_t N, Pattern<N> P>
void pattern_first_terms(const TransitionCache::Matrix& matrix, const double* g, const double* x0,
                         Coefficients& c, Magnitudes& magnitude) {
  const LocalMatrix<N> m(matrix);
  first_terms(static_cast<int>(N), g, x0, c, magnitude,
              [&](const double* v, const double* b, double* out) {
                pattern_product<N, P>(m.A, v, 1.0, b, out, std::make_index_sequence<N>{});
              });
}

// 1/k for the series' terms: a multiplication instead of a division on every term.
constexpr std::array<double, ExactPropagator::kTerms + 1> kInverse = [] {
  std::array<double, ExactPropagator::kTerms + 1> inv{};
  for (std::size_t k = 1; k < inv.size(); ++k) {
    inv[k] = 1.0 / static_cast<double>(k);
  }
  return inv;
}();

// The size below which a term of the series at h is negligible: kSeriesTolerance of the
// largest state in the plant's own units (weight: the balancing D, x = D z) over [0, h], from
// c_0 and c_1; the terms' norms are in the balanced units, whose decay the horizon proves, and
// D <= 1, so that no state's error exceeds it.
double series_threshold(int size, const double* weight, const double* c0, const double* c1,
                        double h) {
  double scale = 1e-300;
  for (int i = 0; i < size; ++i) {
    scale = std::max(scale, weight[i] * (std::abs(c0[i]) + std::abs(c1[i]) * h));
  }
  return kSeriesTolerance * scale;
}

// Bounds on [0, h] of an event polynomial's terms after p_0, fed |p_k| for k = 1, 2, ... in
// turn (first_event's monotonicity test): of their sum (no root when |p(0)| exceeds it), of
// the derivative's terms after p_1 (monotonic when |p'(0)| exceeds it) and of |p''|. The
// start values carry what a truncated tail may add to each.
struct TermBounds {
  double h;
  double bound = 0.0, rest = 0.0, curvature = 0.0;
  double power = 1.0;  // h^(k-1)
  double lower = 0.0;  // h^(k-2), nothing for k = 1
  void add(int k, double magnitude) {
    bound += magnitude * power * h;
    rest += k > 1 ? k * magnitude * power : 0.0;
    curvature += k * (k - 1) * magnitude * lower;
    lower = power;
    power *= h;
  }
};

// The terms c_k from k = 2 on, until they are negligible at h; returns the number of terms.
// term(k) sets c[k] (c_k = A c_(k-1) / k, or the same from the Taylor matrices).
template <int N, typename Term>
int sum_series(int n, Coefficients& c, Magnitudes& magnitude, double h, const double* weight,
               const Term& term) {
  const int size = N > 0 ? N : n;
  const double threshold = series_threshold(size, weight, c[0], c[1], h);
  double power = h;  // h^k
  for (int k = 2; k <= ExactPropagator::kTerms; ++k) {
    term(k);
    double largest = 0.0;
    for (int i = 0; i < size; ++i) {
      largest = std::max(largest, std::abs(c[k][i]));
    }
    magnitude[k] = largest;
    power *= h;
    if (largest * power < threshold) {
      magnitude[k + 1] = 0.0;
      return k;  // the remaining terms are below double rounding
    }
  }
  magnitude[ExactPropagator::kTerms + 1] = 0.0;
  return ExactPropagator::kTerms;
}

// The series with the dense matrix, of N states (0: n).
template <int N>
int series(const TransitionCache::Matrix& matrix, int n, Coefficients& c, Magnitudes& magnitude,
           double h, const double* weight) {
  constexpr int kLocal = N > 0 ? N : ExactPropagator::kMaxStates;
  const int size = N > 0 ? N : n;
  const LocalMatrix<kLocal> m(matrix);
  return sum_series<N>(n, c, magnitude, h, weight, [&](int k) {
    const double* v = c[k - 1];
    for (int i = 0; i < size; ++i) {
      double sum = m.A[i][0] * v[0];
      for (int j = 1; j < size; ++j) {
        sum += m.A[i][j] * v[j];
      }
      c[k][i] = sum * kInverse[static_cast<std::size_t>(k)];
    }
  });
}

// The rigid drive's series from its Taylor matrices M_k = (D^-1 A D)^(k-1) / k!: c_k = M_k c_1.
// The recursion c_k = A c_(k-1) / k is a chain of dependent products, whose latency is the
// series' cost on so small a state; these terms are independent of each other, so that the
// processor computes them side by side. Nothing depends on theta (column 2 of A is zero),
// so that M_k has two nonzero columns: six products a term.
int rigid_taylor_series(const RigidTaylor& M, Coefficients& c, Magnitudes& magnitude, double h,
                        const double* weight) {
  const double v0 = c[1][0], v1 = c[1][1];
  return sum_series<3>(3, c, magnitude, h, weight, [&](int k) {
    const auto& m = M[static_cast<std::size_t>(k)];
    // All of M_k is read before c_k is written: the stores cannot alias the loads.
    const double i = m[0][0] * v0 + m[0][1] * v1, n = m[1][0] * v0 + m[1][1] * v1,
                 theta = m[2][0] * v0 + m[2][1] * v1;
    c[k][0] = i;
    c[k][1] = n;
    c[k][2] = theta;
  });
}

// M_k = A^(k-1) / k! for k >= 2 (M_0, M_1 unused).
void rigid_taylor_matrices(const TransitionCache::Matrix& A, RigidTaylor& M) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      M[2][i][j] = A[i][j] * 0.5;
    }
  }
  for (std::size_t k = 3; k < M.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        double sum = 0.0;
        for (int m = 0; m < 3; ++m) {
          sum += A[i][m] * M[k - 1][m][j];
        }
        M[k][i][j] = sum * kInverse[k];
      }
    }
  }
}

// ||M_k||_inf, k = 2 ... 16, over the two columns M_k has: ||c_k|| <= ||M_k|| max(|v_0|, |v_1|)
// bounds a term of the series before it is computed (lean_pass).
void rigid_taylor_norms(const RigidTaylor& M,
                        std::array<double, ExactPropagator::kTerms + 2>& norm) {
  norm.fill(0.0);
  for (std::size_t k = 2; k < M.size(); ++k) {
    for (const auto& row : M[k]) {
      norm[k] = std::max(norm[k], std::abs(row[0]) + std::abs(row[1]));
    }
  }
}

// ||M_k||_inf of M_k = A^(k-1) / k!, k = 2 ... 16, of an N-state matrix (M_k = A M_(k-1) / k):
// ||c_k|| <= ||M_k|| ||c_1|| bounds a term of the series before it is computed (lean_pass).
template <std::size_t N>
void taylor_norms(const TransitionCache::Matrix& A,
                  std::array<double, ExactPropagator::kTerms + 2>& norm) {
  norm.fill(0.0);
  double M[N][N], next[N][N];
  for (std::size_t i = 0; i < N; ++i) {
    for (std::size_t j = 0; j < N; ++j) {
      M[i][j] = A[i][j] * 0.5;
    }
  }
  for (std::size_t k = 2;; ++k) {
    for (const auto& row : M) {
      double sum = 0.0;
      for (const double m : row) {
        sum += std::abs(m);
      }
      norm[k] = std::max(norm[k], sum);
    }
    if (k == ExactPropagator::kTerms) {
      return;
    }
    for (std::size_t i = 0; i < N; ++i) {
      for (std::size_t j = 0; j < N; ++j) {
        double sum = 0.0;
        for (std::size_t m = 0; m < N; ++m) {
          sum += A[i][m] * M[m][j];
        }
        next[i][j] = sum * kInverse[k + 1];
      }
    }
    std::copy(&next[0][0], &next[0][0] + N * N, &M[0][0]);
  }
}

// The series over a sparsity pattern.
template <std::size_t N, Pattern<N> P>
int pattern_series(const TransitionCache::Matrix& matrix, Coefficients& c, Magnitudes& magnitude,
                   double h, const double* weight) {
  const LocalMatrix<N> m(matrix);
  return sum_series<static_cast<int>(N)>(static_cast<int>(N), c, magnitude, h, weight, [&](int k) {
    pattern_product<N, P>(m.A, c[k - 1], kInverse[static_cast<std::size_t>(k)], nullptr, c[k],
                          std::make_index_sequence<N>{});
  });
}

// Off-diagonal 1-norms of row i and column i of D^-1 A D.
std::pair<double, double> off_diagonal(const TransitionCache::Matrix& A, const double* d, int n,
                                       int i) {
  double row = 0.0, column = 0.0;
  for (int j = 0; j < n; ++j) {
    if (j != i) {
      row += std::abs(A[i][j]) * d[j] / d[i];
      column += std::abs(A[j][i]) * d[i] / d[j];
    }
  }
  return {row, column};
}

// A diagonal similarity D^-1 A D of powers of two (Parlett and Reinsch's balancing, as
// LAPACK's gebal), which changes no rounding of the series: the per-unit models mix rates of
// very different size (di/dt from n is 1/(r_a T_a), dn/dt from i is 1/T_m), so that
// ||A||_inf is far above the spectral radius and the horizon 1/(4 ||A||) far too short. A
// state nothing depends on (theta) is scaled until its row is no longer the largest. D is
// normalised to max d_i = 1.
void balance(const TransitionCache::Matrix& A, int n, double* d) {
  for (int i = 0; i < n; ++i) {
    d[i] = 1.0;
  }
  for (int sweep = 0; sweep < 32; ++sweep) {  // converges in a few; bounded for safety
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      auto [row, column] = off_diagonal(A, d, n, i);
      if (row == 0.0 || column == 0.0) {
        continue;
      }
      const double sum = row + column;
      double f = 1.0;
      while (column < row / 2.0 && f < 0x1p30) {
        f *= 2.0;
        column *= 4.0;
      }
      while (column >= row * 2.0 && f > 0x1p-30) {
        f /= 2.0;
        column /= 4.0;
      }
      if ((column + row) / f < 0.95 * sum) {
        d[i] *= f;
        changed = true;
      }
    }
    if (!changed) {
      break;
    }
  }
  double largest_row = 0.0;  // of the states something depends on
  for (int i = 0; i < n; ++i) {
    if (off_diagonal(A, d, n, i).second > 0.0) {
      largest_row = std::max(largest_row, off_diagonal(A, d, n, i).first + std::abs(A[i][i]));
    }
  }
  for (int i = 0; i < n; ++i) {
    auto [row, column] = off_diagonal(A, d, n, i);
    while (column == 0.0 && row > largest_row && largest_row > 0.0 && d[i] < 0x1p30) {
      d[i] *= 2.0;  // row i of D^-1 A D halves
      row /= 2.0;
    }
  }
  double top = 0.0;
  for (int i = 0; i < n; ++i) {
    top = std::max(top, d[i]);
  }
  for (int i = 0; i < n; ++i) {
    d[i] /= top;  // a power of two: exact
  }
}

}  // namespace

void ExactPropagator::set_matrix(const StateMatrix& A) {
  n_ = static_cast<int>(A.rows());
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) {
      A_[i][j] = A(i, j);
    }
  }
  balance(A_, n_, d_);
  norm_ = 0.0;
  for (int i = 0; i < n_; ++i) {
    inverse_d_[i] = 1.0 / d_[i];
    double row = 0.0;
    for (int j = 0; j < n_; ++j) {
      A_[i][j] = A_[i][j] * d_[j] * inverse_d_[i];  // D^-1 A D, exactly
      row += std::abs(A_[i][j]);
    }
    norm_ = std::max(norm_, row);
  }
  horizon_ = norm_ > 0.0 ? 0.25 / norm_ : std::numeric_limits<double>::infinity();
  transition_ = -1;
  kernel_ = n_ == 3 && inside(A_, kRigidPattern)     ? Kernel::Rigid
            : n_ == 6 && inside(A_, kTwoMassPattern) ? Kernel::TwoMass
                                                     : Kernel::Dense;
  if (kernel_ == Kernel::Rigid) {
    rigid_taylor_matrices(A_, taylor_);
    rigid_taylor_norms(taylor_, taylor_norm_);
  } else if (kernel_ == Kernel::TwoMass) {
    taylor_norms<6>(A_, taylor_norm_);
  }
}

void ExactPropagator::start(const AffineDynamics& d, const StateVector& x0, double h) {
  set_matrix(d.A);
  start(d.g, x0, h);
}

void ExactPropagator::start(const StateVector& g, const StateVector& x0, double h) {
  begin_series(g, x0);
  finish_series(h);
}

void ExactPropagator::begin_series(const StateVector& g, const StateVector& x0) {
  double z0[kMaxStates], w[kMaxStates];  // in the balanced coordinates: z = D^-1 x
  for (int i = 0; i < n_; ++i) {
    z0[i] = x0(i) * inverse_d_[i];
    w[i] = g(i) * inverse_d_[i];
  }
  if (kernel_ == Kernel::Rigid) {
    pattern_first_terms<3, kRigidPattern>(A_, w, z0, c_, magnitude_);
    return;
  }
  if (kernel_ == Kernel::TwoMass) {
    pattern_first_terms<6, kTwoMassPattern>(A_, w, z0, c_, magnitude_);
    return;
  }
  switch (n_) {
    case 3:
      first_terms<3>(A_, n_, w, z0, c_, magnitude_);
      break;
    case 4:
      first_terms<4>(A_, n_, w, z0, c_, magnitude_);
      break;
    case 6:
      first_terms<6>(A_, n_, w, z0, c_, magnitude_);
      break;
    default:
      first_terms<0>(A_, n_, w, z0, c_, magnitude_);
      break;
  }
}

void ExactPropagator::finish_series(double h) {
  const double span = std::min(h, horizon_);
  if (kernel_ == Kernel::Rigid) {
    terms_ = rigid_taylor_series(taylor_, c_, magnitude_, span, d_);
    return;
  }
  if (kernel_ == Kernel::TwoMass) {
    terms_ = pattern_series<6, kTwoMassPattern>(A_, c_, magnitude_, span, d_);
    return;
  }
  switch (n_) {
    case 3:
      terms_ = series<3>(A_, n_, c_, magnitude_, span, d_);
      break;
    case 4:
      terms_ = series<4>(A_, n_, c_, magnitude_, span, d_);
      break;
    case 6:
      terms_ = series<6>(A_, n_, c_, magnitude_, span, d_);
      break;
    default:
      terms_ = series<0>(A_, n_, c_, magnitude_, span, d_);
      break;
  }
}

namespace {

// With c_1 = A x + g and z = ||A|| t <= 1/4 on [0, h]: ||x(t) - x - c_1 t|| <= ||c_1|| t
// (e^z - 1 - z) / z <= 0.137 ||c_1|| t, so an event function a x + b moves by at most
// h (|a c_1| + 0.14 ||a||_1 ||c_1||) and cannot reach zero from further away. slope = a c_1,
// a_norm = ||a||_1 and rate = ||c_1||, all in the balanced coordinates.
double reach(double slope, double a_norm, double rate, double h) {
  return h * (std::abs(slope) + 0.14 * a_norm * rate);
}

template <int N>
bool no_event_within(const Coefficients& c, int n, double rate_norm,
                     const std::vector<LinearEvent>& events, double h, const double* d) {
  const int size = N > 0 ? N : n;
  for (const auto& e : events) {
    const double* a = e.a.data();
    double value = e.b, slope = 0.0, a_norm = 0.0;
    for (int i = 0; i < size; ++i) {
      const double ad = a[i] * d[i];  // a D: the event's row in the balanced coordinates
      value += ad * c[0][i];
      slope += ad * c[1][i];
      a_norm += std::abs(ad);
    }
    if (std::abs(value) <= reach(slope, a_norm, rate_norm, h)) {
      return false;
    }
  }
  return true;
}

}  // namespace

bool ExactPropagator::no_event_within_horizon(const std::vector<LinearEvent>& events) const {
  switch (n_) {
    case 3:
      return no_event_within<3>(c_, n_, magnitude_[1], events, horizon_, d_);
    case 4:
      return no_event_within<4>(c_, n_, magnitude_[1], events, horizon_, d_);
    case 6:
      return no_event_within<6>(c_, n_, magnitude_[1], events, horizon_, d_);
    default:
      return no_event_within<0>(c_, n_, magnitude_[1], events, horizon_, d_);
  }
}

bool ExactPropagator::start_or_step(const StateVector& g, StateVector& x, double h,
                                    const std::vector<LinearEvent>& events) {
  begin_series(g, x);
  if (h > horizon_ && std::isfinite(horizon_) && no_event_within_horizon(events)) {
    if (transition_ < 0) {  // the matrix is new since the last cached step
      transition_ = cache_.find(A_, n_, horizon_);
    }
    double z[kMaxStates], w[kMaxStates];
    for (int i = 0; i < n_; ++i) {
      z[i] = x(i) * inverse_d_[i];
      w[i] = g(i) * inverse_d_[i];
    }
    cache_.step(transition_, w, z);
    for (int i = 0; i < n_; ++i) {
      x(i) = z[i] * d_[i];
    }
    return true;
  }
  finish_series(h);
  return false;
}

StateVector ExactPropagator::state_at(double t) const {
  StateVector x(n_);
  state_at(t, x);
  return x;
}

namespace {

// p_0 + p_1 t + ... + p_degree t^degree by Horner's rule.
double polynomial(const std::array<double, ExactPropagator::kTerms + 1>& p, int degree, double t) {
  double v = p[static_cast<std::size_t>(degree)];
  for (int k = degree - 1; k >= 0; --k) {
    v = v * t + p[static_cast<std::size_t>(k)];
  }
  return v;
}

// An event's row a by its nonzero entries: most events depend on one state (s on the current,
// a body's speed, the transmitted torque), so that projecting on them is one product a term.
struct SparseRow {
  // a D, the row in the balanced coordinates of the series (d: the balancing).
  SparseRow(const double* a, const double* d, int size) {
    for (int i = 0; i < size; ++i) {
      if (a[i] != 0.0) {
        index[count] = i;
        value[count] = a[i] * d[i];
        norm += std::abs(value[count++]);
      }
    }
  }
  // p_k = a c_k for k in [from, to]: the event function a x(t) as a polynomial in t.
  void project(const Coefficients& c, int from, int to,
               std::array<double, ExactPropagator::kTerms + 1>& p) const {
    for (int k = from; k <= to; ++k) {
      double v = 0.0;
      for (int m = 0; m < count; ++m) {
        v += value[m] * c[k][index[m]];
      }
      p[static_cast<std::size_t>(k)] = v;
    }
  }
  int index[ExactPropagator::kMaxStates] = {};
  double value[ExactPropagator::kMaxStates] = {};
  int count = 0;
  double norm = 0.0;  // ||a||_1
};

template <int N>
void horner(const Coefficients& c, int n, int terms, double t, double* out) {
  const int size = N > 0 ? N : n;
  double v[ExactPropagator::kMaxStates];
  for (int i = 0; i < size; ++i) {
    v[i] = c[terms][i];
  }
  for (int k = terms - 1; k >= 0; --k) {  // Horner
    for (int i = 0; i < size; ++i) {
      v[i] = v[i] * t + c[k][i];
    }
  }
  for (int i = 0; i < size; ++i) {
    out[i] = v[i];
  }
}

// Whether an event function of this direction (+1 rising, -1 falling, 0 either) crosses zero
// from `before` to `after`.
bool crosses(int direction, double before, double after) {
  const bool rises = before < 0.0 && after >= 0.0, falls = before > 0.0 && after <= 0.0;
  return direction > 0 ? rises : direction < 0 ? falls : rises || falls;
}

}  // namespace

void ExactPropagator::state_at(double t, StateVector& out) const {
  out.resize(n_);
  switch (n_) {
    case 3:
      horner<3>(c_, n_, terms_, t, out.data());
      break;
    case 4:
      horner<4>(c_, n_, terms_, t, out.data());
      break;
    case 6:
      horner<6>(c_, n_, terms_, t, out.data());
      break;
    default:
      horner<0>(c_, n_, terms_, t, out.data());
      break;
  }
  for (int i = 0; i < n_; ++i) {
    out(i) *= d_[i];  // x = D z
  }
}

double ExactPropagator::event_value(const std::array<double, kTerms + 1>& p, double t) const {
  return polynomial(p, terms_, t);
}

// Newton from the secant point, kept inside the bracket [lo, hi] that holds the crossing;
// the returned time is on the far side of the crossing (the event has happened there).
template <typename Evaluate>
double ExactPropagator::newton_in_bracket(const Evaluate& evaluate, const Bracket& b,
                                          const MonotonicBounds& bounds, double tolerance) {
  double lo = b.lo, hi = b.hi;
  const bool before_negative = b.vlo < 0.0;
  const auto on_before_side = [&](double v) { return before_negative ? v < 0.0 : v > 0.0; };
  // On a monotonic bracket (|p'| >= slope_min, |p''| <= curvature_max) the Newton step from t
  // lands within curvature_max / (2 slope_min) (|p(t)| / slope_min)^2 of the root, and the
  // truncated degree moves the root by at most truncation / slope_min: once both fit in a
  // quarter of the tolerance, the next iterate is the answer without another evaluation.
  // The bracket follows the truncated polynomial; its root is at most `shift` from the
  // trajectory's, so a returned time is moved on by it (and kept within the interval).
  const bool bounded = bounds.slope_min > 0.0;
  const double quadratic = bounded ? bounds.curvature_max / (2.0 * bounds.slope_min) : 0.0;
  const double shift = bounded ? bounds.truncation / bounds.slope_min : 0.0;
  const double budget = 0.25 * tolerance - shift;
  double t = lo - b.vlo * (hi - lo) / (b.vhi - b.vlo);
  for (int it = 0; it < 60 && hi - lo > tolerance; ++it) {
    const auto [v, slope] = evaluate(t);
    if (on_before_side(v)) {
      lo = t;
    } else {
      hi = t;
    }
    double next = slope != 0.0 ? t - v / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) {
      next = 0.5 * (lo + hi);
    } else if (bounded) {
      const double error = v / bounds.slope_min;
      if (quadratic * error * error <= budget) {
        return std::min(next + 0.5 * tolerance, b.hi);
      }
    }
    if (std::abs(next - t) < 0.25 * tolerance) {  // converged: close the bracket around it
      const double after = next + 0.5 * tolerance;
      if (after <= hi && !on_before_side(evaluate(after).first)) {
        return std::min(after + shift, b.hi);
      }
    }
    t = next;
  }
  return std::min(hi + shift, b.hi);
}

double ExactPropagator::locate(const std::array<double, kTerms + 1>& p, int degree,
                               const Bracket& b, const MonotonicBounds& bounds,
                               double tolerance) const {
  return newton_in_bracket(
      [&](double t) {
        double v = p[static_cast<std::size_t>(degree)];  // value and slope in one Horner pass
        double slope = 0.0;
        for (int k = degree - 1; k >= 0; --k) {
          slope = slope * t + v;
          v = v * t + p[static_cast<std::size_t>(k)];
        }
        return std::pair{v, slope};
      },
      b, bounds, tolerance);
}

std::optional<EventHit> ExactPropagator::first_event(const std::vector<LinearEvent>& events,
                                                     double h) const {
  switch (n_) {
    case 3:
      return first_event_sized<3>(events, h);
    case 4:
      return first_event_sized<4>(events, h);
    case 6:
      return first_event_sized<6>(events, h);
    default:
      return first_event_sized<0>(events, h);
  }
}

template <int N>
std::optional<EventHit> ExactPropagator::first_event_sized(const std::vector<LinearEvent>& events,
                                                           double h) const {
  const int size = N > 0 ? N : n_;
  constexpr int kSamples = 8;  // sign changes searched on h / 8 sub-intervals
  std::optional<EventHit> best;
  double best_t = h;
  for (const auto& e : events) {
    const SparseRow row(e.a.data(), d_, size);
    const auto project = [&](int from, int to, std::array<double, kTerms + 1>& p) {
      row.project(c_, from, to, p);
    };
    const double a_norm = row.norm;
    // The event function as a polynomial in t; each coefficient is set before it is read.
    std::array<double, kTerms + 1> p;  // NOLINT(cppcoreguidelines-pro-type-member-init)
    project(0, 1, p);
    p[0] += e.b;
    // Far from zero: the bound of no_event_within (the state moves from x + c_1 t by at most
    // 0.137 ||c_1|| t on [0, best_t] <= horizon) rules the event out before any more terms.
    if (std::abs(p[0]) > reach(p[1], a_norm, magnitude_[1], best_t)) {
      continue;
    }
    // The polynomial is searched to the lowest degree whose remaining terms stay under 2 % of
    // the tolerance times |p'(0)| (locate() counts what they may move the root). On [0, best_t] <=
    // horizon each ||c_k|| t^k is at most 1/12 of the one before, so ||a||_1 ||c_(d+1)|| t^(d+1)
    // bounds those terms within 1.5 (their first and second derivatives within 1.5 (d+1) / t
    // and 1.5 (d+1) d / t^2).
    double power = best_t;  // best_t^(degree+1)
    int degree = 1;
    while (degree < terms_ && 1.5 * a_norm * magnitude_[degree + 1] * power * best_t >
                                  0.02 * kEventTolerance * std::abs(p[1])) {
      ++degree;
      power *= best_t;
    }
    const double truncation = 1.5 * a_norm * magnitude_[degree + 1] * power * best_t;
    project(2, degree, p);
    // Bounds on [0, best_t]: of the terms after p_0 (no root when |p(0)| exceeds it), of p'
    // after p_1 (monotonic when |p'(0)| exceeds it) and of |p''|.
    const double rest = truncation * (degree + 1) / best_t;
    TermBounds b{best_t, truncation, rest, rest * degree / best_t};
    for (int k = 1; k <= degree; ++k) {
      b.add(k, std::abs(p[static_cast<std::size_t>(k)]));
    }
    if (std::abs(p[0]) > b.bound) {
      continue;
    }
    const double v_start = p[0];
    const double slope_min = std::abs(p[1]) - b.rest;
    const double curvature = b.curvature;
    // Monotonic: the end points decide, with a single crossing to locate.
    if (slope_min > 0.0) {
      double v_end = polynomial(p, degree, best_t);
      if (std::abs(v_end) <= truncation) {  // too close to zero to decide on the truncation
        project(degree + 1, terms_, p);
        v_end = event_value(p, best_t);
      }
      if (crosses(e.direction, v_start, v_end)) {
        best_t = locate(p, degree, {0.0, v_start, best_t, v_end},
                        {slope_min, curvature, truncation}, kEventTolerance);
        best = EventHit{best_t, e.id};
      }
      continue;
    }
    project(degree + 1, terms_, p);
    const double v_end = event_value(p, best_t);
    double t0 = 0.0;
    double v0 = v_start;
    for (int s = 1; s <= kSamples; ++s) {
      const double t1 = best_t * s / kSamples;
      const double v1 = s == kSamples ? v_end : event_value(p, t1);
      if (crosses(e.direction, v0, v1)) {
        best_t = locate(p, terms_, {t0, v0, t1, v1}, {}, kEventTolerance);
        best = EventHit{best_t, e.id};
        break;
      }
      t0 = t1;
      v0 = v1;
    }
  }
  return best;
}

ExactPropagator::Pass ExactPropagator::advance(const StateVector& g, StateVector& x, double h,
                                               const std::vector<LinearEvent>& events) {
  Pass pass;
  if (h <= horizon_ && ((kernel_ == Kernel::Rigid && lean_pass<3>(g, x, h, events, pass)) ||
                        (kernel_ == Kernel::TwoMass && lean_pass<6>(g, x, h, events, pass)))) {
    ++lean_passes_;
    return pass;
  }
  if (start_or_step(g, x, h, events)) {
    return {Pass::End::Step, horizon_, 0};
  }
  const double span = std::min(h, horizon_);
  const auto hit = first_event(events, span);
  state_at(hit ? hit->t : span, x);
  return hit ? Pass{Pass::End::Event, hit->t, hit->id} : Pass{Pass::End::Span, span, 0};
}

namespace {

// Estrin's scheme: sum over k < N of a[k stride] t^k, from the powers pw[j] = t^(2^j). The
// halves are independent, so that the latency is that of about log2 N products rather than
// Horner's chain of N (the passes of a run wait on it: the event time, then the state there).
template <int N>
[[gnu::always_inline]] inline double estrin(const double* a, std::ptrdiff_t stride,
                                            const double* pw) {
  if constexpr (N == 1) {
    return a[0];
  } else {
    constexpr int kHalf = static_cast<int>(std::bit_floor(static_cast<unsigned>(N - 1)));
    constexpr int kPower = std::countr_zero(static_cast<unsigned>(kHalf));
    return estrin<kHalf>(a, stride, pw) +
           pw[kPower] * estrin<N - kHalf>(a + kHalf * stride, stride, pw);
  }
}

// t^(2^j) for j < the powers Estrin's scheme needs for N coefficients.
template <int N>
[[gnu::always_inline]] inline void estrin_powers(double t, double* pw) {
  constexpr int kPowers = static_cast<int>(std::bit_width(static_cast<unsigned>(N - 1)));
  pw[0] = t;
  for (int j = 1; j < kPowers; ++j) {
    pw[j] = pw[j - 1] * pw[j - 1];
  }
}

// The sparsity pattern of a lean kernel's states: the rigid drive's or the two-mass axis'.
template <int N>
constexpr auto kLeanPattern = [] {
  if constexpr (N == 3) {
    return kRigidPattern;
  } else {
    return kTwoMassPattern;
  }
}();

}  // namespace

template <int N>
struct ExactPropagator::LeanStart {
  double z[N] = {}, v[N] = {};  // c_0 = z, c_1 = v = A z + w
  double rate = 0.0, h = 0.0;   // ||v||_inf; the span
};

// The general path's series, event search and state at the event in plain locals, for the
// passes that make nearly all of a run: the rigid drive's or the two-mass axis' states, any
// events, h within the horizon. The argument is the general one:
// - the terms: ||c_k|| h^k <= ||M_k|| ||c_1|| h^k, from the Taylor matrices' norms (over the
//   columns M_k has), stops the series where sum_series would at the latest (a bound of the
//   term it tests);
// - each event function p = a z + b is first ruled out, as first_event does, when it is
//   further from zero than the rate can carry it in h; else it is searched on all the terms
//   (nothing truncated) with first_event's bounds on [0, h]: no crossing when |p(0)| exceeds
//   the rest of the polynomial, else a monotonic p (|p'(0)| above the bound of p' - p'(0))
//   crosses at most once, decided by the end points and located by locate(); the earliest
//   crossing ends the pass. A p not known monotonic goes back to the general path, which
//   samples it.
template <int N>
bool ExactPropagator::lean_pass(const StateVector& g, StateVector& x, double h,
                                const std::vector<LinearEvent>& events, Pass& out) {
  LeanStart<N> f;
  double w[N];
  for (int i = 0; i < N; ++i) {  // balanced: z = D^-1 x
    f.z[i] = x(i) * inverse_d_[i];
    w[i] = g(i) * inverse_d_[i];
  }
  pattern_product<N, kLeanPattern<N>>(LocalMatrix<N>(A_).A, f.z, 1.0, w, f.v,
                                      std::make_index_sequence<N>{});
  for (int i = 0; i < N; ++i) {
    f.rate = std::max(f.rate, std::abs(f.v[i]));
  }
  // ||v|| over the columns the Taylor matrices have: the rigid drive's lack theta's.
  const double columns = N == 3 ? std::max(std::abs(f.v[0]), std::abs(f.v[1])) : f.rate;
  const double threshold = series_threshold(N, d_, f.z, f.v, h);
  int terms = 2;
  double power = h * h;
  while (terms < kTerms &&
         taylor_norm_[static_cast<std::size_t>(terms)] * columns * power >= threshold) {
    ++terms;
    power *= h;
  }
  f.h = h;
  // The instantiations K = 2 ... kTerms, indexed by the number of terms.
  using Series = bool (ExactPropagator::*)(const LeanStart<N>&, const std::vector<LinearEvent>&,
                                           StateVector&, Pass&) const;
  static constexpr auto kSeries = []<int... K>(std::integer_sequence<int, K...> /*terms*/) {
    return std::array<Series, sizeof...(K)>{&ExactPropagator::lean_series<N, K + 2>...};
  }
  (std::make_integer_sequence<int, kTerms - 1>{});
  return (this->*kSeries[static_cast<std::size_t>(terms - 2)])(f, events, x, out);
}

// lean_pass' series of K terms: every loop over the terms unrolled.
template <int N, int K>
bool ExactPropagator::lean_series(const LeanStart<N>& f, const std::vector<LinearEvent>& events,
                                  StateVector& x, Pass& out) const {
  const double h = f.h;
  [[maybe_unused]] const LocalMatrix<N> matrix(A_);  // the two-mass series' recursion reads it
  double c[K + 1][N];
  for (int i = 0; i < N; ++i) {
    c[0][i] = f.z[i];
    c[1][i] = f.v[i];
  }
#pragma GCC unroll 16
  for (int k = 2; k <= K; ++k) {
    if constexpr (N == 3) {
      // c_k = M_k c_1: independent terms, which the processor computes side by side (the
      // recursion is a chain of dependent products, whose latency is the cost on 3 states).
      const auto& M = taylor_[static_cast<std::size_t>(k)];
      for (int i = 0; i < N; ++i) {
        c[k][i] = M[i][0] * f.v[0] + M[i][1] * f.v[1];
      }
    } else {  // c_k = A c_(k-1) / k over the pattern
      pattern_product<N, kLeanPattern<N>>(matrix.A, c[k - 1], kInverse[static_cast<std::size_t>(k)],
                                          nullptr, c[k], std::make_index_sequence<N>{});
    }
  }
  double t_end = h;
  out = {Pass::End::Span, h, 0};
  // One event's search, its polynomial's terms from at(k) = p_k; false when the event
  // function is not known monotonic on [0, h].
  const auto search = [&](const LinearEvent& e, double row_norm, const auto& at) {
    std::array<double, kTerms + 1> p;  // NOLINT(cppcoreguidelines-pro-type-member-init)
    p[0] = at(0) + e.b;
    p[1] = at(1);
    if (std::abs(p[0]) > reach(p[1], row_norm, f.rate, h)) {  // first_event's test
      return true;
    }
    TermBounds b{h};  // first_event's, with nothing truncated
    b.add(1, std::abs(p[1]));
    double v_end = p[1] * h;  // p(h) - p_0, from the same powers (no Horner chain to wait on)
#pragma GCC unroll 16
    for (int k = 2; k <= K; ++k) {
      const double term = p[static_cast<std::size_t>(k)] = at(k);
      b.add(k, std::abs(term));
      v_end += term * b.power;  // b.power: h^k once term k is in
    }
    v_end += p[0];
    if (std::abs(p[0]) > b.bound) {
      return true;
    }
    const double slope_min = std::abs(p[1]) - b.rest;
    if (slope_min <= 0.0) {
      return false;
    }
    if (crosses(e.direction, p[0], v_end)) {
      double slope[K];  // p' = sum of (k + 1) p_(k+1) t^k
      for (int k = 0; k < K; ++k) {
        slope[k] = (k + 1) * p[static_cast<std::size_t>(k) + 1];
      }
      const auto evaluate = [&](double t) {
        double pw[5];
        estrin_powers<K + 1>(t, pw);
        return std::pair{estrin<K + 1>(p.data(), 1, pw), estrin<K>(slope, 1, pw)};
      };
      const double t = newton_in_bracket(evaluate, {0.0, p[0], h, v_end},
                                         {slope_min, b.curvature, 0.0}, kEventTolerance);
      if (t < t_end || out.end == Pass::End::Span) {
        t_end = t;
        out = {Pass::End::Event, t, e.id};
      }
    }
    return true;
  };
  for (const auto& e : events) {
    const SparseRow row(e.a.data(), d_, N);
    // Most events depend on one state (the comparator's s on the current, a body's speed).
    const bool known =
        row.count == 1
            ? search(e, row.norm,
                     [&, i = row.index[0], a = row.value[0]](int k) { return a * c[k][i]; })
            : search(e, row.norm, [&](int k) {
                double v = 0.0;
                for (int m = 0; m < row.count; ++m) {
                  v += row.value[m] * c[k][row.index[m]];
                }
                return v;
              });
    if (!known) {
      return false;
    }
  }
  if constexpr (N == 3) {  // by Estrin's scheme: the three states' chains are what a pass waits on
    double pw[5];
    estrin_powers<K + 1>(t_end, pw);
    for (int i = 0; i < N; ++i) {
      x(i) = estrin<K + 1>(&c[0][i], N, pw) * d_[i];
    }
  } else {  // by Horner's rule: six chains side by side already fill the processor (Estrin's
            // scheme measured 9 % slower on the two-mass axis)
    double state[N];
    for (int i = 0; i < N; ++i) {
      state[i] = c[K][i];
    }
#pragma GCC unroll 16
    for (int k = K - 1; k >= 0; --k) {
      for (int i = 0; i < N; ++i) {
        state[i] = state[i] * t_end + c[k][i];
      }
    }
    for (int i = 0; i < N; ++i) {
      x(i) = state[i] * d_[i];
    }
  }
  return true;
}

}  // namespace slimo::plant_models
