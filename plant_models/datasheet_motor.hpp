// A DC motor described by its SI datasheet values, converted to the per-unit plant of
// thesis 5.2.3. The nominal torque is chosen as M_n = U_n I_n / Omega_n so that one
// per-unit flux phi serves both u_i = phi n (5.10) and m_e = phi i (5.11).
#pragma once

#include <optional>
#include <string>

#include "plant_models/plant_parameters.hpp"

namespace slimo::plant_models {

struct DatasheetMotor {
  std::string name;
  double R = 0.0;                // terminal resistance [Ohm]
  double L = 0.0;                // terminal inductance [H]
  double J = 0.0;                // total inertia referred to the shaft [kg m^2]
  double torque_constant = 0.0;  // K_T = C_m Phi [Nm/A] (= back-EMF constant in V s/rad)
  double U_n = 0.0;              // nominal voltage [V]
  double I_n = 0.0;              // nominal current [A]
  double Omega_n_rpm = 0.0;      // nominal speed [rpm]
  double Theta_n_turn = 1.0;     // nominal displacement [turn]
  double counts_per_turn = 0.0;  // encoder counts per turn (after quadrature)
  double bridge_voltage = 0.0;   // DC-link voltage U_e [V]; 0 means U_n
  double delta_sh = 0.1;         // hysteresis threshold of the switching law (per-unit)
};

// Converts to the per-unit rigid plant (5.9, 5.15, 5.16); returns an error naming the first
// value that is missing or not strictly positive.
[[nodiscard]] std::optional<std::string> to_per_unit(const DatasheetMotor& m, PlantParameters& out);

// Maxon F2260, winding 881 (course B. Bayle, annex C, table C.1), with a 500-line encoder
// (2000 counts per turn) and one turn as nominal displacement.
[[nodiscard]] DatasheetMotor maxon_f2260_881();

}  // namespace slimo::plant_models
