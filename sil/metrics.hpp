// The figures of a step response (thesis 5.4.8, 5.5.7) computed from a recorded trace.
#pragma once

#include <nlohmann/json.hpp>

#include "sil/simulation_types.hpp"

namespace slimo::sil {

struct Metrics {
  double rise_time_s = 0.0;         // 0 -> 90 % without overshoot, 0 -> first crossing with
  double overshoot_pct = 0.0;       // relative to the step, before any load-torque step
  double settling_time_s = 0.0;     // last exit from the +-2 % band
  double in_position_time_s = 0.0;  // until |theta_c - theta| <= 1 count for good
  double t_hg_s = 0.0;              // first interval out of sliding mode after the step
  double max_switching_hz = 0.0;    // over 1 ms windows
  int current_limit_reversals = 0;
  double peak_current = 0.0;
  double peak_speed = 0.0;
  double final_error = 0.0;
  double final_error_rms = 0.0;         // RMS of the reference minus the output over the last 20 %
  int load_stick_slip_transitions = 0;  // the load (rigid: the motor) sticking or slipping
  double torque_step_peak_deviation = 0.0;  // largest |reference - output| after a torque step
  double sim_seconds = 0.0;
  double wall_seconds = 0.0;
};

[[nodiscard]] Metrics compute_metrics(const SimulationResult& r);
[[nodiscard]] nlohmann::json metrics_json(const Metrics& m);

}  // namespace slimo::sil
