// A DC motor described by its SI datasheet values, converted to the per-unit plant of
// thesis 5.2.3. The nominal torque is chosen as M_n = U_n I_n / Omega_n so that one
// per-unit flux phi serves both u_i = phi n (5.10) and m_e = phi i (5.11).
#pragma once

#include <optional>
#include <string>

#include "plant_models/plant_parameters.hpp"

namespace slimo::plant_models {

// A load behind an elastic transmission (6.2, 6.3): a rotary load behind a gear, or a table
// on a screw. Either J and K_theta, or mass, screw_lead and K_l.
struct ElasticLoad {
  double J = 0.0;           // rotary load: its inertia at its own shaft [kg m^2]
  double gear_ratio = 1.0;  // motor turns per load turn (1: a direct coupling)
  double K_theta = 0.0;     // torsional stiffness at the load's shaft [N m/rad] (6.6)
  double mass = 0.0;        // linear axis: the table's mass [kg]
  double screw_lead = 0.0;  // the table's travel per turn of the screw [m] (6.1)
  double K_l = 0.0;         // stiffness of the screw and its nut [N/m] (6.6)
  double delta_0 = 0.0;     // relative damping of the free oscillation (6.6, 6.57b)
  [[nodiscard]] bool linear() const { return mass > 0.0 || screw_lead > 0.0 || K_l > 0.0; }
};

// Dry friction in SI: torques at the body's shaft [N m], or on a screw's table forces [N].
struct SiFriction {
  double coulomb = 0.0;
  double stiction = 0.0;
};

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
  double current_limit = 0.0;    // the amplifier's current limit [A]; 0: none given
  // With a load, J is the motor side only (rotor, coupling, screw) and the plant two-mass.
  std::optional<ElasticLoad> load;
  SiFriction friction;        // on the load (rigid: the motor shaft)
  SiFriction motor_friction;  // two-mass: on the motor side [N m]
};

// Converts to the per-unit plant (5.9, 5.15, 5.16; with a load the two-mass axis, 6.19-6.21,
// referred to the motor shaft by 6.1-6.7); returns an error naming the first value that is
// missing or out of range.
[[nodiscard]] std::optional<std::string> to_per_unit(const DatasheetMotor& m, PlantParameters& out);

// Maxon F2260, winding 881 (course B. Bayle, annex C, table C.1), with a 500-line encoder
// (2000 counts per turn) and one turn as nominal displacement.
[[nodiscard]] DatasheetMotor maxon_f2260_881();

}  // namespace slimo::plant_models
