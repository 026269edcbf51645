// A design's result in SI (`slimo design --units si`, docs/units.md): the gains as the
// current they ask for per SI unit of their input (K_n in A s/rad, K_theta in A/rad, K_mt in
// A/Nm), the limits, the quantization maxima and the speed segments on the plant's bases, each
// key named with its unit; the poles are in rad/s already.
#pragma once

#include <nlohmann/json.hpp>

#include "design/controller_design.hpp"

namespace slimo::design {

// Gains (name: per-unit value, as design_json's "gains") in SI on the bases of `plant` (a
// motor plant), each named with its unit; `speed_controlled`: the set point is a speed (K_R,
// K_w then per rad/s). Throws std::invalid_argument for a state-space plant.
[[nodiscard]] nlohmann::json gains_in_si(const nlohmann::json& gains,
                                         const plant_models::PlantParameters& plant,
                                         bool speed_controlled);

// The JSON of design_json() in SI, "units": "si" added. Throws std::invalid_argument for a
// state-space plant, which has no nominal values.
[[nodiscard]] nlohmann::json design_json_in_si(const nlohmann::json& per_unit,
                                               const DesignResult& d);

}  // namespace slimo::design
