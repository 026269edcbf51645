#include "parameters/scenario_file.hpp"

#include <cmath>

#include <fmt/format.h>

#include "firmware/parameter_validation.hpp"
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
FrictionFields friction(const TomlReader& r, const toml::table& root, std::string_view key) {
  FrictionFields f;
  const auto* t = section(r, root, key, {"viscous", "coulomb", "stiction"});
  if (t == nullptr) {
    return f;
  }
  for (const char* name : {"viscous", "coulomb", "stiction"}) {
    if (t->contains(name) && r.real(*t, name, key) < 0.0) {
      r.fail(*t->get(name), fmt::format("'{}' in [{}] must be >= 0", name, key));
    }
  }
  f.viscous = real(r, *t, "viscous", key);
  f.coulomb = real(r, *t, "coulomb", key);
  f.stiction = t->contains("stiction") ? real(r, *t, "stiction", key) : f.coulomb;
  if (f.stiction.value_or(0.0) < f.coulomb.value_or(0.0)) {
    r.fail(*t, fmt::format("[{}] stiction must be >= coulomb", key));
  }
  return f;
}

template <typename T>
void take(std::optional<T>& under, const std::optional<T>& over) {
  if (over) {
    under = over;
  }
}

template <typename T>
void append(std::vector<T>& under, const std::vector<T>& over) {
  under.insert(under.end(), over.begin(), over.end());
}

void replace(std::vector<ScenarioStep>& under, const std::vector<ScenarioStep>& over) {
  if (!over.empty()) {
    under = over;
  }
}

FrictionFields overlay(FrictionFields under, const FrictionFields& over) {
  take(under.viscous, over.viscous);
  take(under.coulomb, over.coulomb);
  take(under.stiction, over.stiction);
  return under;
}

}  // namespace

Scenario read_scenario(const std::filesystem::path& path) {
  const TomlReader r(path.string());
  const toml::table root = r.parse();
  r.only(root, "top level",
         {"plant", "friction", "motor_friction", "design", "limits", "run", "setpoint", "torque",
          "output"});
  Scenario s;
  DesignFields& d = s.design;
  RunFields& run = s.run;
  if (const auto* t = section(r, root, "plant", {"preset", "set"})) {
    d.plant = text(r, *t, "preset", "plant");
    d.plant_set = numbers(r, *t, "set", "plant");
  }
  run.friction = friction(r, root, "friction");
  run.motor_friction = friction(r, root, "motor_friction");
  if (const auto* t = section(
          r, root, "design",
          {"structure", "te", "poles", "kw", "method", "speed_model", "design_model", "gains"})) {
    d.structure = text(r, *t, "structure", "design");
    d.te = real(r, *t, "te", "design");
    d.poles = text(r, *t, "poles", "design");
    if (!d.poles && t->contains("poles")) {
      r.fail(*t->get("poles"), "'poles' in [design] must be a string like \"-80,-80+80j\"");
    }
    d.kw = t->contains("kw") && t->get("kw")->is_number()
               ? std::optional(fmt::format("{}", r.real(*t, "kw", "design")))
               : text(r, *t, "kw", "design");
    d.method = text(r, *t, "method", "design");
    d.speed_model = text(r, *t, "speed_model", "design");
    d.design_model = text(r, *t, "design_model", "design");
    run.gains = numbers(r, *t, "gains", "design");
  }
  if (const auto* t = section(r, root, "limits", {"i_max", "n_max", "speed_limit", "m_r_max"})) {
    d.i_max = real(r, *t, "i_max", "limits");
    d.n_max = real(r, *t, "n_max", "limits");
    d.m_r_max = real(r, *t, "m_r_max", "limits");
    d.speed_limit = text(r, *t, "speed_limit", "limits");
  }
  if (const auto* t = section(r, root, "run",
                              {"mode", "duration", "speed", "delay", "dac_bits", "dac_full_scale",
                               "in_position_band"})) {
    run.mode = text(r, *t, "mode", "run");
    run.duration = real(r, *t, "duration", "run");
    run.speed = text(r, *t, "speed", "run");
    run.delay = real(r, *t, "delay", "run");
    if (t->contains("dac_bits")) {
      const auto bits = r.integer(*t, "dac_bits", "run");
      if (bits < firmware::kDacBitsMin || bits > firmware::kDacBitsMax) {
        r.fail(*t->get("dac_bits"), fmt::format("'dac_bits' in [run] must be {} to {}",
                                                firmware::kDacBitsMin, firmware::kDacBitsMax));
      }
      run.dac_bits = static_cast<int>(bits);
    }
    run.dac_full_scale = real(r, *t, "dac_full_scale", "run");
    if (run.dac_full_scale &&
        !firmware::dac_full_scale_valid(static_cast<float>(*run.dac_full_scale))) {
      r.fail(*t->get("dac_full_scale"),
             fmt::format("'dac_full_scale' in [run] must be > 0 and at most {} (w_1 at the DAC's "
                         "largest code, per-unit)",
                         firmware::kMaxDacFullScale));
    }
    if (run.duration && !(*run.duration > 0.0)) {
      r.fail(*t->get("duration"), "'duration' in [run] must be > 0");
    }
    run.in_position_band = real(r, *t, "in_position_band", "run");
    if (run.in_position_band &&
        !(std::isfinite(*run.in_position_band) && *run.in_position_band > 0.0)) {
      r.fail(*t->get("in_position_band"),
             "'in_position_band' in [run] must be a finite number of counts > 0, such as 1");
    }
  }
  run.setpoints = steps(r, root, "setpoint");
  run.torque = steps(r, root, "torque");
  if (run.setpoints.empty()) {
    throw ParameterFileError(
        fmt::format("{}: a scenario needs at least one [[setpoint]]", r.file()));
  }
  if (const auto* t = section(r, root, "output", {"trace", "plot", "json"})) {
    run.trace = text(r, *t, "trace", "output");
    run.plot = text(r, *t, "plot", "output");
    if (t->contains("json")) {
      const toml::node& j = *t->get("json");
      if (!j.is_boolean()) {
        r.fail(j, "'json' in [output] must be true or false");
      }
      run.json = j.value<bool>();
    }
  }
  return s;
}

DesignFields overlay(DesignFields under, const DesignFields& over) {
  take(under.plant, over.plant);
  append(under.plant_set, over.plant_set);
  take(under.structure, over.structure);
  take(under.poles, over.poles);
  take(under.kw, over.kw);
  take(under.method, over.method);
  take(under.speed_model, over.speed_model);
  take(under.design_model, over.design_model);
  take(under.te, over.te);
  take(under.i_max, over.i_max);
  take(under.n_max, over.n_max);
  take(under.m_r_max, over.m_r_max);
  take(under.speed_limit, over.speed_limit);
  return under;
}

Scenario overlay(Scenario under, const Scenario& over) {
  under.design = overlay(under.design, over.design);
  RunFields& u = under.run;
  const RunFields& o = over.run;
  u.friction = overlay(u.friction, o.friction);
  u.motor_friction = overlay(u.motor_friction, o.motor_friction);
  append(u.gains, o.gains);
  take(u.mode, o.mode);
  take(u.speed, o.speed);
  take(u.duration, o.duration);
  take(u.delay, o.delay);
  take(u.dac_full_scale, o.dac_full_scale);
  take(u.dac_bits, o.dac_bits);
  take(u.in_position_band, o.in_position_band);
  replace(u.setpoints, o.setpoints);
  replace(u.torque, o.torque);
  take(u.trace, o.trace);
  take(u.plot, o.plot);
  take(u.json, o.json);
  return under;
}

}  // namespace slimo::parameters
