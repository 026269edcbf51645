#include "plant_models/transition_cache.hpp"

#include <algorithm>
#include <cmath>

namespace slimo::plant_models {

namespace {

// Phi(h) = sum (A h)^k / k!, Psi(h) = h sum (A h)^k / (k+1)! (7.7, 7.8). With ||A h|| <= 1/4
// each term is at most 1/4 of the one before; the sum stops below 2^-56 of Phi ~ 1.
void transition_matrices(const TransitionCache::Matrix& A, int n, double h,
                         TransitionCache::Matrix& phi, TransitionCache::Matrix& psi) {
  TransitionCache::Matrix term = {};  // (A h)^k / k!
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      term[i][j] = i == j ? 1.0 : 0.0;
      phi[i][j] = term[i][j];
      psi[i][j] = h * term[i][j];
    }
  }
  constexpr int kMaxTerms = 40;
  for (int k = 1; k <= kMaxTerms; ++k) {
    TransitionCache::Matrix next = {};
    double largest = 0.0;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        double v = 0.0;
        for (int m = 0; m < n; ++m) {
          v += term[i][m] * A[m][j];
        }
        next[i][j] = v * h / k;
        phi[i][j] += next[i][j];
        psi[i][j] += next[i][j] * h / (k + 1);
        largest = std::max(largest, std::abs(next[i][j]));
      }
    }
    if (largest < 0x1p-56) {
      return;
    }
    std::copy(&next[0][0], &next[0][0] + TransitionCache::kMaxStates * TransitionCache::kMaxStates,
              &term[0][0]);
  }
}

bool same_matrix(const TransitionCache::Matrix& a, const TransitionCache::Matrix& b, int n) {
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (a[i][j] != b[i][j]) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace

int TransitionCache::find(const Matrix& A, int n, double h) {
  for (std::size_t k = 0; k < entries_.size(); ++k) {
    const Entry& e = entries_[k];
    if (e.n == n && e.h == h && same_matrix(e.A, A, n)) {
      return static_cast<int>(k);
    }
  }
  const int index = next_entry_;
  next_entry_ = (next_entry_ + 1) % kMatrices;
  Entry& e = entries_[static_cast<std::size_t>(index)];
  e = Entry{};
  e.n = n;
  e.h = h;
  for (int i = 0; i < n; ++i) {
    std::copy(A[i], A[i] + n, e.A[i]);
  }
  transition_matrices(A, n, h, e.phi, e.psi);
  ++matrices_computed_;
  return index;
}

const TransitionCache::Level& TransitionCache::level(Entry& e, const double* g) {
  if (e.levels_used > 0) {
    const Level& last = e.levels[static_cast<std::size_t>(e.last_level)];
    if (std::equal(g, g + e.n, last.g)) {
      return last;
    }
  }
  for (int k = 0; k < e.levels_used; ++k) {
    const Level& l = e.levels[static_cast<std::size_t>(k)];
    if (std::equal(g, g + e.n, l.g)) {
      e.last_level = k;
      return l;
    }
  }
  const int slot = e.levels_used < kLevels ? e.levels_used++ : e.next_level;
  e.next_level = (slot + 1) % kLevels;
  e.last_level = slot;
  Level& l = e.levels[static_cast<std::size_t>(slot)];
  for (int i = 0; i < e.n; ++i) {
    l.g[i] = g[i];
    double v = 0.0;
    for (int j = 0; j < e.n; ++j) {
      v += e.psi[i][j] * g[j];
    }
    l.psi_g[i] = v;
  }
  ++levels_computed_;
  return l;
}

void TransitionCache::step(int index, const double* g, double* x) {
  Entry& e = entries_[static_cast<std::size_t>(index)];
  const Level& l = level(e, g);
  double next[kMaxStates];
  for (int i = 0; i < e.n; ++i) {
    double v = l.psi_g[i];
    for (int j = 0; j < e.n; ++j) {
      v += e.phi[i][j] * x[j];
    }
    next[i] = v;
  }
  std::copy(next, next + e.n, x);
}

}  // namespace slimo::plant_models
