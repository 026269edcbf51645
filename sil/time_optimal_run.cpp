#include "sil/time_optimal_run.hpp"

#include <fmt/format.h>

#include "design/design_error.hpp"

namespace slimo::sil {

design::BoundRequest first_step_bound(const plant_models::PlantParameters& plant,
                                      const design::Limits& limits,
                                      const std::vector<TimedValue>& setpoints,
                                      const std::vector<TimedValue>& load_torque,
                                      const plant_models::Friction& load,
                                      const plant_models::Friction& motor) {
  design::BoundRequest r = design::step_bound_request(plant, limits, setpoints.front().value);
  for (const auto& torque : load_torque) {
    if (torque.t <= setpoints.front().t) {
      r.load_torque = torque.value;
    }
  }
  r.coulomb = load.coulomb;
  r.viscous = load.viscous;
  if (r.plant.kind == plant_models::PlantKind::TwoMass) {
    r.coulomb += motor.coulomb;
  }
  return r;
}

nlohmann::json time_optimal_json(const std::optional<design::BoundRequest>& r, const Metrics& m) {
  nlohmann::json j{{"time_optimal_bound_s", nullptr},
                   {"time_optimal_ratio", nullptr},
                   {"time_optimal_bound_model", nullptr}};
  if (!r) {
    return j;
  }
  try {
    const design::TimeOptimalBound b = design::time_optimal_bound(*r);
    j["time_optimal_bound_s"] = b.time_s;
    j["time_optimal_bound_model"] = design::bound_model(b.rigid_equivalent);
    if (m.in_position_time_s) {
      j["time_optimal_ratio"] = *m.in_position_time_s / b.time_s;
    }
  } catch (const design::DesignError& e) {
    j["time_optimal_bound_model"] = fmt::format("none ({})", e.what());
  }
  return j;
}

}  // namespace slimo::sil
