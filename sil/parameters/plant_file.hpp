// A plant given as an SI datasheet in TOML (for --plant FILE.toml):
//
//   [datasheet]
//   name = "maxon-f2260-881"
//   R = 0.381              # terminal resistance [Ohm]
//   L = 0.14e-3            # inductance [H]
//   J = 1.29e-4            # inertia [kg m^2]
//   torque_constant = 0.0501   # [Nm/A]
//   U_n = 15.0             # nominal voltage [V]
//   I_n = 5.87             # nominal current [A]
//   Omega_n = 2740.0       # nominal speed [rpm]
//   Theta_n = 1.0          # nominal displacement [turn]
//   counts_per_turn = 2000.0
//   bridge_voltage = 15.0  # optional, default U_n
//   delta_sh = 0.1         # optional
#pragma once

#include <filesystem>

#include "plant_models/datasheet_motor.hpp"

namespace slimo::parameters {

// Throws ParameterFileError with file:line and the key.
[[nodiscard]] plant_models::DatasheetMotor read_datasheet_file(const std::filesystem::path& path);

}  // namespace slimo::parameters
