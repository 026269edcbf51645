// SIL scenarios: TOML files in scenarios/ that say everything a run needs.
//
//   [plant]      preset = "rigid" (or a plant file), set = { T_m = 0.3, ... }
//   [friction]   viscous, coulomb, stiction (per-unit torques) on the load (rigid: the motor)
//   [motor_friction] the same on the motor side of the two-mass axis
//   [design]     structure, te, poles, kw, method, speed_model, design_model,
//                gains = { K_n = 39.91, ... } (explicit values override the design)
//   [limits]     i_max, n_max, speed_limit ("none", "fixed", "segments:N"), m_r_max
//   [run]        mode, duration, speed ("difference", "observer", "ideal"), delay,
//                dac_bits, dac_full_scale
//   [[setpoint]] t, value        (theta_c, or n_c for the speed structure)
//   [[torque]]   t, value        (resistant torque steps)
//   [output]     trace, plot, json
// Every key is optional except at least one [[setpoint]]; unknown keys and bad values are
// errors naming the file, the line and the key.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "plant_models/dry_friction.hpp"

namespace slimo::parameters {

struct ScenarioStep {
  double t = 0.0;
  double value = 0.0;
};

struct Scenario {
  std::optional<std::string> plant;
  std::vector<std::pair<std::string, double>> plant_set;
  plant_models::Friction friction;        // the load (rigid: the motor)
  plant_models::Friction motor_friction;  // two-mass: the motor side
  std::optional<std::string> structure, poles, kw, method, speed_model, design_model;
  std::optional<double> te;
  std::vector<std::pair<std::string, double>> gains;
  std::optional<double> i_max, n_max, m_r_max;
  std::optional<std::string> speed_limit;
  std::optional<std::string> mode, speed;
  std::optional<double> duration, delay, dac_full_scale;
  std::optional<int> dac_bits;
  std::vector<ScenarioStep> setpoints, torque;
  std::optional<std::string> trace, plot;
  bool json = false;
};

// Throws ParameterFileError ("file:line: ...").
[[nodiscard]] Scenario read_scenario(const std::filesystem::path& path);

}  // namespace slimo::parameters
