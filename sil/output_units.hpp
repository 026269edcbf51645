// The units a run's results are written in (--units): per-unit, as the run computes them and
// the thesis writes them, or SI on the plant's bases (5.7, docs/units.md), every key and trace
// column then named with its unit ("theta_rad", "i_A", "peak_speed_rad_s").
#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "plant_models/plant_parameters.hpp"

namespace slimo::sil {

struct OutputUnits {
  bool si = false;
  // What one per-unit of each kind of value is, in its unit (1 per-unit).
  double current = 1.0;     // i
  double command = 1.0;     // w_1, s, e_n, w_n, e_1: the current they ask for, I_n / k_i
  double speed = 1.0;       // n, n_M
  double position = 1.0;    // theta, theta_M
  double torque = 1.0;      // m_t
  double voltage = 1.0;     // u, u_eq
  double controlled = 1.0;  // the set point's quantity: a position, or a speed (speed structure)
  std::string_view controlled_unit;  // "rad" or "rad/s" in SI

  // `name` with its unit in SI ("theta" -> "theta_rad", "rad/s" written "rad_s"); per-unit,
  // `name` unchanged.
  [[nodiscard]] std::string named(std::string_view name, std::string_view unit) const;
};

// The SI units of a run on plant p whose current loop has the gain k_i; `speed_controlled`:
// the set points are speeds (the speed structure), else positions.
[[nodiscard]] OutputUnits si_units(const plant_models::PlantParameters& p, double k_i,
                                   bool speed_controlled);

// "pu" or "si" to per-unit or SI for this run; throws std::invalid_argument for another text.
[[nodiscard]] OutputUnits output_units(std::string_view name,
                                       const plant_models::PlantParameters& p, double k_i,
                                       bool speed_controlled);

// A result (result_json and the command's keys) in these units: its per-unit values (the
// peaks, the errors, the step) converted and renamed with their unit, "units" added.
void convert_result(nlohmann::json& j, const OutputUnits& u);

}  // namespace slimo::sil
