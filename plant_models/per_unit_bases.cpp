#include "plant_models/per_unit_bases.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "plant_models/finite_number.hpp"

namespace slimo::plant_models {

namespace {

constexpr double kRadPerTurn = 2.0 * std::numbers::pi;

struct Unit {
  std::string_view symbol;
  Quantity quantity;
  double to_si;  // SI value of one of this unit
};

// Longest symbols of a quantity first, so that "mA" is not read as "A" after an "m".
constexpr std::array kUnits{
    Unit{"mA", Quantity::Current, 1e-3},           Unit{"A", Quantity::Current, 1.0},
    Unit{"rad/s", Quantity::Speed, 1.0},           Unit{"rpm", Quantity::Speed, kRadPerTurn / 60.0},
    Unit{"turn", Quantity::Position, kRadPerTurn}, Unit{"rad", Quantity::Position, 1.0},
    Unit{"mNm", Quantity::Torque, 1e-3},           Unit{"Nm", Quantity::Torque, 1.0},
    Unit{"mV", Quantity::Voltage, 1e-3},           Unit{"V", Quantity::Voltage, 1.0},
};

std::string units_of(Quantity q) {
  std::string list;
  for (const Unit& u : kUnits) {
    if (u.quantity == q) {
      list.append(list.empty() ? "" : ", ").append(u.symbol);
    }
  }
  return list;
}

// The number before a unit, which may have blanks between them ("2.5 A").
std::optional<double> number_before_unit(std::string_view text) {
  while (!text.empty() && text.back() == ' ') {
    text.remove_suffix(1);
  }
  return finite_number(text);
}

}  // namespace

double PerUnitBases::of(Quantity q) const {
  switch (q) {
    case Quantity::Current:
      return current_A;
    case Quantity::Speed:
      return speed_rad_s;
    case Quantity::Position:
      return position_rad;
    case Quantity::Torque:
      return torque_Nm;
    case Quantity::Voltage:
      return voltage_V;
  }
  return 0.0;
}

PerUnitBases bases_of(const PlantParameters& p) {
  if (p.kind == PlantKind::StateSpace) {
    throw std::invalid_argument(
        "a state-space plant has no nominal values: give its values per-unit (bare numbers)");
  }
  PerUnitBases b;
  b.current_A = p.nominal.I_n;
  b.speed_rad_s = p.nominal.Omega_n_rpm * kRadPerTurn / 60.0;
  b.position_rad = p.nominal.Theta_n_turn * kRadPerTurn;
  b.voltage_V = p.nominal.U_n;
  b.torque_Nm = b.voltage_V * b.current_A / b.speed_rad_s;  // P_n = M_n Omega_n (6.24)
  return b;
}

std::string_view si_unit(Quantity q) {
  switch (q) {
    case Quantity::Current:
      return "A";
    case Quantity::Speed:
      return "rad/s";
    case Quantity::Position:
      return "rad";
    case Quantity::Torque:
      return "Nm";
    case Quantity::Voltage:
      return "V";
  }
  return "";
}

std::string_view quantity_name(Quantity q) {
  switch (q) {
    case Quantity::Current:
      return "a current";
    case Quantity::Speed:
      return "a speed";
    case Quantity::Position:
      return "a position";
    case Quantity::Torque:
      return "a torque";
    case Quantity::Voltage:
      return "a voltage";
  }
  return "";
}

double PhysicalValue::per_unit(Quantity q, const PlantParameters& p) const {
  return si ? value / bases_of(p).of(q) : value;
}

std::optional<PhysicalValue> parse_physical(std::string_view text, Quantity q, std::string* why) {
  if (const auto bare = finite_number(text)) {
    return PhysicalValue{*bare, false};
  }
  for (const Unit& u : kUnits) {
    if (!text.ends_with(u.symbol)) {
      continue;
    }
    const auto number = number_before_unit(text.substr(0, text.size() - u.symbol.size()));
    if (number && u.quantity == q) {
      return PhysicalValue{*number * u.to_si, true};
    }
    if (number && why != nullptr) {
      *why = fmt::format("'{}': {} is not a unit of {} (give {} or a bare per-unit number)", text,
                         u.symbol, quantity_name(q), units_of(q));
      return std::nullopt;
    }
  }
  if (why != nullptr) {
    *why = fmt::format("'{}' is not a finite number, per-unit, or with a unit of {} ({})", text,
                       quantity_name(q), units_of(q));
  }
  return std::nullopt;
}

}  // namespace slimo::plant_models
