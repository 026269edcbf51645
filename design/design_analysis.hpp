// What a design implies, checked analytically (thesis 1.6.2, 2.4, 3.2.5, 4.6.6-4.6.7, 5.4.6,
// 5.4.8-5.4.10, 5.6.10, 6.9, 6.10.3-6.10.4).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "design/controller_design.hpp"
#include "design/speed_limit_segments.hpp"
#include "design/time_optimal_bound.hpp"
#include "firmware/parameter_set.hpp"
#include "plant_models/plant_parameters.hpp"

namespace slimo::design {

// The firmware's speed limiter modes (firmware/parameter_set.hpp), named there.
using SpeedLimitMode = firmware::SpeedLimitMode;

// The braking curve's default current: 90 % of i_max, the margin of about 10 % of 5.6.8.
inline constexpr double kDefaultBrakingShare = 0.9;

// The limits the controller will run with (part of the parameter set).
struct Limits {
  double i_max = 1.0;  // current limit |w_1| <= k_i i_max
  SpeedLimitMode speed_limit = SpeedLimitMode::None;
  double n_max = 0.6;
  int segment_count = 6;
  double m_r_max = 1.0;                     // resistant torque the segments must hold (5.6.8)
  double braking_current = 0.0;             // braking curve: i_b (5.93), 0 < i_b <= i_max
  std::vector<SpeedLimitSegment> segments;  // an explicit table; empty: generated (5.6.8)
};

// The limiters of the chain in limitation: the poles of the loop with that limiter active.
struct LimitationPoles {
  std::string limiter;  // "current" or "speed"
  double slope = 0.0;   // p_j of the active segment (0: fixed limit)
  double e_start = 0.0;
  Roots z;  // sampled (4.53a), without the corrected integrator (z_0, 4.55)
  Roots s;  // ln z / T_E, or A*_ilim for the continuous analysis (2.44)
};

// The braking curve along the ideal characteristic (5.93) at one speed, and the poles of the
// loop in speed limitation on its tangent there (5.94-5.95, as 5.6.5 does for the ideal
// limitation): slope p = n_lim / (2 e), the sampled loop with k_mn p (4.53a).
struct BrakingCurvePoint {
  double n_lim = 0.0, e = 0.0, slope = 0.0;
  Roots z, s;
  bool stable = false;  // every |z| < 1
};

// What the braking curve (firmware/braking_curve.hpp) implies for a design.
struct BrakingCurveAnalysis {
  double braking_current = 0.0;
  double deceleration = 0.0;   // a_b = phi i_b / T_m, per-unit speed per second (no load)
  double braking_error = 0.0;  // |e| at which braking from n_max begins (5.93)
  double landing_speed = 0.0;  // a_b T_E: below it the stop falls within a sample
  double landing_error = 0.0;  // its |e| on the curve: a_b T_E^2 / (2 T_theta)
  std::vector<BrakingCurvePoint> points;  // n_max / 2^j down to the landing speed
  double stable_down_to = 0.0;  // the smallest |e| of the points whose tangent loop is stable
};

// Above this largest switching frequency (1.77) a design is flagged: what a drive's bridge
// commonly switches (IGBT bridges, some 20 kHz). Not the thesis' figure: its bench switches
// at about 3 kHz (5.3).
inline constexpr double kBridgeSwitchingLimitHz = 20e3;

struct DesignAnalysis {
  std::vector<LimitationPoles> limit_poles;             // sampled loop (4.54)
  std::vector<LimitationPoles> limit_poles_continuous;  // continuous design only (2.44)
  double integrator_correction_z = 0.0;  // z_0 = 1 - k_ci K_R with k_ci = 1/K_R (4.55)
  double k_mn = 0.0;                     // speed-limiter coefficient (2.24, 5.73b, 6.81)
  std::vector<SpeedLimitSegment> segments;
  std::optional<BrakingCurveAnalysis> braking_curve;

  double f_c_max_hz = 0.0;            // (1.77)
  double f_c_at_n_max_hz = 0.0;       // (1.76) at u_eq = phi n_max
  double t_hg_max_s = 0.0;            // out of sliding mode when entering current limitation (5.46)
  std::optional<double> t_hg_step_s;  // for the given step (5.37, 5.63)
  // The time-optimal bound of the given step (time_optimal_bound.hpp): the plant's friction,
  // no load torque; the two-mass axis' is the rigid bound of T_M + T_L. Position structures.
  std::optional<TimeOptimalBound> time_optimal_bound;

  std::vector<std::pair<std::string, double>> quantization_maxima;  // (5.4.6, 6.96)
  double command_noise_bound = 0.0;                                 // (6.102), per-unit

  std::optional<plant_models::TwoMassEigenfrequencies> eigenfrequencies;
  Roots blocked_load_poles;             // sampled, thesis damping convention (6.10.6)
  Roots blocked_load_poles_physical;    // sampled, physical alpha_t held
  Roots blocked_load_poles_continuous;  // (6.84) for chapter-1 designs

  std::vector<std::string> warnings;
};

// A fed-back gain against its quantization maximum (5.4.6, 6.96): the gain at which one count
// of its measurement moves the current limiter's input by 10 % of a per-unit current.
struct QuantizationMaximum {
  std::string gain;  // its shown name (K_n, K_nL, K_mt ...)
  double value = 0.0;
  double maximum = 0.0;
  const char* why = "";  // the measurement and its equation
};
// The quantization-limited gains of a motor design (none for a state-space plant).
[[nodiscard]] std::vector<QuantizationMaximum> quantization_maxima(const DesignResult& d);
// The largest |gain| / maximum over them: 1 when a gain reaches its maximum.
[[nodiscard]] double quantization_share(const DesignResult& d);

// The bound's request for a step with these limits on this plant (time_optimal_bound.hpp): i_max,
// n_max unless the speed is not limited, the plant file's friction (load and motor), no load
// torque (a run sets its own).
[[nodiscard]] BoundRequest step_bound_request(const plant_models::PlantParameters& p,
                                              const Limits& limits, double step);

// step: the set-point step for t_hg (optional).
[[nodiscard]] DesignAnalysis analyse(const DesignResult& design, const Limits& limits,
                                     std::optional<double> step);

}  // namespace slimo::design
