// The state-transition matrix and its integral over a step h (thesis 7.7, 7.8):
//   x(t0 + h) = Phi(h) x(t0) + Psi(h) g,  Phi(h) = e^(A h),  Psi(h) = integral_0^h Phi,
// computed once per matrix and step length, with Psi(h) g once per input level g (the two
// voltages of the bridge, a load torque). SliMoDeSi recomputed them at every change of
// structure (7.4.3); a run alternates between a few structures, so they are kept here,
// a handful of matrices with a handful of levels each, the oldest replaced first.
#pragma once

#include <array>

namespace slimo::plant_models {

class TransitionCache {
 public:
  static constexpr int kMaxStates = 10;
  static constexpr int kMatrices = 8;
  static constexpr int kLevels = 4;
  using Matrix = double[kMaxStates][kMaxStates];

  // The transition of the n x n matrix A over h (||A||_inf h <= 1/4), computed when missing.
  [[nodiscard]] int find(const Matrix& A, int n, double h);
  // x <- Phi(h) x + Psi(h) g with the transition `index` from find().
  void step(int index, const double* g, double* x);
  // How many (matrix, step) pairs and input levels were computed: what the cache saved.
  [[nodiscard]] long matrices_computed() const { return matrices_computed_; }
  [[nodiscard]] long levels_computed() const { return levels_computed_; }

 private:
  struct Level {
    double g[kMaxStates] = {};
    double psi_g[kMaxStates] = {};  // Psi(h) g
  };
  struct Entry {
    int n = 0;  // 0: unused
    double h = 0.0;
    Matrix A = {};
    Matrix phi = {};
    Matrix psi = {};
    std::array<Level, kLevels> levels{};
    int levels_used = 0;
    int next_level = 0;  // replaced next once all are used
    int last_level = 0;  // the level of the last step: looked at first
  };
  const Level& level(Entry& e, const double* g);

  std::array<Entry, kMatrices> entries_{};
  int next_entry_ = 0;
  long matrices_computed_ = 0;
  long levels_computed_ = 0;
};

}  // namespace slimo::plant_models
