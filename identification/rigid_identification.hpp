// The rigid drive's mechanics identified from an experiment the drive ran on its own axis
// (firmware/identification_set.hpp): T_m, the viscous and Coulomb friction and the resistant
// torque of
//   T_m dn/dt = phi i - m_r - m_c sign(n) - k_v n,   dtheta/dt = n / T_theta   (5.13, 5.15)
// from what the drive streamed: its encoder counts and its w_1, one sample per T_E.
//
// Method: equation error on the runs of motion. Between two reversals the friction keeps its
// sign, so the equation integrated twice from a run's start is linear in the unknowns:
//   T_theta T_m theta(t) = PHI2(t) - (m_r + s m_c) t^2 / 2 - k_v T_theta THETA1(t) + alpha + beta t
// with PHI2 the double integral of phi i, THETA1 that of theta, s the run's direction and
// (alpha, beta) the run's own start (its position and speed, unknown). The current i is what
// the analog loop makes of w_1, emulated (current_model.hpp: the comparator's band, the bridge,
// the circuit's exponentials, 4.11, 5.6, 5.8). The runs' starts
// are projected out of each run (Frisch-Waugh-Lovell), so the shared unknowns solve a 4 x 4
// system; the 95 % intervals are the jackknife's over the runs (each run left out in turn),
// which does not assume independent samples (the command widens them to the replicas' of
// experiment_replicas.hpp, which see the quantization the runs share). The samples next to a
// reversal, where the axis may stick, are left out. A viscous term its interval does not tell from
// 0 is left out of the final fit (and said). Known, not identified: the electrical side (r_a, T_a,
// phi, u_max), T_theta, N_cap, k_i.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/identification_set.hpp"
#include "firmware/parameter_set.hpp"
#include "identification/current_model.hpp"

namespace slimo::identification {

struct RigidMechanics {
  double T_m = 0.0;               // s
  double viscous = 0.0;           // k_v, per-unit torque per per-unit speed
  double coulomb = 0.0;           // m_c
  double resistant_torque = 0.0;  // m_r (positive: against a positive speed)
  // The dry friction each direction meets, m_r + m_c forward and m_c - m_r backward: the data
  // tell these two apart, not a constant load from an asymmetric friction (both are constant
  // torques of one sign per direction).
  double coulomb_forward = 0.0, coulomb_backward = 0.0;
};

struct RigidIdentification {
  RigidMechanics estimate;
  RigidMechanics half_width;  // of each one's 95 % interval
  double rms_residual = 0.0;  // counts: the measured positions against the fitted runs
  int runs_forward = 0, runs_backward = 0;
  int runs_left_out = 0;            // runs the model did not fit
  bool viscous_determined = false;  // else left out of the fit (0, its interval kept)
  std::size_t samples_used = 0;
  // The fitted position of each sample of the record, in counts (NaN outside the runs fitted):
  // each run's equation of motion from its own fitted start, for the plot against the counts.
  std::vector<double> model_counts;
  std::vector<std::string> warnings;  // what the data do not determine, saturation
};

class IdentificationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The rigid axis' default experiment, in the drive's per-unit quantities: 3 s of current
// steps of +-0.3 with a 0.15 s period, held near the start by the centring k_p = 6, k_d = 10
// (an excursion of about amplitude / k_p = 0.05, damped), inside a window of +-0.3 and below
// |n| = 0.9. Validated on 200 axes drawn in the ranges (tests); a period of 0.1 s or
// 0.3 s, or half the damping, fits some of them worse (runs too short, or too alike).
[[nodiscard]] firmware::IdentificationSet rigid_experiment();

// Throws IdentificationError, saying what to change, when the experiment cannot determine
// the mechanics: too little motion, too few runs in a direction, no inertia in the data.
[[nodiscard]] RigidIdentification identify_rigid(const KnownDrive& drive,
                                                 const ExperimentRecord& record);

}  // namespace slimo::identification
