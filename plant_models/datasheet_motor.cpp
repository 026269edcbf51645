#include "plant_models/datasheet_motor.hpp"

#include <cmath>
#include <numbers>
#include <string_view>
#include <utility>

#include <fmt/format.h>

namespace slimo::plant_models {

namespace {

std::optional<std::string> out_of_range(std::string_view name, double value) {
  if (std::isfinite(value) && value > 0.0) {
    return std::nullopt;
  }
  return fmt::format("datasheet value {} = {} is out of range: it must be finite and > 0", name,
                     value);
}

// The load referred to the motor shaft: its inertia and stiffness, and the motor-side torque of
// a unit load-side torque (or, on a screw, force).
struct ReferredLoad {
  double J = 0.0;  // [kg m^2]
  double K = 0.0;  // [N m/rad]
  double torque_per_load_unit = 1.0;
};

// A rotary load behind a gear of ratio g: J / g^2, K / g^2, M / g; a table on a screw of lead
// 2 pi alpha: m alpha^2 (6.5), K_l alpha^2 (6.7), F alpha (6.4).
std::optional<std::string> refer(const ElasticLoad& l, ReferredLoad& out) {
  if (l.linear()) {
    if (l.J != 0.0) {
      return "[load] gives both J (a rotary load) and mass, screw_lead or K_l (a table on a "
             "screw): give one kind";
    }
    for (const auto& [name, value] :
         {std::pair{"mass", l.mass}, std::pair{"screw_lead", l.screw_lead},
          std::pair{"K_l", l.K_l}}) {
      if (auto problem = out_of_range(name, value)) {
        return problem;
      }
    }
    const double alpha = l.screw_lead / (2.0 * std::numbers::pi);  // (6.1) [m/rad]
    out = {l.mass * alpha * alpha, l.K_l * alpha * alpha, alpha};
    return std::nullopt;
  }
  for (const auto& [name, value] : {std::pair{"J of [load]", l.J}, std::pair{"K_theta", l.K_theta},
                                    std::pair{"gear_ratio", l.gear_ratio}}) {
    if (auto problem = out_of_range(name, value)) {
      return problem;
    }
  }
  const double g = l.gear_ratio;
  out = {l.J / (g * g), l.K_theta / (g * g), 1.0 / g};
  return std::nullopt;
}

// Dry friction per-unit on M_n: stiction >= coulomb >= 0 (6.9.1).
std::optional<std::string> friction_per_unit(std::string_view table, const SiFriction& f,
                                             double torque_per_unit, double& coulomb,
                                             double& stiction) {
  if (!(std::isfinite(f.coulomb) && std::isfinite(f.stiction) && f.coulomb >= 0.0 &&
        f.stiction >= f.coulomb)) {
    return fmt::format("[{}] needs stiction >= coulomb >= 0, finite (coulomb = {}, stiction = {})",
                       table, f.coulomb, f.stiction);
  }
  coulomb = f.coulomb * torque_per_unit;
  stiction = f.stiction * torque_per_unit;
  return std::nullopt;
}

}  // namespace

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
    if (auto problem = out_of_range(name, value)) {
      return problem;
    }
  }
  if (!(std::isfinite(m.current_limit) && m.current_limit >= 0.0)) {
    return fmt::format(
        "datasheet value current_limit = {} A is out of range: it must be finite "
        "and > 0",
        m.current_limit);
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
  if (m.current_limit > 0.0) {
    p.defaults.current_limit = m.current_limit / m.I_n;
  }
  ReferredLoad load;  // rigid: the friction acts on the motor shaft itself
  if (m.load) {
    if (auto problem = refer(*m.load, load)) {
      return problem;
    }
    if (!(std::isfinite(m.load->delta_0) && m.load->delta_0 >= 0.0)) {
      return fmt::format(
          "[load] delta_0 = {} is out of range: the relative damping must be "
          "finite and >= 0 (6.6: the bench's is about 0.4)",
          m.load->delta_0);
    }
    p.kind = PlantKind::TwoMass;
    p.T_M = p.T_m;                   // (6.19): J is the motor side
    p.T_L = load.J * omega_n / M_n;  // (6.19), referred to the motor
    p.k_t = load.K * theta_n / M_n;  // (6.21)
    p.delta_0 = m.load->delta_0;
    p.T_m = p.T_M + p.T_L;
  } else if (m.motor_friction.coulomb != 0.0 || m.motor_friction.stiction != 0.0) {
    return "[motor_friction] is the motor side of a plant with a [load]; the rigid plant's "
           "friction is [friction]";
  }
  if (auto problem = friction_per_unit("friction", m.friction, load.torque_per_load_unit / M_n,
                                       p.defaults.coulomb, p.defaults.stiction)) {
    return problem;
  }
  if (auto problem = friction_per_unit("motor_friction", m.motor_friction, 1.0 / M_n,
                                       p.defaults.motor_coulomb, p.defaults.motor_stiction)) {
    return problem;
  }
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
