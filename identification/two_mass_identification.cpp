#include "identification/two_mass_identification.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "identification/twist_oscillator.hpp"

namespace slimo::identification {

namespace {

// s: the rigid body's start solved anew this often. The current's ripple inside the
// hysteresis band (4.11) is not the held mean the model assumes over every interval; the
// difference, a few 1e-5 of impulse per interval, integrates twice into a drift of the rigid
// body of some ten counts over 0.3 s, but not of the twist, an oscillator that forgets it.
constexpr double kSegment = 0.05;
constexpr std::size_t kFewestPerSegment = 8;
constexpr double kUndetermined = 0.5;  // a half-width beyond half the value
constexpr int kMaxIterations = 60;
constexpr std::int64_t kFewestTwistCounts = 3;
constexpr double kCluster = 0.15;  // s: the residual's correlated stretches
// Refits with each side's direction of motion from the fitted model instead of the counts.
constexpr int kDirectionPasses = 2;

// The linear unknowns' columns: a, a m_cM, a m_cL, the twist's start (2); the rigid body's
// (1, t) per segment are projected out of every column and of the measurements.
constexpr Eigen::Index kA = 0, kMotorFriction = 1, kLoadFriction = 2, kTwistStart = 3;
constexpr Eigen::Index kColumns = 5;

// The nonlinear unknowns, as the fit moves them: ln omega_0, delta_0, ln r.
using Nonlinear = Eigen::Vector3d;

// What the record gives independently of the unknowns.
struct Inputs {
  double T_E = 0.0, T_theta = 0.0, N_cap = 0.0;
  std::vector<CurrentInterval> u;      // phi i / T_theta
  std::vector<int> s_M, s_L;           // each side's direction over each interval
  std::vector<double> P2, S2_M, S2_L;  // double integrals of u, s_M / T_theta, s_L / T_theta
  Eigen::VectorXd y;                   // theta_M then theta_L at every sample, per-unit
  Eigen::VectorXd y_projected;         // less each segment's rigid-body start
  std::size_t per_segment = 1;
  std::size_t segments = 1;
  [[nodiscard]] std::size_t size() const { return u.size(); }
};

// The double integral from the first sample at every sample of an input that ramps, then
// holds, over each interval.
std::vector<double> double_integral(const std::vector<CurrentInterval>& u, double T_E) {
  return integrals_of(u, T_E, 1.0).twice;
}

std::vector<CurrentInterval> held(const std::vector<int>& s, double scale) {
  std::vector<CurrentInterval> out(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double v = scale * s[k];
    out[k] = {v, 0.0, 0.0, v};
  }
  return out;
}

void set_directions(Inputs& in, std::vector<int> motor, std::vector<int> load) {
  in.s_M = std::move(motor);
  in.s_L = std::move(load);
  in.S2_M = double_integral(held(in.s_M, 1.0 / in.T_theta), in.T_E);
  in.S2_L = double_integral(held(in.s_L, 1.0 / in.T_theta), in.T_E);
}

// Each side's direction over every interval as the fitted model moves it: smoother than the
// counts' (their quantization), it sees the slow motion the counts call rest.
std::vector<int> model_directions(const Inputs& in, const Eigen::VectorXd& model,
                                  Eigen::Index first) {
  const std::size_t n = in.size();
  std::vector<int> s(n, 0);
  constexpr double kRest = 1e-3;  // counts per interval
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const bool boundary = (k + 1) % in.per_segment == 0;  // the segments' starts jump
    const std::size_t a = boundary && k > 0 ? k - 1 : k;
    const double moved = (model(first + static_cast<Eigen::Index>(a + 1)) -
                          model(first + static_cast<Eigen::Index>(a))) *
                         in.N_cap;
    s[k] = moved > kRest ? 1 : moved < -kRest ? -1 : 0;
  }
  return s;
}

// Removes from v (theta_M rows, then theta_L rows) its least-squares fit by each segment's
// rigid-body start (1, t), shared by both encoders: the segments' own unknowns solved, segment
// by segment (Frisch-Waugh-Lovell), so that the fit carries five dense columns, not 2 per
// segment.
void project_out_segments(const Inputs& in, Eigen::Ref<Eigen::VectorXd> v) {
  const std::size_t n = in.size();
  for (std::size_t g = 0; g < in.segments; ++g) {
    const std::size_t first = g * in.per_segment;
    const std::size_t last = g + 1 == in.segments ? n : first + in.per_segment;
    Eigen::Matrix2d gram = Eigen::Matrix2d::Zero();
    Eigen::Vector2d right = Eigen::Vector2d::Zero();
    for (std::size_t k = first; k < last; ++k) {
      const double t = static_cast<double>(k - first) * in.T_E;
      const double both = v(static_cast<Eigen::Index>(k)) + v(static_cast<Eigen::Index>(n + k));
      gram += 2.0 * Eigen::Matrix2d{{1.0, t}, {t, t * t}};
      right += both * Eigen::Vector2d(1.0, t);
    }
    const Eigen::Vector2d c = gram.ldlt().solve(right);
    for (std::size_t k = first; k < last; ++k) {
      const double fit = c(0) + c(1) * static_cast<double>(k - first) * in.T_E;
      v(static_cast<Eigen::Index>(k)) -= fit;
      v(static_cast<Eigen::Index>(n + k)) -= fit;
    }
  }
}

Inputs inputs_of(const KnownDrive& d, const ExperimentRecord& r) {
  Inputs in;
  in.T_E = static_cast<double>(d.parameters.T_E);
  in.T_theta = d.plant.T_theta;
  in.N_cap = d.plant.N_cap;
  in.u = current_intervals(d, r);
  const double scale = d.plant.phi / in.T_theta;
  for (auto& c : in.u) {
    c = {scale * c.start, c.rise, scale * c.slope, scale * c.end};
  }
  in.P2 = double_integral(in.u, in.T_E);
  set_directions(in, directions(r.motor), directions(r.load));
  const auto n = static_cast<Eigen::Index>(r.size());
  in.y.resize(2 * n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto j = static_cast<std::size_t>(k);
    in.y(k) = (static_cast<double>(r.motor[j]) + 0.5) / in.N_cap;  // the middle of the count
    in.y(n + k) = (static_cast<double>(r.load[j]) + 0.5) / in.N_cap;
  }
  in.per_segment = std::max(kFewestPerSegment, static_cast<std::size_t>(kSegment / in.T_E));
  in.segments = std::max<std::size_t>(1, r.size() / in.per_segment);
  in.y_projected = in.y;
  project_out_segments(in, in.y_projected);
  return in;
}

struct Physical {
  double omega = 0.0, delta = 0.0, r = 0.0;
};

Physical physical(const Nonlinear& q) {
  return {std::exp(q(0)), q(1), std::exp(q(2))};
}

// The oscillator's response, Delta at every sample, to an input over each interval.
std::vector<double> twist_response(const TwistOscillator& o, const std::vector<CurrentInterval>& u,
                                   TwistOscillator::State z = TwistOscillator::State::Zero()) {
  std::vector<double> out(u.size());
  for (std::size_t k = 0; k < u.size(); ++k) {
    out[k] = z(0);
    z = o.ramp_then_hold(z, u[k].start, u[k].rise, u[k].slope, u[k].end);
  }
  return out;
}

// The model's columns for both encoders (rows: theta_M, then theta_L) at (omega_0, delta_0, r),
// each segment's rigid-body start projected out.
Eigen::MatrixXd regressors(const Inputs& in, const Nonlinear& q) {
  const Physical p = physical(q);
  const TwistOscillator o(p.omega, p.delta, in.T_E);
  const std::vector<double> Y = twist_response(o, in.u);
  const std::vector<double> Y_M = twist_response(o, held(in.s_M, 1.0 / in.T_theta));
  const std::vector<double> Y_L = twist_response(o, held(in.s_L, 1.0 / in.T_theta));
  const std::vector<CurrentInterval> none(in.size());
  const std::vector<double> e1 = twist_response(o, none, {1e-3, 0.0});
  const std::vector<double> e2 = twist_response(o, none, {0.0, 1e-3 * p.omega});
  const auto n = static_cast<Eigen::Index>(in.size());
  Eigen::MatrixXd X(2 * n, kColumns);
  const double motor_share = p.r / (1.0 + p.r), load_share = -1.0 / (1.0 + p.r);
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto j = static_cast<std::size_t>(k);
    X(k, kA) = in.P2[j] + p.r * Y[j];
    X(n + k, kA) = in.P2[j] - Y[j];
    X(k, kMotorFriction) = -(in.S2_M[j] + p.r * Y_M[j]);
    X(n + k, kMotorFriction) = -(in.S2_M[j] - Y_M[j]);
    X(k, kLoadFriction) = -(in.S2_L[j] - Y_L[j]);
    X(n + k, kLoadFriction) = -(in.S2_L[j] + Y_L[j] / p.r);
    X(k, kTwistStart) = motor_share * e1[j];
    X(n + k, kTwistStart) = load_share * e1[j];
    X(k, kTwistStart + 1) = motor_share * e2[j];
    X(n + k, kTwistStart + 1) = load_share * e2[j];
  }
  for (Eigen::Index c = 0; c < kColumns; ++c) {
    project_out_segments(in, X.col(c));
  }
  return X;
}

struct Solution {
  Eigen::VectorXd beta;
  Eigen::VectorXd residual;  // model less measured (the segments' starts solved)
  Eigen::MatrixXd X;
  [[nodiscard]] double cost() const { return residual.squaredNorm(); }
};

Solution solve(const Inputs& in, const Nonlinear& q) {
  Solution s;
  s.X = regressors(in, q);
  s.beta = s.X.colPivHouseholderQr().solve(in.y_projected);
  s.residual = s.X * s.beta - in.y_projected;
  return s;
}

// Keeps the unknowns where the model means something: a positive damping below 2, a resonance
// between 0.5 Hz and 1.5 times the Nyquist frequency, an inertia ratio in [1e-3, 1e3].
Nonlinear bounded(Nonlinear q, double T_E) {
  q(0) = std::clamp(q(0), std::log(std::numbers::pi), std::log(1.5 * std::numbers::pi / T_E));
  q(1) = std::clamp(q(1), 1e-4, 2.0);
  q(2) = std::clamp(q(2), std::log(1e-3), std::log(1e3));
  return q;
}

// The best of a grid: the resonance from 2 Hz to the Nyquist frequency, the ratio from 0.03
// to 3, a light damping.
Nonlinear grid_start(const Inputs& in) {
  Nonlinear best(0.0, 0.05, 0.0);
  double best_cost = std::numeric_limits<double>::infinity();
  const double low = std::log(2.0 * 2.0 * std::numbers::pi);
  const double high = std::log(std::numbers::pi / in.T_E);
  constexpr int kFrequencies = 40;
  for (int f = 0; f <= kFrequencies; ++f) {
    for (const double r : {0.03, 0.08, 0.2, 0.5, 1.2, 3.0}) {
      const Nonlinear q(low + (high - low) * f / kFrequencies, 0.05, std::log(r));
      const double c = solve(in, q).cost();
      if (c < best_cost) {
        best_cost = c;
        best = q;
      }
    }
  }
  return best;
}

Eigen::MatrixXd nonlinear_jacobian(const Inputs& in, const Nonlinear& q, const Solution& at) {
  Eigen::MatrixXd J(at.residual.size(), 3);
  for (int j = 0; j < 3; ++j) {
    Nonlinear moved = q;
    const double h = 1e-5;
    moved(j) += h;
    J.col(j) = (solve(in, moved).residual - at.residual) / h;
  }
  return J;
}

struct Converged {
  Nonlinear q;
  Solution solution;
  int iterations = 0;
  bool converged = false;
};

// Levenberg-Marquardt on the projected residual (variable projection).
Converged levenberg_marquardt(const Inputs& in, const Nonlinear& q) {
  Converged c{q, solve(in, q)};
  double lambda = 1e-3;
  for (c.iterations = 0; c.iterations < kMaxIterations; ++c.iterations) {
    const Eigen::MatrixXd J = nonlinear_jacobian(in, c.q, c.solution);
    const Eigen::Matrix3d N = J.transpose() * J;
    const Eigen::Vector3d g = J.transpose() * c.solution.residual;
    bool improved = false;
    for (int tries = 0; tries < 12 && !improved; ++tries) {
      Eigen::Matrix3d damped = N;
      damped.diagonal() *= 1.0 + lambda;
      const Nonlinear next = bounded(c.q - damped.ldlt().solve(g), in.T_E);
      Solution s = solve(in, next);
      if (s.cost() < c.solution.cost()) {
        const double gain = (c.solution.cost() - s.cost()) / c.solution.cost();
        const double step = (next - c.q).norm();
        c.q = next;
        c.solution = std::move(s);
        lambda = std::max(lambda / 3.0, 1e-9);
        improved = true;
        if (gain < 1e-9 || step < 1e-8) {
          c.converged = true;
          return c;
        }
      } else {
        lambda *= 4.0;
      }
    }
    if (!improved) {  // no step lowers the cost: a minimum
      c.converged = true;
      return c;
    }
  }
  return c;
}

// The estimates from the unknowns v = (ln omega_0, delta_0, ln r, a, a m_cM, a m_cL).
using Unknowns = Eigen::Matrix<double, 6, 1>;
constexpr int kEstimates = 8;
using Estimates = Eigen::Matrix<double, kEstimates, 1>;

TwoMassMechanics mechanics_of(const Unknowns& v, double T_theta) {
  const double omega = std::exp(v(0)), r = std::exp(v(2)), J = 1.0 / v(3);
  TwoMassMechanics m;
  m.T_M = J / (1.0 + r);
  m.T_L = J * r / (1.0 + r);
  m.k_t = omega * omega * T_theta * m.T_M * m.T_L / J;  // (6.56)
  m.delta_0 = v(1);
  m.motor_coulomb = v(4) * J;
  m.coulomb = v(5) * J;
  m.omega_0 = omega;
  m.omega_0L = omega / std::sqrt(1.0 + r);  // (6.64): omega_0L^2 = omega_0^2 T_M / J
  return m;
}

Estimates estimates_of(const TwoMassMechanics& m) {
  Estimates e;
  e << m.T_M, m.T_L, m.k_t, m.delta_0, m.coulomb, m.motor_coulomb, m.omega_0, m.omega_0L;
  return e;
}

TwoMassMechanics mechanics_of(const Estimates& e) {
  return {e(0), e(1), e(2), e(3), e(4), e(5), e(6), e(7)};
}

// The covariance of the unknowns whose Jacobian is J, robust to the residual's correlation
// within a cluster of samples (both encoders over kCluster seconds): a model error, the
// quantization of a slow motion, the current's ripple make neighbouring residuals alike, and
// the plain sigma^2 (J'J)^-1 would count them as independent (the clustered sandwich,
// (J'J)^-1 (sum_c J_c' e_c e_c' J_c) (J'J)^-1, scaled by the degrees of freedom).
Eigen::MatrixXd clustered_covariance(const Inputs& in, const Eigen::MatrixXd& J,
                                     const Eigen::VectorXd& e, Eigen::Index unknowns) {
  const Eigen::MatrixXd bread =
      (J.transpose() * J).completeOrthogonalDecomposition().pseudoInverse();
  const auto n = static_cast<Eigen::Index>(in.size());
  const auto length = std::max<Eigen::Index>(1, static_cast<Eigen::Index>(kCluster / in.T_E));
  Eigen::MatrixXd meat = Eigen::MatrixXd::Zero(J.cols(), J.cols());
  for (Eigen::Index first = 0; first < n; first += length) {
    const Eigen::Index m = std::min(length, n - first);
    const Eigen::VectorXd score = J.middleRows(first, m).transpose() * e.segment(first, m) +
                                  J.middleRows(n + first, m).transpose() * e.segment(n + first, m);
    meat += score * score.transpose();
  }
  const double rows = static_cast<double>(e.size());
  return rows / (rows - static_cast<double>(unknowns)) * bread * meat * bread;
}

// The 95 % half-widths from the covariance of every unknown (nonlinear and linear) the
// Jacobian of the model gives, carried to the estimates by their gradients.
TwoMassMechanics half_widths(const Inputs& in, const Converged& c, const Unknowns& v) {
  const Solution& s = c.solution;
  const Eigen::Index p = s.X.cols();
  Eigen::MatrixXd J(s.residual.size(), 3 + p);  // the segments' unknowns projected out of it
  for (int j = 0; j < 3; ++j) {                 // the model's derivative, its linear unknowns held
    Nonlinear moved = c.q;
    moved(j) += 1e-5;
    J.col(j) = (regressors(in, moved) * s.beta - s.X * s.beta) / 1e-5;
  }
  J.rightCols(p) = s.X;
  const auto unknowns = static_cast<Eigen::Index>(3 + p + 2 * in.segments);
  const Eigen::MatrixXd covariance = clustered_covariance(in, J, s.residual, unknowns);
  // The six unknowns the estimates depend on: the nonlinear three and the first three linear.
  Eigen::Matrix<double, 6, 6> C;
  const std::array<Eigen::Index, 6> index{0, 1, 2, 3 + kA, 3 + kMotorFriction, 3 + kLoadFriction};
  for (int a = 0; a < 6; ++a) {
    for (int b = 0; b < 6; ++b) {
      C(a, b) = covariance(index[static_cast<std::size_t>(a)], index[static_cast<std::size_t>(b)]);
    }
  }
  const Estimates at = estimates_of(mechanics_of(v, in.T_theta));
  Eigen::Matrix<double, kEstimates, 6> G;
  for (int j = 0; j < 6; ++j) {
    Unknowns moved = v;
    const double h = 1e-6 * std::max(1.0, std::abs(v(j)));
    moved(j) += h;
    G.col(j) = (estimates_of(mechanics_of(moved, in.T_theta)) - at) / h;
  }
  const Estimates var = (G * C * G.transpose()).diagonal();
  return mechanics_of(Estimates(1.96 * var.cwiseMax(0.0).cwiseSqrt()));
}

void check_record(const ExperimentRecord& r) {
  const auto span = [](const std::vector<std::int64_t>& c) {
    const auto [low, high] = std::minmax_element(c.begin(), c.end());
    return *high - *low;
  };
  if (span(r.motor) < 20) {
    throw IdentificationError(fmt::format(
        "the motor moved {} counts in the experiment, too little to identify the axis: raise "
        "the amplitude, or lower the centring gains",
        span(r.motor)));
  }
  if (span(r.load) == 0) {
    throw IdentificationError(
        "the load's encoder did not move in the experiment: a two-mass identification needs "
        "both encoders (is the axis rigid? then --kind rigid)");
  }
  std::int64_t twist = 0;
  for (std::size_t k = 0; k < r.size(); ++k) {
    twist = std::max(twist, std::abs(r.motor[k] - r.load[k]));
  }
  if (twist < kFewestTwistCounts) {
    throw IdentificationError(fmt::format(
        "the encoders never differed by more than {} counts in the experiment: no twist to "
        "measure a resonance from (is the axis rigid? then --kind rigid; else raise the "
        "amplitude)",
        twist));
  }
}

// A fit that did not converge, or one that ends on a bound of the resonance or the damping,
// found no resonance the model explains: refused, saying what to change.
void check_converged(const Converged& c, double T_E) {
  if (!c.converged) {
    throw IdentificationError(fmt::format(
        "the fit did not converge in {} iterations: the data do not determine the two-mass "
        "model; a longer experiment or a larger amplitude gives it more to fit",
        c.iterations));
  }
  const Nonlinear limits_low = bounded(Nonlinear(-1e9, -1e9, -1e9), T_E);
  const Nonlinear limits_high = bounded(Nonlinear(1e9, 1e9, 1e9), T_E);
  for (int j = 0; j < 3; ++j) {
    if (std::abs(c.q(j) - limits_low(j)) < 1e-3 || std::abs(c.q(j) - limits_high(j)) < 1e-3) {
      throw IdentificationError(fmt::format(
          "the fit found no resonance it explains: it ends on a bound ({} Hz, delta_0 {:.3g}, "
          "T_L / T_M {:.3g}); is the axis rigid (--kind rigid), or its resonance beyond the "
          "Nyquist frequency of T_E ({:.4g} Hz)?",
          std::exp(c.q(0)) / (2.0 * std::numbers::pi), c.q(1), std::exp(c.q(2)), 0.5 / T_E));
    }
  }
}

std::vector<double> counts_of(const Eigen::VectorXd& model, Eigen::Index first, Eigen::Index n,
                              double N_cap) {
  std::vector<double> out(static_cast<std::size_t>(n));
  for (Eigen::Index k = 0; k < n; ++k) {
    out[static_cast<std::size_t>(k)] = model(first + k) * N_cap - 0.5;
  }
  return out;
}

// The load's dry friction against the share of the drive's torque (rms) that accelerates the
// load, T_L / J: beyond kStickingShare the load sticks at its reversals often enough that the
// sign model of the friction biases the split of the inertia (T_L, k_t high, measured on
// random axes: within 5 % below 0.2, up to 50 % off beyond).
constexpr double kStickingShare = 0.2;

// The load's dry friction against the twist's spring torque (k_t times the fitted twist's rms)
// times delta_0: beyond kFrictionDamping the friction dissipates the twist's energy as much as
// its own damping does, and delta_0 comes out high (random axes: within 10 % below 2, up to
// 130 % off beyond).
constexpr double kFrictionDamping = 2.0;

double rms(const std::vector<double>& x) {
  double sum = 0.0;
  for (const double v : x) {
    sum += v * v;
  }
  return x.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(x.size()));
}

double twist_rms(const TwoMassIdentification& id, double N_cap) {
  double sum = 0.0;
  for (std::size_t k = 0; k < id.model_motor_counts.size(); ++k) {
    sum += std::pow((id.model_motor_counts[k] - id.model_load_counts[k]) / N_cap, 2);
  }
  return std::sqrt(sum /
                   static_cast<double>(std::max<std::size_t>(1, id.model_motor_counts.size())));
}

void warn(const KnownDrive& drive, const ExperimentRecord& record, double drive_torque,
          TwoMassIdentification& id) {
  const std::vector<std::string> imprecise = precision_warnings(id);
  id.warnings.insert(id.warnings.end(), imprecise.begin(), imprecise.end());
  const auto& e = id.estimate;
  const double load_share = drive_torque * e.T_L / (e.T_M + e.T_L);
  if (e.coulomb > kStickingShare * load_share) {
    id.warnings.push_back(fmt::format(
        "the load's dry friction ({:.3g}) is {:.0f} % of the drive torque that accelerates the "
        "load ({:.3g} rms of phi i times T_L / J): the load sticks at its reversals and T_L, "
        "k_t (high) and delta_0 are biased beyond their intervals; raise the amplitude",
        e.coulomb, 100.0 * e.coulomb / load_share, load_share));
  }
  const double twist_torque = e.k_t * twist_rms(id, drive.plant.N_cap) * e.delta_0;
  if (e.coulomb > kFrictionDamping * twist_torque) {
    id.warnings.push_back(fmt::format(
        "the load's dry friction ({:.3g}) is {:.2g} times the twist's spring torque times "
        "delta_0 (k_t Delta_rms delta_0 = {:.3g}): it damps the twist as much as the screw "
        "does, and delta_0 comes out high, beyond its interval; a larger amplitude twists the "
        "axis more",
        e.coulomb, e.coulomb / twist_torque, twist_torque));
  }
  // The quantization leaves 0.29 counts rms on each encoder, 0.41 on their difference.
  if (const auto w =
          residual_warning(id.rms_residual, "two-mass", 0.29, "backlash, a second resonance")) {
    id.warnings.push_back(*w);
  }
  if (const auto s = saturation_warning(drive, record)) {
    id.warnings.push_back(*s);
  }
}

}  // namespace

firmware::IdentificationSet two_mass_experiment() {
  firmware::IdentificationSet s{};
  s.kind = firmware::ExcitationKind::Prbs;
  s.amplitude = 0.6F;
  s.duration = 3.0F;
  s.travel = 0.3F;
  s.speed_limit = 0.9F;
  s.period = 2.5e-3F;
  s.k_p = 6.0F;
  s.k_d = 10.0F;
  firmware::seal(s);
  return s;
}

namespace {

// The fit from `start`: Levenberg-Marquardt, then refitted with each side's direction of
// motion from the fitted model (kDirectionPasses); the unknowns at convergence into v.
Converged fit(Inputs& in, const Nonlinear& start, Unknowns& v) {
  Converged c = levenberg_marquardt(in, start);
  for (int pass = 0; pass < kDirectionPasses; ++pass) {
    const Eigen::VectorXd model = in.y + c.solution.residual;
    const auto n = static_cast<Eigen::Index>(in.size());
    set_directions(in, model_directions(in, model, 0), model_directions(in, model, n));
    in.y_projected = in.y;
    project_out_segments(in, in.y_projected);
    c = levenberg_marquardt(in, c.q);
  }
  check_converged(c, in.T_E);
  const Solution& s = c.solution;
  v << c.q(0), c.q(1), c.q(2), s.beta(kA), s.beta(kMotorFriction), s.beta(kLoadFriction);
  if (!(v(3) > 0.0) || !std::isfinite(v(3))) {
    throw IdentificationError(
        "the recorded motion does not follow the current (no or a negative inertia): are both "
        "encoders counting the motor's way, and did the drive run the experiment?");
  }
  return c;
}

// The nonlinear unknowns of a two-mass axis, as the fit moves them.
Nonlinear nonlinear_of(const TwoMassMechanics& m) {
  return {std::log(m.omega_0), m.delta_0, std::log(m.T_L / m.T_M)};
}

}  // namespace

std::vector<std::string> precision_warnings(const TwoMassIdentification& id) {
  std::vector<std::string> out;
  for (const DesignAccuracy& a : kDesignAccuracies) {
    const double value = id.estimate.*a.member, half = id.half_width.*a.member;
    if (!(half <= kUndetermined * std::abs(value))) {
      out.push_back(
          fmt::format("{} is not determined by this experiment ({:.3g} +- {:.2g}): excite the "
                      "axis harder or longer to measure it",
                      a.name, value, half));
    } else if (half > a.needed * std::abs(value)) {
      out.push_back(fmt::format(
          "{} is known to +-{:.2g} % only (95 %), wider than the {:.0f} % a design needs: excite "
          "the axis harder or longer",
          a.name, 100.0 * half / std::abs(value), 100.0 * a.needed));
    }
  }
  return out;
}

TwoMassMechanics two_mass_estimate(const KnownDrive& drive, const ExperimentRecord& record,
                                   const TwoMassMechanics& near) {
  check_record(record);
  Inputs in = inputs_of(drive, record);
  Unknowns v;
  (void)fit(in, bounded(nonlinear_of(near), in.T_E), v);
  return mechanics_of(v, in.T_theta);
}

TwoMassIdentification identify_two_mass(const KnownDrive& drive, const ExperimentRecord& record) {
  check_record(record);
  Inputs in = inputs_of(drive, record);
  Unknowns v;
  const Converged c = fit(in, grid_start(in), v);
  const Solution& s = c.solution;
  TwoMassIdentification id;
  id.estimate = mechanics_of(v, in.T_theta);
  id.half_width = half_widths(in, c, v);
  id.iterations = c.iterations;
  id.segments = static_cast<int>(in.segments);
  id.samples_used = record.size();
  id.rms_residual = std::sqrt(s.cost() / static_cast<double>(s.residual.size())) * in.N_cap;
  const Eigen::VectorXd model = in.y + s.residual;
  const auto n = static_cast<Eigen::Index>(record.size());
  id.model_motor_counts = counts_of(model, 0, n, in.N_cap);
  id.model_load_counts = counts_of(model, n, n, in.N_cap);
  std::vector<double> current(record.size());
  for (std::size_t k = 0; k < record.size(); ++k) {  // the interval's mean, phi i
    const auto& u = in.u[k];
    current[k] = in.T_theta *
                 (u.start * u.rise + 0.5 * u.slope * u.rise * u.rise + u.end * (in.T_E - u.rise)) /
                 in.T_E;
  }
  const auto part = [&](const Eigen::VectorXd& x, Eigen::Index first) {
    return std::vector<double>(x.data() + first, x.data() + first + n);
  };
  id.motor_response = compare_responses(current, part(in.y, 0), part(model, 0), in.T_E);
  id.load_response = compare_responses(current, part(in.y, n), part(model, n), in.T_E);
  warn(drive, record, rms(current), id);
  return id;
}

}  // namespace slimo::identification
