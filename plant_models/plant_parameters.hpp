// Per-unit plant descriptions (thesis 5.2.3, 5.3, 6.3.2, 6.6) and their presets.
//
// Lower-case quantities are per-unit, time in seconds. A plant also carries its nominal
// values so that results can be shown in SI units.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "firmware/enum_names.hpp"

namespace slimo::plant_models {

// Rigid DC-motor drive (5.2), two-mass elastic axis (6.3), or a general single-input linear
// system given by its state-space matrices (for the design library, chapter 1).
enum class PlantKind { Rigid, TwoMass, StateSpace };

struct LinearModel;

struct NominalValues {
  double U_n = 200.0;           // nominal voltage [V]
  double I_n = 20.0;            // nominal armature current [A]
  double Omega_n_rpm = 1900.0;  // nominal speed [rpm]
  double Theta_n_turn = 0.2;    // nominal displacement [turn]
};

// What a plant file says of the runs on it, per-unit on its bases (parameters/plant_file.hpp):
// dry friction, and the amplifier's current limit. A run's own friction and limit override it.
struct PlantFileDefaults {
  double coulomb = 0.0, stiction = 0.0;              // the load (rigid: the motor), (6.9.1)
  double motor_coulomb = 0.0, motor_stiction = 0.0;  // the two-mass axis' motor side
  double viscous = 0.0;                 // k_v, the load's (rigid: the motor's) viscous friction
  std::optional<double> current_limit;  // |i| the amplifier delivers at most
};

struct PlantParameters {
  PlantKind kind = PlantKind::Rigid;
  std::string preset;  // name it was built from ("rigid", "two-mass", a datasheet file ...)

  // Armature circuit and bridge (5.8-5.12, 5.3).
  double T_a = 26.54e-3;  // armature time constant L_a/R_a [s]
  double r_a = 0.0307;    // per-unit armature resistance
  double phi = 1.0;       // per-unit flux (u_i = phi n, m_e = phi i)
  double u_max = 1.0;     // bridge output u in {u_max, -u_max}

  // Rigid mechanics (5.13-5.15).
  double T_m = 278e-3;  // mechanical time constant [s]

  // Two-mass elastic mechanics (6.45-6.48).
  double T_M = 266e-3;   // motor-side mechanical time constant [s]
  double T_L = 12e-3;    // load-side mechanical time constant [s]
  double k_t = 10.4;     // per-unit stiffness of the screw
  double delta_0 = 0.4;  // relative damping in free motion; alpha_t follows from (6.57b)

  double T_theta = 6.316e-3;  // Theta_n / Omega_n (5.15) [s]
  double N_cap = 1440.0;      // encoder counts per nominal displacement (5.16)
  double delta_sh = 0.1;      // hysteresis threshold of the switching law (1.76)

  NominalValues nominal;
  PlantFileDefaults defaults;

  // The model of a StateSpace plant (A, b, c, state names); null for the motor plants.
  std::shared_ptr<const LinearModel> state_space;

  // alpha_t = 2 delta_0 sqrt(k_t T_M T_L / (T_theta (T_M + T_L)))  -- thesis (6.57b)
  [[nodiscard]] double alpha_t() const;
  // Total inertia seen by the motor current: T_m (rigid) or T_M + T_L (two-mass).
  [[nodiscard]] double total_mechanical_time_constant() const;
  [[nodiscard]] double u_min() const { return -u_max; }
};

// Eigenfrequencies and dampings of the two-mass system (thesis 6.5, eq. 6.56-6.67).
struct TwoMassEigenfrequencies {
  double omega_0 = 0.0, omega_0M = 0.0, omega_0L = 0.0;  // natural frequencies [rad/s]
  double delta_0 = 0.0, delta_0M = 0.0, delta_0L = 0.0;  // relative dampings
  double omega = 0.0, omega_M = 0.0, omega_L = 0.0;      // damped frequencies [rad/s]
};
[[nodiscard]] TwoMassEigenfrequencies two_mass_eigenfrequencies(const PlantParameters& p);

// One overridable parameter of a plant (for --set NAME=VALUE and the parameter file).
struct ParameterDescriptor {
  std::string_view name;
  std::string_view meaning;
  std::string_view unit;
  double PlantParameters::*member;
  double NominalValues::*nominal_member;  // set instead of member for nominal values
  bool rigid;                             // applies to the rigid plant
  bool two_mass;                          // applies to the two-mass plant
  bool zero_allowed = false;              // the value may be 0 (an undamped screw, 6.8.4)
};
[[nodiscard]] const std::vector<ParameterDescriptor>& parameter_descriptors();
[[nodiscard]] std::vector<const ParameterDescriptor*> parameters_of(PlantKind kind);
[[nodiscard]] double get_parameter(const PlantParameters& p, const ParameterDescriptor& d);

// Sets a parameter by name; returns an error message when the name is unknown for this
// plant or the value is out of range (every parameter is finite and > 0; delta_0 >= 0).
[[nodiscard]] std::optional<std::string> set_parameter(PlantParameters& p, std::string_view name,
                                                       double value);
// Checks every parameter; returns the first problem found.
[[nodiscard]] std::optional<std::string> validate(const PlantParameters& p);

// Built-in presets: "rigid" (thesis 5.3), "two-mass" (thesis 6.6) and the datasheet example
// "maxon-f2260-881" (course annex C). Returns nullopt for an unknown name.
[[nodiscard]] std::optional<PlantParameters> preset(std::string_view name);
[[nodiscard]] std::vector<std::string_view> preset_names();

}  // namespace slimo::plant_models

namespace slimo {

template <>
struct EnumNames<plant_models::PlantKind> {
  static constexpr std::array entries{
      EnumName{plant_models::PlantKind::Rigid, "rigid"},
      EnumName{plant_models::PlantKind::TwoMass, "two-mass"},
      EnumName{plant_models::PlantKind::StateSpace, "state-space"},
  };
};

}  // namespace slimo
