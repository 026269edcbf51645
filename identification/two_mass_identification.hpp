// The two-mass axis' mechanics identified from an experiment the drive ran on its own axis
// (firmware/identification_set.hpp): T_M, T_L, k_t, delta_0 and the dry friction of each side
// of (thesis 6.45-6.48)
//   T_M dn_M/dt = phi i - m_t - m_cM sign(n_M),   T_L dn_L/dt = m_t - m_cL sign(n_L),
//   m_t = k_t (theta_M - theta_L) + alpha_t (n_M - n_L),   dtheta/dt = n / T_theta,
// from what the drive streamed: both encoders' counts and its w_1, one sample per T_E.
//
// Method: an output-error fit of the exact sampled model to both encoders' counts. In modal
// form the axis is a rigid body of inertia J = T_M + T_L at the centre of mass, and the twist
// Delta = theta_M - theta_L an oscillator (omega_0, delta_0) driven by the current:
//   theta_M = a (P2 + r Y) - friction,   theta_L = a (P2 - Y) - friction,
// a = 1 / J, r = T_L / T_M, P2 the double integral of phi i / T_theta and Y the oscillator's
// response to it (twist_oscillator.hpp), both exact on the current's ramps and holds. Given
// (omega_0, delta_0, r) the model is linear in a, the friction torques (over J, their signs
// each side's direction of motion) and the starts: the oscillator's state, and the rigid
// body's position and speed anew every segment (so that an error in the friction's sign at a
// reversal does not drift into the whole record). Those are solved by least squares inside
// (variable projection) and (omega_0, delta_0, r) by Levenberg-Marquardt, started from the
// best of a grid over the resonance and the inertia ratio. The 95 % intervals come from the
// fit's Jacobian and its residual, the residual's correlation counted (fewer independent
// samples than samples). Known, not identified: the electrical side, T_theta, N_cap, k_i.
#pragma once

#include <string>
#include <vector>

#include "firmware/identification_set.hpp"
#include "identification/current_model.hpp"
#include "identification/frequency_response.hpp"
#include "identification/rigid_identification.hpp"

namespace slimo::identification {

struct TwoMassMechanics {
  double T_M = 0.0, T_L = 0.0;  // s
  double k_t = 0.0;             // per-unit stiffness
  double delta_0 = 0.0;         // relative damping in free motion (6.57b)
  double coulomb = 0.0;         // m_cL, the load's dry friction
  double motor_coulomb = 0.0;   // m_cM, the motor's
  double omega_0 = 0.0;         // rad/s, the resonance (6.56)
  double omega_0L = 0.0;        // rad/s, the antiresonance: the load against a locked motor (6.64)
};

struct TwoMassIdentification {
  TwoMassMechanics estimate;
  TwoMassMechanics half_width;  // of each one's 95 % interval
  double rms_residual = 0.0;    // counts, both encoders
  std::size_t samples_used = 0;
  int segments = 0;  // the rigid body's starts solved
  int iterations = 0;
  // The fitted positions of each sample, in counts on the record's scale.
  std::vector<double> model_motor_counts, model_load_counts;
  std::vector<FrequencyPoint> motor_response, load_response;
  std::vector<std::string> warnings;  // what the data do not determine, saturation
};

// The two-mass axis' default experiment: 3 s of a PRBS of +-0.6 with a bit per 2.5 ms
// (broad-band to the Nyquist frequency of T_E = 2.5 ms), held near the start by the
// centring k_p = 6, k_d = 10, inside a window of +-0.3 and below |n| = 0.9.
[[nodiscard]] firmware::IdentificationSet two_mass_experiment();

// Throws IdentificationError, saying what to change, when the experiment cannot determine
// the mechanics: too little motion or twist, no load encoder, a fit that does not converge.
[[nodiscard]] TwoMassIdentification identify_two_mass(const KnownDrive& drive,
                                                      const ExperimentRecord& record);

// The accuracy a design needs of each parameter, relative (issue 17's targets: 2 % on the
// frequencies, 5 % on the inertias and the stiffness, 30 % on the damping).
struct DesignAccuracy {
  const char* name;
  double TwoMassMechanics::*member;
  double needed;
};
inline constexpr DesignAccuracy kDesignAccuracies[] = {
    {"omega_0", &TwoMassMechanics::omega_0, 0.02}, {"omega_0L", &TwoMassMechanics::omega_0L, 0.02},
    {"T_M", &TwoMassMechanics::T_M, 0.05},         {"T_L", &TwoMassMechanics::T_L, 0.05},
    {"k_t", &TwoMassMechanics::k_t, 0.05},         {"delta_0", &TwoMassMechanics::delta_0, 0.3}};

// The warnings of the parameters whose intervals are wider than the accuracy a design needs
// (kDesignAccuracies), or that the experiment does not determine; identify_two_mass gives them
// too.
[[nodiscard]] std::vector<std::string> precision_warnings(const TwoMassIdentification& id);

// The estimate alone, the fit started `near` an axis instead of from its grid (a replica of an
// identified axis' experiment, experiment_replicas.hpp: some ten times faster); throws as
// identify_two_mass.
[[nodiscard]] TwoMassMechanics two_mass_estimate(const KnownDrive& drive,
                                                 const ExperimentRecord& record,
                                                 const TwoMassMechanics& near);

}  // namespace slimo::identification
