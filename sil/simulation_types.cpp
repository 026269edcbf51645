#include "sil/simulation_types.hpp"

#include <algorithm>
#include <cstdio>

namespace slimo::sil {

bool is_hybrid(SimulationMode m) {
  return m == SimulationMode::HybridReal || m == SimulationMode::HybridIdeal ||
         m == SimulationMode::HybridPwm;
}

CurrentLoopKind loop_kind(SimulationMode m) {
  switch (m) {
    case SimulationMode::HybridIdeal:
    case SimulationMode::ContinuousIdeal:
      return CurrentLoopKind::Ideal;
    case SimulationMode::HybridPwm:
      return CurrentLoopKind::Pwm;
    case SimulationMode::HybridReal:
    case SimulationMode::ContinuousReal:
      return CurrentLoopKind::Real;
  }
  return CurrentLoopKind::Real;
}

Outcome outcome_of(const SimulationResult& r) {
  if (r.abort_time) {
    return Outcome::Aborted;
  }
  if (!r.faults.empty()) {
    return Outcome::Faulted;
  }
  return r.metrics.settling_time_s ? Outcome::Settled : Outcome::NotSettled;
}

SimulationResult result_for(const plant_models::PlantParameters& plant,
                            const CurrentLoopSettings& loop,
                            const std::vector<TimedValue>& setpoints,
                            const std::vector<TimedValue>& resistant_torque, bool speed_control) {
  SimulationResult r;
  r.step_time = setpoints.empty() ? 0.0 : setpoints.front().t;
  r.two_mass = plant.kind == plant_models::PlantKind::TwoMass;
  r.speed_control = speed_control;
  r.u_max = std::max(loop.u_max, -loop.u_min);
  r.resistant_torque = resistant_torque;
  return r;
}

double first_torque_step(const std::vector<TimedValue>& resistant_torque) {
  for (const auto& step : resistant_torque) {
    if (step.t > 0.0) {
      return step.t;
    }
  }
  return -1.0;
}

void ProgressReport::report(double t, double duration) {
  const double wall = seconds_since(start_);
  if (wall >= next_) {
    std::fprintf(stderr, "slimo %s: %.0f %% (%.3g of %.3g s simulated)\n", command_.c_str(),
                 100.0 * t / duration, t, duration);
    next_ = wall + 2.0;
  }
}

}  // namespace slimo::sil
