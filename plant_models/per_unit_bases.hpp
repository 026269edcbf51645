// The SI values of the per-unit system's bases (thesis 5.2.3, 6.2.3; docs/units.md), and a
// value given either per-unit (a bare number) or with an SI unit ("2.5A", "3000rpm").
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "plant_models/plant_parameters.hpp"

namespace slimo::plant_models {

enum class Quantity { Current, Speed, Position, Torque, Voltage };

// x = X / X_n (5.7): the X_n of each quantity, in A, rad/s, rad, N m and V.
struct PerUnitBases {
  double current_A = 0.0;     // I_n
  double speed_rad_s = 0.0;   // Omega_n
  double position_rad = 0.0;  // Theta_n
  double torque_Nm = 0.0;     // M_n = U_n I_n / Omega_n (6.24)
  double voltage_V = 0.0;     // U_n
  [[nodiscard]] double of(Quantity q) const;
};

// The bases of a motor plant (rigid or two-mass); throws std::invalid_argument for a
// state-space plant, which has no nominal values.
[[nodiscard]] PerUnitBases bases_of(const PlantParameters& p);

// The SI unit a base is in ("A", "rad/s", "rad", "Nm", "V") and the quantity's name ("a
// current").
[[nodiscard]] std::string_view si_unit(Quantity q);
[[nodiscard]] std::string_view quantity_name(Quantity q);

// A value of one quantity: per-unit, or in SI (the unit given converted to the SI unit).
struct PhysicalValue {
  double value = 0.0;
  bool si = false;
  // Per-unit on the plant's bases (5.7).
  [[nodiscard]] double per_unit(Quantity q, const PlantParameters& p) const;
};

// "2.5" (per-unit), "2.5A", "2.5 A", "300mA", "3000rpm", "314rad/s", "1.5Nm", "0.5turn", ...:
// the units of quantity q only. Nothing when the text is not a finite number with one of
// them; `why` then says what is wrong and which units the quantity takes.
[[nodiscard]] std::optional<PhysicalValue> parse_physical(std::string_view text, Quantity q,
                                                          std::string* why = nullptr);

}  // namespace slimo::plant_models
