#include "plant_models/datasheet_motor.hpp"

#include <cmath>
#include <numbers>
#include <utility>

#include <fmt/format.h>

namespace slimo::plant_models {

std::optional<std::string> to_per_unit(const DatasheetMotor& m, PlantParameters& out) {
  const std::pair<const char*, double> required[] = {{"R", m.R},
                                                     {"L", m.L},
                                                     {"J", m.J},
                                                     {"torque_constant", m.torque_constant},
                                                     {"U_n", m.U_n},
                                                     {"I_n", m.I_n},
                                                     {"Omega_n", m.Omega_n_rpm},
                                                     {"Theta_n", m.Theta_n_turn},
                                                     {"counts_per_turn", m.counts_per_turn},
                                                     {"delta_sh", m.delta_sh}};
  for (const auto& [name, value] : required) {
    if (!std::isfinite(value) || value <= 0.0) {
      return fmt::format("datasheet value {} = {} is out of range: it must be finite and > 0", name,
                         value);
    }
  }
  const double omega_n = m.Omega_n_rpm * 2.0 * std::numbers::pi / 60.0;  // [rad/s]
  const double theta_n = m.Theta_n_turn * 2.0 * std::numbers::pi;        // [rad]
  const double M_n = m.U_n * m.I_n / omega_n;                            // [Nm]
  PlantParameters p;
  p.kind = PlantKind::Rigid;
  p.preset = m.name;
  p.r_a = m.R * m.I_n / m.U_n;                   // (5.9)
  p.T_a = m.L / m.R;                             // (5.9)
  p.phi = m.torque_constant * omega_n / m.U_n;   // (5.10)
  p.T_m = m.J * omega_n / M_n;                   // (5.15)
  p.T_theta = theta_n / omega_n;                 // (5.15)
  p.N_cap = m.counts_per_turn * m.Theta_n_turn;  // (5.16)
  p.u_max = (m.bridge_voltage > 0.0 ? m.bridge_voltage : m.U_n) / m.U_n;
  p.delta_sh = m.delta_sh;
  p.nominal = {m.U_n, m.I_n, m.Omega_n_rpm, m.Theta_n_turn};
  out = p;
  return std::nullopt;
}

DatasheetMotor maxon_f2260_881() {
  DatasheetMotor m;
  m.name = "maxon-f2260-881";
  m.R = 0.381;                  // line 8 [Ohm]
  m.L = 0.14e-3;                // line 18 [H]
  m.J = 1290e-7;                // line 17, 1290 g cm^2 [kg m^2]
  m.torque_constant = 50.1e-3;  // line 14 [Nm/A]
  m.U_n = 15.0;                 // line 2 [V]
  m.I_n = 5.87;                 // line 10, max. continuous current [A]
  m.Omega_n_rpm = 2740.0;       // line 3, no-load speed [rpm]
  m.Theta_n_turn = 1.0;
  m.counts_per_turn = 2000.0;
  m.delta_sh = 0.1;
  return m;
}

}  // namespace slimo::plant_models
