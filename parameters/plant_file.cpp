#include "parameters/plant_file.hpp"

#include <cmath>
#include <memory>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "plant_models/linear_models.hpp"

#include "parameters/toml_reader.hpp"

namespace slimo::parameters {

namespace {

// Which of two keys that say one thing the table gives (never both): the key, and whether
// one was given at all (else `a`, for the error that it is missing).
std::pair<std::string_view, bool> one_of(const TomlReader& r, const toml::table& t,
                                         std::string_view a, std::string_view b) {
  if (t.contains(a) && t.contains(b)) {
    r.fail(*t.get(b),
           fmt::format("[datasheet] gives '{}' and '{}': they say one thing, give one", a, b));
  }
  return {t.contains(b) ? b : a, t.contains(a) || t.contains(b)};
}

plant_models::DatasheetMotor read_datasheet(const TomlReader& r, const toml::table& t,
                                            const std::filesystem::path& path) {
  r.only(t, "datasheet",
         {"name", "R", "L", "J", "torque_constant", "U_n", "I_n", "Omega_n", "Theta_n",
          "counts_per_turn", "encoder_lines", "bridge_voltage", "current_limit", "delta_sh",
          "hysteresis_A"});
  plant_models::DatasheetMotor m;
  m.name = t.contains("name") ? r.text(t, "name", "datasheet") : path.stem().string();
  m.R = r.real(t, "R", "datasheet");
  m.L = r.real(t, "L", "datasheet");
  m.J = r.real(t, "J", "datasheet");
  m.torque_constant = r.real(t, "torque_constant", "datasheet");
  m.U_n = r.real(t, "U_n", "datasheet");
  m.I_n = r.real(t, "I_n", "datasheet");
  m.Omega_n_rpm = r.real(t, "Omega_n", "datasheet");
  m.Theta_n_turn = r.real(t, "Theta_n", "datasheet");
  // An incremental encoder's lines give four counts each (quadrature).
  m.counts_per_turn = one_of(r, t, "counts_per_turn", "encoder_lines").first == "encoder_lines"
                          ? 4.0 * r.real(t, "encoder_lines", "datasheet")
                          : r.real(t, "counts_per_turn", "datasheet");
  if (t.contains("bridge_voltage")) {
    m.bridge_voltage = r.real(t, "bridge_voltage", "datasheet");
  }
  if (t.contains("current_limit")) {
    m.current_limit = r.real(t, "current_limit", "datasheet");
    if (!(m.current_limit > 0.0)) {
      r.fail(*t.get("current_limit"), "'current_limit' in [datasheet] must be > 0 [A]");
    }
  }
  // The hysteresis of the switching law s = w_1 - k_i i in amperes of current (k_i = 1, the
  // designs' current-loop gain): per-unit on I_n (1.76, 5.3).
  const auto [hysteresis, given] = one_of(r, t, "delta_sh", "hysteresis_A");
  if (given && hysteresis == "hysteresis_A") {
    m.delta_sh = r.real(t, "hysteresis_A", "datasheet") / m.I_n;
  } else if (given) {
    m.delta_sh = r.real(t, "delta_sh", "datasheet");
  }
  return m;
}

// The value of `key` if the table gives it, else `otherwise`.
double real_or(const TomlReader& r, const toml::table& t, std::string_view key,
               std::string_view section, double otherwise) {
  return t.contains(key) ? r.real(t, key, section) : otherwise;
}

// [load]: a rotary load (J, gear_ratio, K_theta) or a table on a screw (mass, screw_lead, K_l),
// and its relative damping delta_0.
plant_models::ElasticLoad read_load(const TomlReader& r, const toml::table& t) {
  r.only(t, "load", {"J", "gear_ratio", "K_theta", "mass", "screw_lead", "K_l", "delta_0"});
  plant_models::ElasticLoad l;
  l.J = real_or(r, t, "J", "load", 0.0);
  l.gear_ratio = real_or(r, t, "gear_ratio", "load", 1.0);
  l.K_theta = real_or(r, t, "K_theta", "load", 0.0);
  l.mass = real_or(r, t, "mass", "load", 0.0);
  l.screw_lead = real_or(r, t, "screw_lead", "load", 0.0);
  l.K_l = real_or(r, t, "K_l", "load", 0.0);
  l.delta_0 = r.real(t, "delta_0", "load");
  if (l.linear() && t.contains("gear_ratio")) {
    r.fail(*t.get("gear_ratio"),
           "[load] gear_ratio is for a rotary load (J, K_theta); a table on a screw has its "
           "screw_lead");
  }
  return l;
}

// [friction] or [motor_friction]: coulomb and stiction (default: coulomb) in N m, or on a
// screw's table in N (`unit` says which the file must use, in the key's name).
plant_models::SiFriction read_si_friction(const TomlReader& r, const toml::table& t,
                                          std::string_view section, std::string_view unit) {
  const std::string coulomb = fmt::format("coulomb_{}", unit);
  const std::string stiction = fmt::format("stiction_{}", unit);
  r.only(t, section, {coulomb, stiction});
  plant_models::SiFriction f;
  f.coulomb = real_or(r, t, coulomb, section, 0.0);
  f.stiction = real_or(r, t, stiction, section, f.coulomb);
  return f;
}

std::vector<double> numbers(const TomlReader& r, const toml::node& n, std::string_view key) {
  const toml::array* a = n.as_array();
  if (a == nullptr) {
    r.fail(n, fmt::format("'{}' in [state_space] must be an array of numbers", key));
  }
  std::vector<double> out;
  for (const auto& e : *a) {
    const auto v = e.value<double>();
    if (!v || !(e.is_floating_point() || e.is_integer()) || !std::isfinite(*v)) {
      r.fail(e, fmt::format("'{}' in [state_space] must hold finite numbers", key));
    }
    out.push_back(*v);
  }
  return out;
}

const toml::node& node(const TomlReader& r, const toml::table& t, std::string_view key) {
  const toml::node* n = t.get(key);
  if (n == nullptr) {
    r.missing(t, "state_space", key);
  }
  return *n;
}

plant_models::LinearModel read_state_space(const TomlReader& r, const toml::table& t) {
  r.only(t, "state_space", {"states", "A", "b", "c"});
  const toml::node& states = node(r, t, "states");
  plant_models::LinearModel m;
  if (!states.is_array() || states.as_array()->empty()) {
    r.fail(states, "'states' in [state_space] must be a non-empty array of names");
  }
  for (const auto& s : *states.as_array()) {
    const auto name = s.value<std::string>();
    const bool identifier = name && !name->empty() &&
                            name->find_first_not_of(
                                "abcdefghijklmnopqrstuvwxyzABCDEFGHIJ"
                                "KLMNOPQRSTUVWXYZ0123456789_") == std::string::npos;
    if (!identifier || *name == "x_R") {
      r.fail(s, "state names must be identifiers (letters, digits, _), not x_R");
    }
    m.states.push_back(*name);
  }
  const auto n = static_cast<Eigen::Index>(m.states.size());
  const toml::node& A = node(r, t, "A");
  if (!A.is_array() || static_cast<Eigen::Index>(A.as_array()->size()) != n) {
    r.fail(A, fmt::format("'A' in [state_space] must have {} rows", n));
  }
  m.A.resize(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const toml::node& row = *A.as_array()->get(static_cast<std::size_t>(i));
    const auto values = numbers(r, row, "A");
    if (static_cast<Eigen::Index>(values.size()) != n) {
      r.fail(row, fmt::format("row {} of 'A' must have {} numbers", i + 1, n));
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      m.A(i, j) = values[static_cast<std::size_t>(j)];
    }
  }
  const auto vector_of = [&](std::string_view key) {
    const toml::node& v = node(r, t, key);
    const auto values = numbers(r, v, key);
    if (static_cast<Eigen::Index>(values.size()) != n) {
      r.fail(v, fmt::format("'{}' in [state_space] must have {} numbers", key, n));
    }
    return Eigen::Map<const Eigen::VectorXd>(values.data(), n).eval();
  };
  m.b = vector_of("b");
  m.c = vector_of("c").transpose();
  m.b_v = Eigen::VectorXd::Zero(n);
  return m;
}

// [per_unit]: a rigid or two-mass plant as its per-unit parameters, every one of its kind
// given (a file slimo identify wrote, or one written by hand: nothing taken from a preset
// unsaid).
plant_models::PlantParameters read_per_unit(const TomlReader& r, const toml::table& t,
                                            const std::filesystem::path& path) {
  const std::string kind_name = r.text(t, "kind", "per_unit");
  const auto kind = parse_name<plant_models::PlantKind>(kind_name);
  if (!kind || *kind == plant_models::PlantKind::StateSpace) {
    r.fail(*t.get("kind"), "'kind' in [per_unit] is \"rigid\" or \"two-mass\"");
  }
  plant_models::PlantParameters p;
  p.kind = *kind;
  p.preset = t.contains("name") ? r.text(t, "name", "per_unit") : path.stem().string();
  KeySet allowed{"kind", "name"};
  for (const auto* d : plant_models::parameters_of(p.kind)) {
    allowed.emplace(d->name);
  }
  r.only(t, "per_unit", allowed);
  for (const auto* d : plant_models::parameters_of(p.kind)) {
    if (const auto problem =
            plant_models::set_parameter(p, d->name, r.real(t, d->name, "per_unit"))) {
      r.fail(*t.get(d->name), *problem);
    }
  }
  return p;
}

// [friction] of a per-unit plant: coulomb, stiction (default: coulomb) and viscous, per-unit
// on the plant's bases (6.9.1).
void read_per_unit_friction(const TomlReader& r, const toml::table& t,
                            plant_models::PlantFileDefaults& d) {
  r.only(t, "friction", {"coulomb", "stiction", "viscous"});
  d.coulomb = real_or(r, t, "coulomb", "friction", 0.0);
  d.stiction = real_or(r, t, "stiction", "friction", d.coulomb);
  d.viscous = real_or(r, t, "viscous", "friction", 0.0);
  if (!(d.coulomb >= 0.0) || !(d.stiction >= d.coulomb) || !(d.viscous >= 0.0)) {
    r.fail(t, "[friction] needs stiction >= coulomb >= 0 and viscous >= 0 (per-unit)");
  }
}

// [motor_friction] of a per-unit two-mass plant: the motor side's coulomb and stiction.
void read_per_unit_motor_friction(const TomlReader& r, const toml::table& t,
                                  plant_models::PlantParameters& p) {
  if (p.kind != plant_models::PlantKind::TwoMass) {
    r.fail(t,
           "[motor_friction] is the motor side of a two-mass plant; a rigid plant's friction "
           "is [friction]");
  }
  r.only(t, "motor_friction", {"coulomb", "stiction"});
  auto& d = p.defaults;
  d.motor_coulomb = real_or(r, t, "coulomb", "motor_friction", 0.0);
  d.motor_stiction = real_or(r, t, "stiction", "motor_friction", d.motor_coulomb);
  if (!(d.motor_coulomb >= 0.0) || !(d.motor_stiction >= d.motor_coulomb)) {
    r.fail(t, "[motor_friction] needs stiction >= coulomb >= 0 (per-unit)");
  }
}

plant_models::PlantParameters read_per_unit_file(const TomlReader& r, const toml::table& root,
                                                 const std::filesystem::path& path) {
  r.only(root, "top level", {"per_unit", "friction", "motor_friction"});
  plant_models::PlantParameters p = read_per_unit(r, r.table(root, "per_unit", "top level"), path);
  if (root.contains("friction")) {
    read_per_unit_friction(r, r.table(root, "friction", "top level"), p.defaults);
  }
  if (root.contains("motor_friction")) {
    read_per_unit_motor_friction(r, r.table(root, "motor_friction", "top level"), p);
  }
  return p;
}

// A motor's plant file: [datasheet], and [load], [friction], [motor_friction] if given.
plant_models::DatasheetMotor read_motor(const TomlReader& r, const toml::table& root,
                                        const std::filesystem::path& path) {
  plant_models::DatasheetMotor m = read_datasheet(r, r.table(root, "datasheet", "top level"), path);
  if (root.contains("load")) {
    m.load = read_load(r, r.table(root, "load", "top level"));
  }
  // A table's friction is a force on its screw; every other body's a torque at its shaft.
  const bool table = m.load && m.load->linear();
  if (root.contains("friction")) {
    m.friction =
        read_si_friction(r, r.table(root, "friction", "top level"), "friction", table ? "N" : "Nm");
  }
  if (root.contains("motor_friction")) {
    m.motor_friction =
        read_si_friction(r, r.table(root, "motor_friction", "top level"), "motor_friction", "Nm");
  }
  return m;
}

}  // namespace

plant_models::DatasheetMotor read_datasheet_file(const std::filesystem::path& path) {
  const TomlReader r(path.string());
  const toml::table root = r.parse();
  r.only(root, "top level", {"datasheet", "load", "friction", "motor_friction"});
  return read_motor(r, root, path);
}

plant_models::PlantParameters read_plant_file(const std::filesystem::path& path) {
  const TomlReader r(path.string());
  const toml::table root = r.parse();
  if (root.contains("per_unit")) {
    return read_per_unit_file(r, root, path);
  }
  r.only(root, "top level",
         {"datasheet", "state_space", "per_unit", "load", "friction", "motor_friction"});
  plant_models::PlantParameters p;
  if (root.contains("state_space")) {
    for (const auto& [key, node] : root) {
      if (key.str() != "state_space") {
        r.fail(node, fmt::format("[{}] is for a motor's [datasheet]; a [state_space] plant takes "
                                 "no other table",
                                 key.str()));
      }
    }
    p.kind = plant_models::PlantKind::StateSpace;
    p.preset = path.stem().string();
    p.state_space = std::make_shared<const plant_models::LinearModel>(
        read_state_space(r, r.table(root, "state_space", "top level")));
    return p;
  }
  const auto sheet = read_motor(r, root, path);
  if (const auto problem = plant_models::to_per_unit(sheet, p)) {
    throw ParameterFileError(fmt::format("{}: {}", path.string(), *problem));
  }
  return p;
}

}  // namespace slimo::parameters

namespace slimo::parameters {

std::string per_unit_plant_text(const plant_models::PlantParameters& p,
                                const std::vector<std::string>& comments) {
  std::string out;
  for (const auto& c : comments) {
    out += fmt::format("# {}\n", c);
  }
  out += fmt::format("[per_unit]\nkind = \"{}\"\nname = \"{}\"\n", name_of(p.kind), p.preset);
  for (const auto* d : plant_models::parameters_of(p.kind)) {
    out += fmt::format("{} = {:.9g}  # {} [{}]\n", d->name, plant_models::get_parameter(p, *d),
                       d->meaning, d->unit);
  }
  const auto& f = p.defaults;
  out += fmt::format(
      "\n[friction]  # per-unit torques on the plant's bases (6.9.1)\ncoulomb = {:.9g}\n"
      "stiction = {:.9g}\nviscous = {:.9g}\n",
      f.coulomb, f.stiction, f.viscous);
  if (p.kind == plant_models::PlantKind::TwoMass) {
    out += fmt::format(
        "\n[motor_friction]  # the motor side's, per-unit\ncoulomb = {:.9g}\nstiction = {:.9g}\n",
        f.motor_coulomb, f.motor_stiction);
  }
  return out;
}

}  // namespace slimo::parameters
