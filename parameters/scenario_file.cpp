#include "parameters/scenario_file.hpp"

#include <cmath>

#include <fmt/format.h>

#include "parameters/toml_reader.hpp"

namespace slimo::parameters {

namespace {

std::optional<std::string> text(const TomlReader& r, const toml::table& t, std::string_view key,
                                std::string_view section) {
  return t.contains(key) ? std::optional(r.text(t, key, section)) : std::nullopt;
}

std::optional<double> real(const TomlReader& r, const toml::table& t, std::string_view key,
                           std::string_view section) {
  return t.contains(key) ? std::optional(r.real(t, key, section)) : std::nullopt;
}

std::vector<std::pair<std::string, double>> numbers(const TomlReader& r, const toml::table& t,
                                                    std::string_view key,
                                                    std::string_view section) {
  std::vector<std::pair<std::string, double>> out;
  if (!t.contains(key)) {
    return out;
  }
  const toml::table& inner = r.table(t, key, section);
  const std::string where = fmt::format("{}.{}", section, key);
  for (const auto& [name, node] : inner) {
    out.emplace_back(std::string(name.str()), r.real(inner, name.str(), where));
  }
  return out;
}

std::vector<ScenarioStep> steps(const TomlReader& r, const toml::table& root,
                                std::string_view key) {
  std::vector<ScenarioStep> out;
  const toml::node* n = root.get(key);
  if (n == nullptr) {
    return out;
  }
  if (!n->is_array_of_tables()) {
    r.fail(*n, fmt::format("'{}' must be an array of tables ([[{}]])", key, key));
  }
  double previous = -INFINITY;
  for (const auto& item : *n->as_array()) {
    const toml::table& t = *item.as_table();
    r.only(t, key, {"t", "value"});
    const ScenarioStep s{r.real(t, "t", key), r.real(t, "value", key)};
    if (s.t < 0.0 || s.t < previous) {
      r.fail(t, fmt::format("[[{}]] times must be >= 0 and in increasing order", key));
    }
    previous = s.t;
    out.push_back(s);
  }
  return out;
}

const toml::table* section(const TomlReader& r, const toml::table& root, std::string_view key,
                           const KeySet& allowed) {
  if (!root.contains(key)) {
    return nullptr;
  }
  const toml::table& t = r.table(root, key, "top level");
  r.only(t, key, allowed);
  return &t;
}

// [friction] (the load; rigid: the motor) or [motor_friction] (two-mass motor side).
plant_models::Friction friction(const TomlReader& r, const toml::table& root,
                                std::string_view key) {
  plant_models::Friction f;
  const auto* t = section(r, root, key, {"viscous", "coulomb", "stiction"});
  if (t == nullptr) {
    return f;
  }
  for (const char* name : {"viscous", "coulomb", "stiction"}) {
    if (t->contains(name) && r.real(*t, name, key) < 0.0) {
      r.fail(*t->get(name), fmt::format("'{}' in [{}] must be >= 0", name, key));
    }
  }
  f.viscous = real(r, *t, "viscous", key).value_or(0.0);
  f.coulomb = real(r, *t, "coulomb", key).value_or(0.0);
  f.stiction = real(r, *t, "stiction", key).value_or(f.coulomb);
  if (f.stiction < f.coulomb) {
    r.fail(*t, fmt::format("[{}] stiction must be >= coulomb", key));
  }
  return f;
}

}  // namespace

Scenario read_scenario(const std::filesystem::path& path) {
  const TomlReader r(path.string());
  const toml::table root = r.parse();
  r.only(root, "top level",
         {"plant", "friction", "motor_friction", "design", "limits", "run", "setpoint", "torque",
          "output"});
  Scenario s;
  if (const auto* t = section(r, root, "plant", {"preset", "set"})) {
    s.plant = text(r, *t, "preset", "plant");
    s.plant_set = numbers(r, *t, "set", "plant");
  }
  s.friction = friction(r, root, "friction");
  s.motor_friction = friction(r, root, "motor_friction");
  if (const auto* t = section(
          r, root, "design",
          {"structure", "te", "poles", "kw", "method", "speed_model", "design_model", "gains"})) {
    s.structure = text(r, *t, "structure", "design");
    s.te = real(r, *t, "te", "design");
    s.poles = text(r, *t, "poles", "design");
    if (!s.poles && t->contains("poles")) {
      r.fail(*t->get("poles"), "'poles' in [design] must be a string like \"-80,-80+80j\"");
    }
    s.kw = t->contains("kw") && t->get("kw")->is_number()
               ? std::optional(fmt::format("{}", r.real(*t, "kw", "design")))
               : text(r, *t, "kw", "design");
    s.method = text(r, *t, "method", "design");
    s.speed_model = text(r, *t, "speed_model", "design");
    s.design_model = text(r, *t, "design_model", "design");
    s.gains = numbers(r, *t, "gains", "design");
  }
  if (const auto* t = section(r, root, "limits", {"i_max", "n_max", "speed_limit", "m_r_max"})) {
    s.i_max = real(r, *t, "i_max", "limits");
    s.n_max = real(r, *t, "n_max", "limits");
    s.m_r_max = real(r, *t, "m_r_max", "limits");
    s.speed_limit = text(r, *t, "speed_limit", "limits");
  }
  if (const auto* t = section(
          r, root, "run", {"mode", "duration", "speed", "delay", "dac_bits", "dac_full_scale"})) {
    s.mode = text(r, *t, "mode", "run");
    s.duration = real(r, *t, "duration", "run");
    s.speed = text(r, *t, "speed", "run");
    s.delay = real(r, *t, "delay", "run");
    if (t->contains("dac_bits")) {
      const auto bits = r.integer(*t, "dac_bits", "run");
      if (bits < 2 || bits > 24) {
        r.fail(*t->get("dac_bits"), "'dac_bits' in [run] must be 2 to 24");
      }
      s.dac_bits = static_cast<int>(bits);
    }
    s.dac_full_scale = real(r, *t, "dac_full_scale", "run");
    if (s.duration && !(*s.duration > 0.0)) {
      r.fail(*t->get("duration"), "'duration' in [run] must be > 0");
    }
  }
  s.setpoints = steps(r, root, "setpoint");
  s.torque = steps(r, root, "torque");
  if (s.setpoints.empty()) {
    throw ParameterFileError(
        fmt::format("{}: a scenario needs at least one [[setpoint]]", r.file()));
  }
  if (const auto* t = section(r, root, "output", {"trace", "plot", "json"})) {
    s.trace = text(r, *t, "trace", "output");
    s.plot = text(r, *t, "plot", "output");
    if (t->contains("json")) {
      const toml::node& j = *t->get("json");
      if (!j.is_boolean()) {
        r.fail(j, "'json' in [output] must be true or false");
      }
      s.json = *j.value<bool>();
    }
  }
  return s;
}

}  // namespace slimo::parameters
