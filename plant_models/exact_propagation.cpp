#include "plant_models/exact_propagation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace slimo::plant_models {

namespace {

// c_1 = A x0 + g, c_k = A c_{k-1} / k; N is the state dimension (a compile-time constant for
// the common sizes, so the inner loops unroll). Stops once the terms are negligible at h.
template <int N>
int series(const double (&A)[ExactPropagator::kMaxStates][ExactPropagator::kMaxStates], int n,
           double (&c)[ExactPropagator::kTerms + 1][ExactPropagator::kMaxStates], double h) {
  const int size = N > 0 ? N : n;
  double scale = 1e-300;
  for (int i = 0; i < size; ++i) {
    scale = std::max(scale, std::abs(c[0][i]) + std::abs(c[1][i]) * h);
  }
  double power = h;  // h^k
  for (int k = 2; k <= ExactPropagator::kTerms; ++k) {
    const double inv = 1.0 / k;
    double largest = 0.0;
    for (int i = 0; i < size; ++i) {
      double v = 0.0;
      for (int j = 0; j < size; ++j) {
        v += A[i][j] * c[k - 1][j];
      }
      c[k][i] = v * inv;
      largest = std::max(largest, std::abs(c[k][i]));
    }
    power *= h;
    if (largest * power < 1e-18 * scale) {
      return k;  // the remaining terms are below double rounding
    }
  }
  return ExactPropagator::kTerms;
}

}  // namespace

void ExactPropagator::set_matrix(const StateMatrix& A) {
  n_ = static_cast<int>(A.rows());
  norm_ = 0.0;
  for (int i = 0; i < n_; ++i) {
    double row = 0.0;
    for (int j = 0; j < n_; ++j) {
      A_[i][j] = A(i, j);
      row += std::abs(A_[i][j]);
    }
    norm_ = std::max(norm_, row);
  }
  horizon_ = norm_ > 0.0 ? 0.25 / norm_ : std::numeric_limits<double>::infinity();
}

void ExactPropagator::start(const AffineDynamics& d, const StateVector& x0, double h) {
  set_matrix(d.A);
  start(d.g, x0, h);
}

void ExactPropagator::start(const StateVector& g, const StateVector& x0, double h) {
  for (int i = 0; i < n_; ++i) {
    c_[0][i] = x0(i);
  }
  for (int i = 0; i < n_; ++i) {  // c_1 = A x0 + g
    double v = g(i);
    for (int j = 0; j < n_; ++j) {
      v += A_[i][j] * c_[0][j];
    }
    c_[1][i] = v;
  }
  const double span = std::min(h, horizon_);
  switch (n_) {
    case 3:
      terms_ = series<3>(A_, n_, c_, span);
      break;
    case 4:
      terms_ = series<4>(A_, n_, c_, span);
      break;
    case 6:
      terms_ = series<6>(A_, n_, c_, span);
      break;
    default:
      terms_ = series<0>(A_, n_, c_, span);
      break;
  }
}

StateVector ExactPropagator::state_at(double t) const {
  StateVector x(n_);
  state_at(t, x);
  return x;
}

namespace {

template <int N>
void horner(const double (&c)[ExactPropagator::kTerms + 1][ExactPropagator::kMaxStates], int n,
            int terms, double t, double* out) {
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
}

double ExactPropagator::event_value(const std::array<double, kTerms + 1>& p, double t) const {
  double v = p[static_cast<std::size_t>(terms_)];
  for (int k = terms_ - 1; k >= 0; --k) {
    v = v * t + p[k];
  }
  return v;
}

double ExactPropagator::locate(const std::array<double, kTerms + 1>& p, double lo, double vlo,
                               double hi, double vhi, double tolerance) const {
  // Newton from the secant point, kept inside the bracket [lo, hi] that holds the crossing;
  // the returned time is on the far side of the crossing (the event has happened there).
  const bool before_negative = vlo < 0.0;
  const auto on_before_side = [&](double v) { return before_negative ? v < 0.0 : v > 0.0; };
  double t = lo - vlo * (hi - lo) / (vhi - vlo);
  for (int it = 0; it < 60 && hi - lo > tolerance; ++it) {
    double v = p[static_cast<std::size_t>(terms_)];  // value and slope in one Horner pass
    double slope = 0.0;
    for (int k = terms_ - 1; k >= 0; --k) {
      slope = slope * t + v;
      v = v * t + p[static_cast<std::size_t>(k)];
    }
    if (on_before_side(v)) {
      lo = t;
    } else {
      hi = t;
    }
    double next = slope != 0.0 ? t - v / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) {
      next = 0.5 * (lo + hi);
    }
    if (std::abs(next - t) < 0.25 * tolerance) {  // converged: close the bracket around it
      const double after = next + 0.5 * tolerance;
      if (after <= hi && !on_before_side(event_value(p, after))) {
        return after;
      }
    }
    t = next;
  }
  return hi;
}

std::optional<EventHit> ExactPropagator::first_event(const std::vector<LinearEvent>& events,
                                                     double h) const {
  constexpr int kSamples = 8;           // sign changes searched on h / 8 sub-intervals
  constexpr double kTolerance = 1e-12;  // s
  std::optional<EventHit> best;
  double best_t = h;
  for (const auto& e : events) {
    std::array<double, kTerms + 1> p{};  // the event function as a polynomial in t
    for (int k = 0; k <= terms_; ++k) {
      double v = 0.0;
      for (int i = 0; i < n_; ++i) {
        v += e.a(i) * c_[k][i];
      }
      p[static_cast<std::size_t>(k)] = v;
    }
    p[0] += e.b;
    // One pass for two bounds on [0, best_t]: of the terms after p_0 (no root when |p(0)|
    // exceeds it) and of p' after p_1 (monotonic when |p'(0)| exceeds it).
    double bound = 0.0, rest = 0.0, power = 1.0;
    for (int k = 1; k <= terms_; ++k) {
      const double term = std::abs(p[static_cast<std::size_t>(k)]) * power;  // |p_k| h^(k-1)
      power *= best_t;
      bound += term * best_t;
      rest += k > 1 ? k * term : 0.0;
    }
    if (std::abs(p[0]) > bound) {
      continue;
    }
    const auto crosses = [&](double before, double after) {
      if (e.direction > 0) {
        return before < 0.0 && after >= 0.0;
      }
      if (e.direction < 0) {
        return before > 0.0 && after <= 0.0;
      }
      return (before < 0.0 && after >= 0.0) || (before > 0.0 && after <= 0.0);
    };
    const double v_start = p[0];
    const double v_end = event_value(p, best_t);
    // Monotonic: the end points decide, with a single crossing to locate.
    if (std::abs(p[1]) > rest) {
      if (crosses(v_start, v_end)) {
        best_t = locate(p, 0.0, v_start, best_t, v_end, kTolerance);
        best = EventHit{best_t, e.id};
      }
      continue;
    }
    double t0 = 0.0;
    double v0 = v_start;
    for (int s = 1; s <= kSamples; ++s) {
      const double t1 = best_t * s / kSamples;
      const double v1 = s == kSamples ? v_end : event_value(p, t1);
      if (crosses(v0, v1)) {
        best_t = locate(p, t0, v0, t1, v1, kTolerance);
        best = EventHit{best_t, e.id};
        break;
      }
      t0 = t1;
      v0 = v1;
    }
  }
  return best;
}

}  // namespace slimo::plant_models
