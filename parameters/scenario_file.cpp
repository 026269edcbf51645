#include "parameters/scenario_file.hpp"

#include <cmath>

#include <fmt/format.h>

#include "firmware/parameter_validation.hpp"
#include "parameters/current_loop_choice.hpp"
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

// A limit: a number (per-unit) or a string with a unit of quantity q ("2.5A").
std::optional<plant_models::PhysicalValue> physical(const TomlReader& r, const toml::table& t,
                                                    std::string_view key, std::string_view section,
                                                    plant_models::Quantity q) {
  if (!t.contains(key)) {
    return std::nullopt;
  }
  const toml::node& v = *t.get(key);
  if (!v.is_string()) {
    return plant_models::PhysicalValue{r.real(t, key, section), false};
  }
  std::string why;
  if (const auto value = plant_models::parse_physical(*v.value<std::string>(), q, &why)) {
    return value;
  }
  r.fail(v, fmt::format("'{}' in [{}]: {}", key, section, why));
}

std::optional<bool> boolean(const TomlReader& r, const toml::table& t, std::string_view key,
                            std::string_view section) {
  if (!t.contains(key)) {
    return std::nullopt;
  }
  const toml::node& v = *t.get(key);
  if (!v.is_boolean()) {
    r.fail(v, fmt::format("'{}' in [{}] must be true or false", key, section));
  }
  return v.value<bool>();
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
    // A resistant torque may carry its unit ("0.5Nm"); a set point is per-unit.
    const auto value = key == "torque"
                           ? physical(r, t, "value", key, plant_models::Quantity::Torque)
                           : std::optional(plant_models::PhysicalValue{r.real(t, "value", key)});
    if (!value) {
      r.missing(t, key, "value");
    }
    const ScenarioStep s{r.real(t, "t", key), value->value, value->si};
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
  f.viscous = real(r, *t, "viscous", key);
  f.coulomb = physical(r, *t, "coulomb", key, plant_models::Quantity::Torque);
  f.stiction = t->contains("stiction")
                   ? physical(r, *t, "stiction", key, plant_models::Quantity::Torque)
                   : f.coulomb;
  const auto negative = [](const auto& v) { return v && v->value < 0.0; };
  for (const auto& [name, below] :
       {std::pair{"viscous", f.viscous && *f.viscous < 0.0},
        std::pair{"coulomb", negative(f.coulomb)}, std::pair{"stiction", negative(f.stiction)}}) {
    if (below) {
      r.fail(*t->get(name), fmt::format("'{}' in [{}] must be >= 0", name, key));
    }
  }
  // In one unit the order is checked here; a per-unit and an SI value, once on the plant.
  if (f.coulomb && f.stiction && f.coulomb->si == f.stiction->si &&
      f.stiction->value < f.coulomb->value) {
    r.fail(*t, fmt::format("[{}] stiction must be >= coulomb", key));
  }
  return f;
}

// The origin of every value of `t`, under "PREFIX.KEY" (plain KEY without a prefix); a
// value that is itself a table (set, gains) gives its keys as "KEY.NAME".
void note_origins(const TomlReader& r, const toml::table& t, std::string_view prefix,
                  Origins& out) {
  for (const auto& [key, node] : t) {
    const std::string name =
        prefix.empty() ? std::string(key.str()) : fmt::format("{}.{}", prefix, key.str());
    if (node.is_table()) {
      note_origins(r, *node.as_table(), name, out);
    } else {
      out[name] = fmt::format("{}:{}: {}", r.file(), node.source().begin.line, name);
    }
  }
}

// The origins of a scenario's values: what designs the controller, and what the run takes.
void note_origins(const TomlReader& r, const toml::table& root, Scenario& s) {
  for (const auto& [key, node] : root) {
    const std::string_view section = key.str();
    const bool design = section == "plant" || section == "design" || section == "limits";
    Origins& out = design ? s.design.origins : s.run.origins;
    if (const toml::table* t = node.as_table()) {
      const bool keyed = section == "friction" || section == "motor_friction";
      note_origins(r, *t, keyed ? section : std::string_view(), out);
    } else if (const toml::array* steps = node.as_array()) {
      for (std::size_t i = 0; i < steps->size(); ++i) {
        out[fmt::format("{}.{}", section, i)] =
            fmt::format("{}:{}: [[{}]]", r.file(), (*steps)[i].source().begin.line, section);
      }
    }
  }
  // The explicit gains are the run's (the design is made without them).
  for (auto it = s.design.origins.begin(); it != s.design.origins.end();) {
    if (it->first.starts_with("gains.")) {
      s.run.origins.insert(*it);
      it = s.design.origins.erase(it);
    } else {
      ++it;
    }
  }
}

// One layer over another: a value `over` gives replaces `under`'s, and with it the origin.
class Stack {
 public:
  Stack(Origins& under, const Origins& over) : under_(under), over_(over) {}

  template <typename T>
  void take(std::optional<T>& under, const std::optional<T>& over, std::string_view key) {
    if (over) {
      under = over;
      replace_origins(key, false);
    }
  }

  void replace(std::vector<ScenarioStep>& under, const std::vector<ScenarioStep>& over,
               std::string_view key) {
    if (!over.empty()) {
      under = over;
      replace_origins(key, true);
    }
  }

  // A NAME = VALUE list appends: under's entries keep their origins beside over's.
  void append(std::vector<std::pair<std::string, double>>& under,
              const std::vector<std::pair<std::string, double>>& over, std::string_view key) {
    under.insert(under.end(), over.begin(), over.end());
    for (const auto& [name, value] : over) {
      const std::string item = fmt::format("{}.{}", key, name);
      under_.erase(item);
      if (const auto it = over_.find(item); it != over_.end()) {
        under_.insert(*it);
      }
    }
  }

  void friction(FrictionFields& under, const FrictionFields& over, std::string_view key) {
    take(under.viscous, over.viscous, fmt::format("{}.viscous", key));
    take(under.coulomb, over.coulomb, fmt::format("{}.coulomb", key));
    take(under.stiction, over.stiction, fmt::format("{}.stiction", key));
  }

 private:
  // Drops under's origin of `key` (a list: of its items, "KEY.*") and takes over's.
  void replace_origins(std::string_view key, bool list) {
    const auto matches = [&](const std::string& name) {
      return list ? name.starts_with(fmt::format("{}.", key)) : name == key;
    };
    std::erase_if(under_, [&](const auto& entry) { return matches(entry.first); });
    for (const auto& entry : over_) {
      if (matches(entry.first)) {
        under_.insert(entry);
      }
    }
  }

  Origins& under_;
  const Origins& over_;
};

// [run] current_loop and the digital loop's ADC; the delay's bound needs the sampling rate,
// which a flag may give: the command checks it (parameters/current_loop_choice.hpp).
void read_current_loop(const TomlReader& r, const toml::table& t, RunFields& run) {
  run.current_loop = text(r, t, "current_loop", "run");
  if (run.current_loop) {
    const auto choice = parse_current_loop(*run.current_loop);
    if (const auto* why = std::get_if<std::string>(&choice)) {
      r.fail(*t.get("current_loop"), fmt::format("'current_loop' in [run]: {}", *why));
    }
  }
  if (t.contains("adc_bits")) {
    const auto bits = r.integer(t, "adc_bits", "run");
    if (bits < kMinAdcBits || bits > kMaxAdcBits) {
      r.fail(*t.get("adc_bits"),
             fmt::format("'adc_bits' in [run] must be {} to {}", kMinAdcBits, kMaxAdcBits));
    }
    run.adc_bits = static_cast<int>(bits);
  }
  run.adc_full_scale = real(r, t, "adc_full_scale", "run");
  if (run.adc_full_scale &&
      !(*run.adc_full_scale > 0.0 && *run.adc_full_scale <= kMaxAdcFullScale)) {
    r.fail(*t.get("adc_full_scale"),
           fmt::format("'adc_full_scale' in [run] must be > 0 and at most {:g} (the current at "
                       "the ADC's largest code, per-unit)",
                       kMaxAdcFullScale));
  }
  run.adc_delay = real(r, t, "adc_delay", "run");
  if (run.adc_delay && !(*run.adc_delay >= 0.0)) {
    r.fail(*t.get("adc_delay"), "'adc_delay' in [run] must be >= 0 s");
  }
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
    using plant_models::Quantity;
    d.i_max = physical(r, *t, "i_max", "limits", Quantity::Current);
    d.n_max = physical(r, *t, "n_max", "limits", Quantity::Speed);
    d.m_r_max = physical(r, *t, "m_r_max", "limits", Quantity::Torque);
    d.speed_limit = text(r, *t, "speed_limit", "limits");
  }
  if (const auto* t = section(
          r, root, "run",
          {"mode", "duration", "speed", "delay", "dac_bits", "dac_full_scale", "in_position_band",
           "current_loop", "adc_bits", "adc_full_scale", "adc_delay"})) {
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
    read_current_loop(r, *t, run);
    run.in_position_band = real(r, *t, "in_position_band", "run");
    if (run.in_position_band &&
        !(*run.in_position_band > 0.0 && *run.in_position_band <= kMaxInPositionBand)) {
      r.fail(*t->get("in_position_band"),
             fmt::format("'in_position_band' in [run] must be a number of counts > 0 and at "
                         "most {:g}, such as 1",
                         kMaxInPositionBand));
    }
  }
  run.setpoints = steps(r, root, "setpoint");
  run.torque = steps(r, root, "torque");
  if (run.setpoints.empty()) {
    throw ParameterFileError(
        fmt::format("{}: a scenario needs at least one [[setpoint]]", r.file()));
  }
  if (const auto* t = section(r, root, "output",
                              {"trace", "plot", "trace_rate", "trace_events", "json", "units"})) {
    run.trace = text(r, *t, "trace", "output");
    run.plot = text(r, *t, "plot", "output");
    run.trace_rate = real(r, *t, "trace_rate", "output");
    if (run.trace_rate && !(*run.trace_rate > 0.0 && *run.trace_rate <= kMaxTraceRate)) {
      r.fail(*t->get("trace_rate"),
             fmt::format("'trace_rate' in [output] must be > 0 and at most {:g} (rows per "
                         "second of simulated time), such as 1000",
                         kMaxTraceRate));
    }
    run.trace_events = boolean(r, *t, "trace_events", "output");
    run.json = boolean(r, *t, "json", "output");
    run.units = text(r, *t, "units", "output");
    if (run.units && *run.units != "pu" && *run.units != "si") {
      r.fail(*t->get("units"), fmt::format("'units' in [output] must be \"pu\" (per-unit) or "
                                           "\"si\", not \"{}\"",
                                           *run.units));
    }
  }
  note_origins(r, root, s);
  return s;
}

std::optional<std::string> origin_of(const Origins& origins, std::string_view key) {
  const auto it = origins.find(key);
  return it == origins.end() ? std::nullopt : std::optional(it->second);
}

std::string source_of(const Origins& origins, std::string_view key, std::string_view flag,
                      std::string_view value) {
  const auto it = origins.find(key);
  return it == origins.end() ? fmt::format("{} {}", flag, value)
                             : fmt::format("{} = {}", it->second, value);
}

DesignFields overlay(DesignFields under, const DesignFields& over) {
  Stack stack(under.origins, over.origins);
  stack.take(under.plant, over.plant, "preset");
  stack.append(under.plant_set, over.plant_set, "set");
  stack.take(under.structure, over.structure, "structure");
  stack.take(under.poles, over.poles, "poles");
  stack.take(under.kw, over.kw, "kw");
  stack.take(under.method, over.method, "method");
  stack.take(under.speed_model, over.speed_model, "speed_model");
  stack.take(under.design_model, over.design_model, "design_model");
  stack.take(under.te, over.te, "te");
  stack.take(under.i_max, over.i_max, "i_max");
  stack.take(under.n_max, over.n_max, "n_max");
  stack.take(under.m_r_max, over.m_r_max, "m_r_max");
  stack.take(under.speed_limit, over.speed_limit, "speed_limit");
  return under;
}

Scenario overlay(Scenario under, const Scenario& over) {
  under.design = overlay(under.design, over.design);
  RunFields& u = under.run;
  const RunFields& o = over.run;
  Stack stack(u.origins, o.origins);
  stack.friction(u.friction, o.friction, "friction");
  stack.friction(u.motor_friction, o.motor_friction, "motor_friction");
  stack.append(u.gains, o.gains, "gains");
  stack.take(u.mode, o.mode, "mode");
  stack.take(u.speed, o.speed, "speed");
  stack.take(u.duration, o.duration, "duration");
  stack.take(u.delay, o.delay, "delay");
  stack.take(u.dac_full_scale, o.dac_full_scale, "dac_full_scale");
  stack.take(u.dac_bits, o.dac_bits, "dac_bits");
  stack.take(u.in_position_band, o.in_position_band, "in_position_band");
  stack.take(u.current_loop, o.current_loop, "current_loop");
  stack.take(u.adc_bits, o.adc_bits, "adc_bits");
  stack.take(u.adc_full_scale, o.adc_full_scale, "adc_full_scale");
  stack.take(u.adc_delay, o.adc_delay, "adc_delay");
  stack.replace(u.setpoints, o.setpoints, "setpoint");
  stack.replace(u.torque, o.torque, "torque");
  stack.take(u.trace, o.trace, "trace");
  stack.take(u.plot, o.plot, "plot");
  stack.take(u.trace_rate, o.trace_rate, "trace_rate");
  stack.take(u.trace_events, o.trace_events, "trace_events");
  stack.take(u.json, o.json, "json");
  stack.take(u.units, o.units, "units");
  return under;
}

}  // namespace slimo::parameters
