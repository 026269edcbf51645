// A plant given in a TOML file (for --plant FILE.toml), either an SI datasheet of a DC motor
// (converted to the per-unit plant of 5.2.3) or a general single-input linear system. Every
// key, its unit and its meaning: docs/units.md.
//
//   [datasheet]                       |  [state_space]
//   name = "maxon-f2260-881"          |  states = ["x1", "x2", "x3"]
//   R = 0.381        # [Ohm]          |  A = [[0, 1, 0], [0, 0, 1], [-1, -2, -3]]
//   L = 0.14e-3      # [H]            |  b = [0, 0, 1]
//   J = 1.29e-4      # [kg m^2]       |  c = [1, 0, 0]   # the controlled output
//   torque_constant = 0.0501  # [Nm/A]
//   U_n = 15.0       # [V]
//   I_n = 5.87       # [A]
//   Omega_n = 2740.0 # [rpm], the speed n = 1 means (the Maxon preset: no-load)
//   Theta_n = 1.0    # [turn]
//   counts_per_turn = 2000.0  # or encoder_lines = 500 (4 counts a line)
//   bridge_voltage = 15.0  # optional, default U_n
//   current_limit = 10.0   # optional: the amplifier's [A], the default i_max and its ceiling
//   delta_sh = 0.1         # optional; or hysteresis_A = 0.587 (delta_sh I_n, k_i = 1)
//
//   [load]            # optional: the two-mass axis (6.3); J above is then the motor side only
//   J = 1.2e-3        # a rotary load's inertia [kg m^2], gear_ratio = g (motor turns a turn),
//   K_theta = 166.3   #   its stiffness at the load's shaft [N m/rad]; or a table on a screw:
//   delta_0 = 0.4     #   mass [kg], screw_lead [m], K_l [N/m] (6.1-6.7); damping (6.6)
//
//   [friction]        # optional: the runs' friction unless they give theirs, on the load
//   coulomb_Nm = 1.0  #   (rigid: the motor shaft) [N m]; a table's coulomb_N, stiction_N [N]
//   stiction_Nm = 1.5 # [motor_friction]: the two-mass motor side, coulomb_Nm, stiction_Nm
//
// Or the per-unit plant itself, as slimo identify writes it (every parameter of its kind):
//   [per_unit]
//   kind = "rigid"    # or "two-mass"
//   T_a = 0.02654 ... # each name --set takes, per-unit or in s (docs/units.md)
//   [friction]        # optional, per-unit torques: coulomb, stiction (default coulomb), viscous
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "plant_models/datasheet_motor.hpp"
#include "plant_models/plant_parameters.hpp"

namespace slimo::parameters {

// Throws ParameterFileError with file:line and the key.
[[nodiscard]] plant_models::DatasheetMotor read_datasheet_file(const std::filesystem::path& path);

// Any kind of plant file; throws ParameterFileError.
[[nodiscard]] plant_models::PlantParameters read_plant_file(const std::filesystem::path& path);

// The [per_unit] plant file of a rigid or two-mass plant, its friction the plant's defaults;
// each of `comments` a comment line at the top (where the values come from).
[[nodiscard]] std::string per_unit_plant_text(const plant_models::PlantParameters& p,
                                              const std::vector<std::string>& comments);

}  // namespace slimo::parameters
