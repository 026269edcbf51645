// Exact propagation of a piecewise-affine system between events (thesis 7.4.3) and the
// location of the next event on the exact trajectory.
//
// Between events the closed loop is dx/dt = A x + g with A, g constant, so
//   x(t) = Phi(t) x0 + Psi(t) g = sum_k c_k t^k,  c_0 = x0, c_1 = A x0 + g, c_k = A c_{k-1} / k,
// the state-transition matrix and its integral (7.7, 7.8) applied to x0 and g. The series is
// summed in balanced coordinates z = D^-1 x (D diagonal, powers of two: no rounding changes),
// where ||D^-1 A D|| is near the spectral radius: on an interval with ||D^-1 A D|| t <= 1/4
// the series is summed until its terms fall below 2^-53 of the state (at most 16 terms): the
// result is exact to double rounding, with no step-size error. Longer spans are split into
// such intervals. Events are zero crossings of affine functions of the
// state, a x(t) + b, located to 1e-12 s by safeguarded Newton iterations on the same series,
// truncated to the degree that this tolerance needs; on a monotonic stretch bounds on the
// slope and curvature stop the iteration as soon as the quadratic convergence guarantees it.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "plant_models/transition_cache.hpp"

namespace slimo::plant_models {

// Small state spaces without heap allocation: up to kMaxSimulationStates states.
inline constexpr int kMaxSimulationStates = 10;
using StateMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                                  kMaxSimulationStates, kMaxSimulationStates>;
using StateVector =
    Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxSimulationStates, 1>;
using StateRow = Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxSimulationStates>;

struct AffineDynamics {
  StateMatrix A;
  StateVector g;
};

// Fires when a x + b crosses zero in the given direction (+1 rising, -1 falling, 0 either).
struct LinearEvent {
  StateRow a;
  double b = 0.0;
  int direction = 0;
  int id = 0;
};

struct EventHit {
  double t = 0.0;  // from the start of the interval
  int id = 0;
};

// The Taylor matrices A^(k-1) / k! of a 3-state matrix, k = 0 ... 16 (0 and 1 unused).
using RigidTaylor = std::array<std::array<std::array<double, 3>, 3>, 17>;

class ExactPropagator {
 public:
  static constexpr int kTerms = 16;
  static constexpr double kEventTolerance = 1e-12;  // s: how closely an event is located
  static_assert(std::tuple_size_v<RigidTaylor> == kTerms + 1);
  static constexpr int kMaxStates = kMaxSimulationStates;
  static_assert(kMaxStates == TransitionCache::kMaxStates);

  // Prepares the series of x(t) from x0 under the dynamics, for use on [0, min(h, horizon)].
  void start(const AffineDynamics& d, const StateVector& x0, double h);
  // The same in two parts, for a matrix that stays while g and x0 change (a bridge that
  // switches between two voltages): set_matrix once, then start(g, x0, h).
  void set_matrix(const StateMatrix& A);
  void start(const StateVector& g, const StateVector& x0, double h);
  // The longest t for which the series is exact (||D^-1 A D||_inf t <= 1/4); infinite if A = 0.
  [[nodiscard]] double horizon() const { return horizon_; }
  [[nodiscard]] int terms() const { return terms_; }  // series terms in use
  [[nodiscard]] StateVector state_at(double t) const;
  void state_at(double t, StateVector& out) const;  // without allocating
  // As start(g, x, h), but when h > horizon() and no event can occur within the horizon
  // (proved from the rate A x + g by a bound on every event function), x is advanced by
  // the whole horizon with Phi and Psi g from the cache (per matrix, step and input level)
  // and true is returned; the series is then not prepared.
  bool start_or_step(const StateVector& g, StateVector& x, double h,
                     const std::vector<LinearEvent>& events);
  [[nodiscard]] const TransitionCache& cache() const { return cache_; }
  // One pass of a run, start_or_step, first_event and state_at in one call: x advances
  // under the input g to the earliest of `events` within h (End::Event), or by
  // min(h, horizon()) when none occurs there (End::Span), or by the horizon from the cache
  // (End::Step). A pass of the rigid drive or the two-mass axis within the horizon, nearly
  // every pass of a SIL run, takes a lean path with the same exactness argument (lean_pass);
  // it leaves no series behind, so that state_at() after advance() is not defined.
  struct Pass {
    enum class End { Event, Span, Step };
    End end = End::Span;
    double t = 0.0;  // how far x moved
    int id = 0;      // of the event, for End::Event
  };
  Pass advance(const StateVector& g, StateVector& x, double h,
               const std::vector<LinearEvent>& events);
  [[nodiscard]] long lean_passes() const { return lean_passes_; }  // advance()'s by lean_pass
  // The earliest event in (0, h], h <= horizon().
  [[nodiscard]] std::optional<EventHit> first_event(const std::vector<LinearEvent>& events,
                                                    double h) const;

 private:
  [[nodiscard]] double event_value(const std::array<double, kTerms + 1>& p, double t) const;
  struct Bracket {  // a crossing lies in [lo, hi], where the event function is vlo and vhi
    double lo, vlo, hi, vhi;
  };
  struct MonotonicBounds {       // on the bracket; slope_min = 0 when p is not known monotonic
    double slope_min = 0.0;      // |p'| >= slope_min
    double curvature_max = 0.0;  // |p''| <= curvature_max
    double truncation = 0.0;     // |p - p truncated to the degree searched| <= truncation
  };
  // locate()'s search, evaluate(t) giving the event function and its slope at t (by Horner's
  // rule, or by Estrin's scheme for a degree known at compile time).
  template <typename Evaluate>
  [[nodiscard]] static double newton_in_bracket(const Evaluate& evaluate, const Bracket& b,
                                                const MonotonicBounds& bounds, double tolerance);
  [[nodiscard]] double locate(const std::array<double, kTerms + 1>& p, int degree, const Bracket& b,
                              const MonotonicBounds& bounds, double tolerance) const;
  void begin_series(const StateVector& g, const StateVector& x0);  // c_0, c_1
  void finish_series(double h);  // c_2 ... for use on [0, min(h, horizon)]
  [[nodiscard]] bool no_event_within_horizon(const std::vector<LinearEvent>& events) const;
  // advance() for the rigid (N = 3) or two-mass (N = 6) kernel within h <= horizon; false
  // when an event function is not known monotonic on [0, h] (advance() then takes the
  // general path, which samples it).
  template <int N>
  bool lean_pass(const StateVector& g, StateVector& x, double h,
                 const std::vector<LinearEvent>& events, Pass& out);
  template <int N>
  struct LeanStart;  // lean_pass' first terms, balanced
  template <int N, int K>
  bool lean_series(const LeanStart<N>& f, const std::vector<LinearEvent>& events, StateVector& x,
                   Pass& out) const;
  // first_event for N states (0: any): every loop over the state unrolled.
  template <int N>
  [[nodiscard]] std::optional<EventHit> first_event_sized(const std::vector<LinearEvent>& events,
                                                          double h) const;
  // Series coefficients in plain arrays: small systems, no allocation, no BLAS overhead.
  double c_[kTerms + 1][kMaxStates] = {};
  double magnitude_[kTerms + 2] = {};  // ||c_k||_inf; 0 after the last term
  TransitionCache::Matrix A_ = {};     // D^-1 A D: the series, the horizon and the cache use it
  RigidTaylor taylor_ = {};            // (D^-1 A D)^(k-1) / k! of the rigid drive's kernel
  // ||M_k||_inf, M_k = (D^-1 A D)^(k-1) / k! (the rigid drive's over its two nonzero columns)
  std::array<double, kTerms + 2> taylor_norm_ = {};
  double d_[kMaxStates] = {};  // the balancing D (powers of two, at most 1): x = D z
  double inverse_d_[kMaxStates] = {};
  // The series' kernels: over the sparsity pattern of a plant of the SIL, or dense.
  enum class Kernel { Rigid, TwoMass, Dense };
  Kernel kernel_ = Kernel::Dense;
  TransitionCache cache_;
  int transition_ = -1;  // of A_ over the horizon in the cache; -1: not looked up yet
  double norm_ = 0.0;    // ||A||_inf
  int n_ = 0;
  long lean_passes_ = 0;
  int terms_ = kTerms;
  double horizon_ = 0.0;
};

}  // namespace slimo::plant_models
