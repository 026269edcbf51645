#include "plant_models/plant_parameters.hpp"

#include <cmath>

#include <fmt/format.h>

#include "firmware/parameter_validation.hpp"
#include "plant_models/datasheet_motor.hpp"

namespace slimo::plant_models {

double PlantParameters::alpha_t() const {
  return 2.0 * delta_0 * std::sqrt(k_t * T_M * T_L / (T_theta * (T_M + T_L)));  // (6.57b)
}

double PlantParameters::total_mechanical_time_constant() const {
  return kind == PlantKind::Rigid ? T_m : T_M + T_L;
}

TwoMassEigenfrequencies two_mass_eigenfrequencies(const PlantParameters& p) {
  TwoMassEigenfrequencies f;
  const double a = p.alpha_t();
  f.omega_0 = std::sqrt(p.k_t / p.T_theta * (1.0 / p.T_M + 1.0 / p.T_L));  // (6.56)
  f.omega_0M = std::sqrt(p.k_t / p.T_theta / p.T_M);                       // (6.61)
  f.omega_0L = std::sqrt(p.k_t / p.T_theta / p.T_L);                       // (6.64)
  f.delta_0 = a * p.T_theta / (2.0 * p.k_t) * f.omega_0;                   // (6.57a)
  f.delta_0M = a * p.T_theta / (2.0 * p.k_t) * f.omega_0M;                 // (6.62)
  f.delta_0L = a * p.T_theta / (2.0 * p.k_t) * f.omega_0L;                 // (6.65)
  const auto damped = [](double w0, double d) { return w0 * std::sqrt(std::max(0.0, 1 - d * d)); };
  f.omega = damped(f.omega_0, f.delta_0);      // (6.59)
  f.omega_M = damped(f.omega_0M, f.delta_0M);  // (6.63)
  f.omega_L = damped(f.omega_0L, f.delta_0L);  // (6.66)
  return f;
}

const std::vector<ParameterDescriptor>& parameter_descriptors() {
  using P = PlantParameters;
  using N = NominalValues;
  static const std::vector<ParameterDescriptor> table = {
      {"T_a", "armature time constant L_a/R_a", "s", &P::T_a, nullptr, true, true},
      {"r_a", "per-unit armature resistance", "1", &P::r_a, nullptr, true, true},
      {"phi", "per-unit flux", "1", &P::phi, nullptr, true, true},
      {"u_max", "bridge output voltage (per-unit)", "1", &P::u_max, nullptr, true, true},
      {"T_m", "mechanical time constant", "s", &P::T_m, nullptr, true, false},
      {"T_M", "motor-side mechanical time constant", "s", &P::T_M, nullptr, false, true},
      {"T_L", "load-side mechanical time constant", "s", &P::T_L, nullptr, false, true},
      {"k_t", "per-unit stiffness of the transmission", "1", &P::k_t, nullptr, false, true},
      {"delta_0", "relative damping in free motion", "1", &P::delta_0, nullptr, false, true, true},
      {"T_theta", "Theta_n / Omega_n", "s", &P::T_theta, nullptr, true, true},
      {"N_cap", "encoder counts per nominal displacement", "1", &P::N_cap, nullptr, true, true},
      {"delta_sh", "hysteresis threshold of the switching law", "1", &P::delta_sh, nullptr, true,
       true},
      {"U_n", "nominal voltage", "V", nullptr, &N::U_n, true, true},
      {"I_n", "nominal current", "A", nullptr, &N::I_n, true, true},
      {"Omega_n", "nominal speed", "rpm", nullptr, &N::Omega_n_rpm, true, true},
      {"Theta_n", "nominal displacement", "turn", nullptr, &N::Theta_n_turn, true, true},
  };
  return table;
}

std::vector<const ParameterDescriptor*> parameters_of(PlantKind kind) {
  std::vector<const ParameterDescriptor*> out;
  for (const auto& d : parameter_descriptors()) {
    if ((kind == PlantKind::Rigid && d.rigid) || (kind == PlantKind::TwoMass && d.two_mass)) {
      out.push_back(&d);
    }
  }
  return out;
}

double get_parameter(const PlantParameters& p, const ParameterDescriptor& d) {
  return d.member != nullptr ? p.*d.member : p.nominal.*d.nominal_member;
}

namespace {

// N_cap counts encoder lines: the firmware's range (a whole number a float32 holds exactly).
std::optional<std::string> encoder_counts_error(double value) {
  const double max = firmware::kMaxEncoderCounts;
  if (value >= 1.0 && value <= max && std::floor(value) == value) {
    return std::nullopt;
  }
  return fmt::format(
      "parameter N_cap = {} is out of range: the encoder's counts per nominal "
      "displacement must be a whole number from 1 to {}",
      value, max);
}

std::optional<std::string> range_error(const ParameterDescriptor& d, double value) {
  if (!(std::isfinite(value) && (value > 0.0 || (d.zero_allowed && value == 0.0)))) {
    return fmt::format("parameter {} = {} is out of range: it must be finite and {} 0", d.name,
                       value, d.zero_allowed ? ">=" : ">");
  }
  if (d.member == &PlantParameters::N_cap) {
    return encoder_counts_error(value);
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> set_parameter(PlantParameters& p, std::string_view name, double value) {
  for (const auto* d : parameters_of(p.kind)) {
    if (d->name != name) {
      continue;
    }
    if (auto problem = range_error(*d, value)) {
      return problem;
    }
    if (d->member != nullptr) {
      p.*d->member = value;
    } else {
      p.nominal.*d->nominal_member = value;
    }
    return std::nullopt;
  }
  std::string known;
  for (const auto* d : parameters_of(p.kind)) {
    known += known.empty() ? "" : ", ";
    known += d->name;
  }
  return fmt::format("unknown parameter '{}' for the {} plant (known: {})", name, name_of(p.kind),
                     known);
}

std::optional<std::string> validate(const PlantParameters& p) {
  for (const auto* d : parameters_of(p.kind)) {
    if (auto problem = range_error(*d, get_parameter(p, *d))) {
      return problem;
    }
  }
  return std::nullopt;
}

std::optional<PlantParameters> preset(std::string_view name) {
  if (name == "rigid") {
    PlantParameters p;
    p.kind = PlantKind::Rigid;
    p.preset = "rigid";
    return p;
  }
  if (name == "two-mass") {
    PlantParameters p;
    p.kind = PlantKind::TwoMass;
    p.preset = "two-mass";
    return p;
  }
  if (name == "maxon-f2260-881") {
    PlantParameters p;
    if (to_per_unit(maxon_f2260_881(), p)) {
      return std::nullopt;
    }
    return p;
  }
  return std::nullopt;
}

std::vector<std::string_view> preset_names() {
  return {"rigid", "two-mass", "maxon-f2260-881"};
}

}  // namespace slimo::plant_models
