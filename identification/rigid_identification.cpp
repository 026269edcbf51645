#include "identification/rigid_identification.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string_view>

#include <fmt/format.h>
#include <Eigen/Dense>

#include "identification/steps_experiment.hpp"

namespace slimo::identification {

namespace {

// The shared unknowns: T_theta T_m, m_r + m_c, m_r - m_c, k_v.
constexpr int kShared = 4;
constexpr int kViscous = 3;
using Matrix4 = Eigen::Matrix<double, kShared, kShared>;
using Vector4 = Eigen::Matrix<double, kShared, 1>;

// Samples next to a reversal left out of a run, and the fewest a run keeps.
constexpr std::size_t kTrim = 2;
constexpr std::size_t kRunMinimum = 8;
constexpr int kFewestRuns = 3;
constexpr double kViscousMargin = 3.0;
constexpr double kViscousGain = 0.9;

// The measured position of sample k, per-unit: the middle of its count.
double measured(const KnownDrive& d, const ExperimentRecord& r, std::size_t k) {
  return (static_cast<double>(r.motor[k]) + 0.5) / d.plant.N_cap;
}

struct Run {
  std::size_t first = 0, last = 0;  // samples, both kept
  int s = 0;                        // the direction
};

std::vector<Run> runs_of(const ExperimentRecord& r) {
  const std::vector<int> s = directions(r.motor);
  std::vector<Run> runs;
  for (std::size_t k = 0; k < r.size();) {
    std::size_t end = k;
    while (end + 1 < r.size() && s[end + 1] == s[k]) {
      ++end;
    }
    if (s[k] != 0 && end - k + 1 >= kRunMinimum + 2 * kTrim) {
      runs.push_back({k + kTrim, end - kTrim, s[k]});
    }
    k = end + 1;
  }
  return runs;
}

// phi i integrated once and twice from the first sample, at every sample, exactly on the
// current's ramps and holds (current_model.hpp).
RampIntegrals current_integrals(const KnownDrive& d, const ExperimentRecord& r) {
  return integrals_of(current_intervals(d, r), static_cast<double>(d.parameters.T_E), d.plant.phi);
}

// One run's contribution once its start (1, t) is projected out: R'R and R'y, and what the
// residuals need.
struct RunSystem {
  Run run;
  Matrix4 normal = Matrix4::Zero();
  Vector4 right = Vector4::Zero();
  Eigen::MatrixXd R;  // the projected regressors
  Eigen::VectorXd y;
};

RunSystem run_system(const KnownDrive& d, const ExperimentRecord& r, const RampIntegrals& c,
                     const std::vector<double>& theta1, const Run& run) {
  const double T_E = static_cast<double>(d.parameters.T_E);
  const auto n = static_cast<Eigen::Index>(run.last - run.first + 1);
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(n, kShared);
  Eigen::MatrixXd Z(n, 2);
  Eigen::VectorXd y(n);
  const std::size_t a = run.first;
  for (Eigen::Index j = 0; j < n; ++j) {
    const std::size_t k = a + static_cast<std::size_t>(j);
    const double t = static_cast<double>(k - a) * T_E;
    // PHI2 from the run's start: the double integral less its start's value and slope.
    y(j) = c.twice[k] - c.twice[a] - c.once[a] * t;
    R(j, 0) = measured(d, r, k);
    R(j, run.s > 0 ? 1 : 2) = 0.5 * t * t;
    R(j, kViscous) = d.plant.T_theta * (theta1[k] - theta1[a]);
    Z(j, 0) = 1.0;
    Z(j, 1) = t;
  }
  const auto project = [&](const Eigen::MatrixXd& M) -> Eigen::MatrixXd {
    return M - Z * (Z.transpose() * Z).ldlt().solve(Z.transpose() * M);
  };
  RunSystem s;
  s.run = run;
  s.R = project(R);
  s.y = project(y);
  s.normal = s.R.transpose() * s.R;
  s.right = s.R.transpose() * s.y;
  return s;
}

// The solution on the unknowns `used` (the others 0).
Vector4 solve(const Matrix4& normal, const Vector4& right, const std::array<bool, kShared>& used) {
  std::vector<int> index;
  for (int k = 0; k < kShared; ++k) {
    if (used[static_cast<std::size_t>(k)]) {
      index.push_back(k);
    }
  }
  const auto m = static_cast<Eigen::Index>(index.size());
  Eigen::MatrixXd N(m, m);
  Eigen::VectorXd g(m);
  for (Eigen::Index p = 0; p < m; ++p) {
    g(p) = right(index[static_cast<std::size_t>(p)]);
    for (Eigen::Index q = 0; q < m; ++q) {
      N(p, q) = normal(index[static_cast<std::size_t>(p)], index[static_cast<std::size_t>(q)]);
    }
  }
  const Eigen::VectorXd x = N.ldlt().solve(g);
  Vector4 out = Vector4::Zero();
  for (Eigen::Index p = 0; p < m; ++p) {
    out(index[static_cast<std::size_t>(p)]) = x(p);
  }
  return out;
}

RigidMechanics mechanics_of(const Vector4& c, double T_theta) {
  return {c(0) / T_theta, c(kViscous), 0.5 * (c(1) - c(2)), 0.5 * (c(1) + c(2)), c(1), -c(2)};
}

// The estimates as one list, for the jackknife's arithmetic.
constexpr std::size_t kEstimates = 6;
using Estimates = std::array<double, kEstimates>;

Estimates estimates_of(const RigidMechanics& m) {
  return {m.T_m, m.viscous, m.coulomb, m.resistant_torque, m.coulomb_forward, m.coulomb_backward};
}

RigidMechanics mechanics_of(const Estimates& e) {
  return {e[0], e[1], e[2], e[3], e[4], e[5]};
}

// The jackknife's half-widths of the 95 % intervals: each run left out in turn.
RigidMechanics jackknife(const std::vector<RunSystem>& systems, const Matrix4& normal,
                         const Vector4& right, const std::array<bool, kShared>& used,
                         double T_theta) {
  const auto J = static_cast<double>(systems.size());
  std::vector<Estimates> leave_out;
  Estimates mean{};
  for (const auto& s : systems) {
    leave_out.push_back(
        estimates_of(mechanics_of(solve(normal - s.normal, right - s.right, used), T_theta)));
    for (std::size_t q = 0; q < kEstimates; ++q) {
      mean[q] += leave_out.back()[q] / J;
    }
  }
  Estimates half{};
  for (std::size_t q = 0; q < kEstimates; ++q) {
    double sum = 0.0;
    for (const auto& l : leave_out) {
      sum += (l[q] - mean[q]) * (l[q] - mean[q]);
    }
    half[q] = 1.96 * std::sqrt((J - 1.0) / J * sum);
  }
  return mechanics_of(half);
}

Vector4 coefficients_of(const RigidMechanics& m, double T_theta) {
  Vector4 c;
  c << m.T_m * T_theta, m.resistant_torque + m.coulomb, m.resistant_torque - m.coulomb, m.viscous;
  return c;
}

// A run's residuals, per-unit position: its start solved, the model less the measured.
Eigen::VectorXd run_residuals(const RunSystem& sys, const RigidMechanics& m, double T_theta) {
  const Vector4 c = coefficients_of(m, T_theta);
  return (sys.y - sys.R * c) / c(0);
}

double run_rms(const RunSystem& sys, const RigidMechanics& m, double T_theta) {
  return std::sqrt(run_residuals(sys, m, T_theta).squaredNorm() /
                   static_cast<double>(sys.y.size()));
}

// The residual over every run, per-unit position.
double total_rms(const std::vector<RunSystem>& systems, const RigidMechanics& m, double T_theta) {
  double squares = 0.0, samples = 0.0;
  for (const auto& sys : systems) {
    const double r = run_rms(sys, m, T_theta);
    squares += r * r * static_cast<double>(sys.y.size());
    samples += static_cast<double>(sys.y.size());
  }
  return std::sqrt(squares / samples);
}

// The fit of the shared unknowns to the runs, their jackknife intervals in id.half_width. The
// viscous term's regressor (the integral of the position) is nearly the runs' own starts' at
// the experiment's small speeds, and its interval too narrow to judge it alone: it is kept
// only when three of its half-widths do not reach 0 and it fits the runs 10 % better than
// the model without it. Else it is left out (0, its interval kept), and said.
RigidMechanics fit_runs(const std::vector<RunSystem>& systems, double T_theta,
                        RigidIdentification& id) {
  Matrix4 normal = Matrix4::Zero();
  Vector4 right = Vector4::Zero();
  for (const auto& sys : systems) {
    normal += sys.normal;
    right += sys.right;
  }
  std::array<bool, kShared> used{true, true, true, true};
  const RigidMechanics full = mechanics_of(solve(normal, right, used), T_theta);
  const RigidMechanics full_half = jackknife(systems, normal, right, used, T_theta);
  used[kViscous] = false;
  const RigidMechanics lean = mechanics_of(solve(normal, right, used), T_theta);
  id.viscous_determined =
      std::abs(full.viscous) > kViscousMargin * full_half.viscous &&
      total_rms(systems, full, T_theta) < kViscousGain * total_rms(systems, lean, T_theta);
  if (id.viscous_determined) {
    id.half_width = full_half;
    return full;
  }
  id.half_width = jackknife(systems, normal, right, used, T_theta);
  id.half_width.viscous = full_half.viscous;
  return lean;
}

void check_motion(const ExperimentRecord& r) {
  const auto [low, high] = std::minmax_element(r.motor.begin(), r.motor.end());
  if (*high - *low < 20) {
    throw IdentificationError(fmt::format(
        "the axis moved {} counts in the experiment, too little to identify it: raise the "
        "amplitude or the period, or lower the centring gains",
        *high - *low));
  }
}

// Refuses fewer than `fewest` runs in a direction: each direction's friction, and its
// jackknife interval, need runs of their own.
void count_runs(const std::vector<Run>& runs, int fewest, std::string_view which,
                RigidIdentification& id) {
  id.runs_forward = 0;
  id.runs_backward = 0;
  for (const auto& run : runs) {
    (run.s > 0 ? id.runs_forward : id.runs_backward) += 1;
  }
  if (id.runs_forward < fewest || id.runs_backward < fewest) {
    throw IdentificationError(fmt::format(
        "the axis made {} runs forward and {} backward {} ({} samples or more between "
        "reversals): the friction of each direction needs {} of each; use a longer experiment, "
        "a larger amplitude, or softer centring",
        id.runs_forward, id.runs_backward, which, kRunMinimum + 2 * kTrim, fewest));
  }
}

std::vector<RunSystem> run_systems(const KnownDrive& drive, const ExperimentRecord& record,
                                   const std::vector<Run>& runs) {
  const RampIntegrals c = current_integrals(drive, record);
  const double T_E = static_cast<double>(drive.parameters.T_E);
  std::vector<double> theta1(record.size(), 0.0);
  for (std::size_t k = 1; k < record.size(); ++k) {  // the trapezoidal integral of theta
    theta1[k] =
        theta1[k - 1] + 0.5 * (measured(drive, record, k - 1) + measured(drive, record, k)) * T_E;
  }
  std::vector<RunSystem> systems;
  systems.reserve(runs.size());
  for (const auto& run : runs) {
    systems.push_back(run_system(drive, record, c, theta1, run));
  }
  return systems;
}

// Runs the model does not fit (a stick in the middle of one, a reversal misread) are left
// out, and the rest fitted again: a run's residual beyond three times the median run's, and
// beyond a count, is not the equation of motion's.
RigidMechanics fit_leaving_out_misfits(std::vector<RunSystem>& systems, double T_theta,
                                       double N_cap, RigidIdentification& id) {
  RigidMechanics m;
  for (int pass = 0; pass < 3; ++pass) {
    m = fit_runs(systems, T_theta, id);
    std::vector<double> rms;
    rms.reserve(systems.size());
    for (const auto& sys : systems) {
      rms.push_back(run_rms(sys, m, T_theta) * N_cap);
    }
    std::vector<double> sorted = rms;
    const auto middle = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
    std::nth_element(sorted.begin(), middle, sorted.end());
    const double bound = std::max(3.0 * *middle, 1.0);
    std::vector<RunSystem> kept;
    kept.reserve(systems.size());
    for (std::size_t j = 0; j < systems.size(); ++j) {
      if (rms[j] <= bound) {
        kept.push_back(std::move(systems[j]));
      }
    }
    const std::size_t left_out = systems.size() - kept.size();
    systems = std::move(kept);
    if (left_out == 0) {
      break;
    }
    id.runs_left_out += static_cast<int>(left_out);
  }
  return m;
}

// What the result cannot say for itself: a parameter left out, runs left out, saturation.
void warn(const KnownDrive& drive, const ExperimentRecord& record, int runs,
          RigidIdentification& id) {
  if (!id.viscous_determined) {
    id.warnings.push_back(
        fmt::format("the viscous friction is not determined by this experiment (+-{:.2g}, taken as "
                    "0): the speeds vary too little; excite faster motion to measure it",
                    id.half_width.viscous));
  }
  if (id.runs_left_out > 0) {
    id.warnings.push_back(fmt::format(
        "{} of {} runs of motion left out: the rigid model did not fit them (sticking in the "
        "middle of a run, or a resonance)",
        id.runs_left_out, runs));
  }
  // The quantization alone leaves 1/sqrt(12) = 0.29 counts rms.
  if (const auto w = residual_warning(id.rms_residual, "rigid", 0.29, "a resonance, backlash")) {
    id.warnings.push_back(*w);
  }
  if (const auto s = saturation_warning(drive, record)) {
    id.warnings.push_back(*s);
  }
}

// Each fitted run's positions from the model, in counts on the record's scale (the counts
// are the integer part of N_cap theta; measured() took their middle).
std::vector<double> model_counts(const KnownDrive& drive, const ExperimentRecord& record,
                                 const std::vector<RunSystem>& systems, const RigidMechanics& m) {
  std::vector<double> out(record.size(), std::numeric_limits<double>::quiet_NaN());
  const double N_cap = drive.plant.N_cap;
  for (const auto& sys : systems) {
    const Eigen::VectorXd e = run_residuals(sys, m, drive.plant.T_theta);
    for (Eigen::Index j = 0; j < e.size(); ++j) {
      const std::size_t k = sys.run.first + static_cast<std::size_t>(j);
      out[k] = (measured(drive, record, k) + e(j)) * N_cap - 0.5;
    }
  }
  return out;
}

}  // namespace

firmware::IdentificationSet rigid_experiment() {
  return steps_experiment({});
}

RigidIdentification identify_rigid(const KnownDrive& drive, const ExperimentRecord& record) {
  check_motion(record);
  RigidIdentification id;
  const std::vector<Run> runs = runs_of(record);
  count_runs(runs, kFewestRuns, "long enough to fit", id);
  std::vector<RunSystem> systems = run_systems(drive, record, runs);
  const double T_theta = drive.plant.T_theta;
  id.estimate = fit_leaving_out_misfits(systems, T_theta, drive.plant.N_cap, id);
  std::vector<Run> kept;
  kept.reserve(systems.size());
  for (const auto& sys : systems) {
    kept.push_back(sys.run);
  }
  count_runs(kept, kFewestRuns, "that the rigid model fits", id);
  if (!(id.estimate.T_m > 0.0) || !std::isfinite(id.estimate.T_m)) {
    throw IdentificationError(
        "the recorded motion does not follow the current (no or a negative inertia): is the "
        "encoder counting the motor's way, and did the drive run the experiment?");
  }
  for (const auto& sys : systems) {
    id.samples_used += static_cast<std::size_t>(sys.y.size());
  }
  id.rms_residual = total_rms(systems, id.estimate, T_theta) * drive.plant.N_cap;
  id.model_counts = model_counts(drive, record, systems, id.estimate);
  warn(drive, record, static_cast<int>(runs.size()), id);
  return id;
}

}  // namespace slimo::identification
