// The continuous sliding-mode regulator of chapters 1-2 (thesis 5.4-5.5, 5.7.10): the whole
// switching law evaluated continuously, s = w_1(x) - k_i i with the chain of limiters,
//   e_n = k_w w + k_R/T_i x_R - k_theta theta -> L_n -> w_n
//   e_1 = w_n - k_n n -> L_1 -> w_1,
// and the continuous integrator with its correction in limitation (2.10):
//   dx_R/dt = e - k_ci sum_i (e_i - w_i)   (T_i = 1 s, the gains carry k_R/T_i).
// Within one configuration of the limiters (free, saturated, which segment) everything is
// affine in the state, so the closed loop stays piecewise affine and is integrated exactly;
// each change of configuration is an event located on the trajectory.
#pragma once

#include <optional>

#include "design/controller_design.hpp"
#include "design/speed_limit_segments.hpp"
#include "sil/metrics.hpp"
#include "sil/simulation_types.hpp"

namespace slimo::sil {

struct ContinuousSetup {
  plant_models::PlantParameters plant;
  plant_models::Friction friction;
  std::vector<TimedValue> resistant_torque;
  std::vector<TimedValue> setpoints;  // theta_c (or n_c for speed control) steps
  bool speed_control = false;
  bool integrator = true;
  // Continuous coefficients (k_i, k_n, k_theta, kR_over_Ti, k_w).
  double k_i = 1.0, k_n = 0.0, k_theta = 0.0, kR_over_Ti = 0.0, k_w = 0.0;
  double k_ci = 0.0;  // correction of the integrator (2.10); 0: SliMoDeSi's choice (7.4.2)
  double i_max = 1.0;
  bool speed_limited = false;
  double k_mn = 0.0;
  std::vector<design::SpeedLimitSegment> segments;  // fixed limit: one flat segment
  CurrentLoopSettings loop;
  double duration = 1.0;
  std::string progress;  // as HybridSetup::progress
  TraceRecording recording;
};

// The setup from a design of the continuous method (its continuous coefficients).
[[nodiscard]] ContinuousSetup continuous_setup(
    const design::DesignResult& d, const std::vector<design::SpeedLimitSegment>& segments,
    double k_mn, double i_max);

// As run_hybrid: metrics as it goes, a RunAborted ends it with those of the part that ran. The
// continuous regulator has no supervisor: no faults, no final state.
[[nodiscard]] SimulationResult run_continuous(const ContinuousSetup& setup);

}  // namespace slimo::sil
