// The time-optimal bound of a run's first step (design/time_optimal_bound.hpp) and what a
// run's result says of it: the same for `slimo sil` and for each run of `slimo campaign`.
#pragma once

#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "design/design_analysis.hpp"
#include "design/time_optimal_bound.hpp"
#include "plant_models/dry_friction.hpp"
#include "sil/simulation_types.hpp"

namespace slimo::sil {

// The bound of the move to the first set point: the simulated plant, the limits, the load
// torque in force at the step and the dry friction while moving (the load's and, on the
// two-mass axis, the motor's).
[[nodiscard]] design::BoundRequest first_step_bound(const plant_models::PlantParameters& plant,
                                                    const design::Limits& limits,
                                                    const std::vector<TimedValue>& setpoints,
                                                    const std::vector<TimedValue>& load_torque,
                                                    const plant_models::Friction& load,
                                                    const plant_models::Friction& motor);

// time_optimal_bound_s, time_optimal_ratio (in_position_time_s over it) and
// time_optimal_bound_model; all null without a request (a speed structure), and the model
// "none (WHY)" for a move the limits cannot make.
[[nodiscard]] nlohmann::json time_optimal_json(const std::optional<design::BoundRequest>& r,
                                               const Metrics& m);

}  // namespace slimo::sil
