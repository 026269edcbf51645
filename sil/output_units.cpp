#include "sil/output_units.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "plant_models/per_unit_bases.hpp"

namespace slimo::sil {

std::string OutputUnits::named(std::string_view name, std::string_view unit) const {
  if (!si) {
    return std::string(name);
  }
  std::string suffix(unit);
  for (char& c : suffix) {
    c = c == '/' ? '_' : c;
  }
  return fmt::format("{}_{}", name, suffix);
}

OutputUnits si_units(const plant_models::PlantParameters& p, double k_i, bool speed_controlled) {
  using plant_models::Quantity;
  const plant_models::PerUnitBases b = plant_models::bases_of(p);
  OutputUnits u;
  u.si = true;
  u.current = b.current_A;
  u.command = b.current_A / k_i;  // i = w_1 / k_i in sliding mode
  u.speed = b.speed_rad_s;
  u.position = b.position_rad;
  u.torque = b.torque_Nm;
  u.voltage = b.voltage_V;
  u.controlled = speed_controlled ? u.speed : u.position;
  u.controlled_unit =
      plant_models::si_unit(speed_controlled ? Quantity::Speed : Quantity::Position);
  return u;
}

OutputUnits output_units(std::string_view name, const plant_models::PlantParameters& p, double k_i,
                         bool speed_controlled) {
  if (name == "pu") {
    return {};
  }
  if (name == "si") {
    return si_units(p, k_i, speed_controlled);
  }
  throw std::invalid_argument(
      fmt::format("--units {}: the units are pu (per-unit, the default) or si", name));
}

void convert_result(nlohmann::json& j, const OutputUnits& u) {
  j["units"] = u.si ? "si" : "pu";
  if (!u.si) {
    return;
  }
  const auto convert = [&](const char* key, double scale, std::string_view unit) {
    if (!j.contains(key)) {
      return;
    }
    nlohmann::json value = j[key];
    if (value.is_number()) {
      value = value.get<double>() * scale;
    }
    j.erase(key);
    j[u.named(key, unit)] = value;  // null (not reached) stays null
  };
  convert("peak_current", u.current, "A");
  convert("current_ripple", u.current, "A");
  convert("peak_speed", u.speed, "rad/s");
  for (const char* key : {"final_error", "final_error_rms", "torque_step_peak_deviation", "step"}) {
    convert(key, u.controlled, u.controlled_unit);
  }
}

}  // namespace slimo::sil
