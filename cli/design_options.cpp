#include "cli/design_options.hpp"

#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli/design_text.hpp"
#include "cli/numbers.hpp"
#include "cli/plant_options.hpp"
#include "design/default_poles.hpp"
#include "design/design_error.hpp"

namespace slimo::cli {

namespace {

// The enum value `text` names, or DesignError "WHERE: unknown WHAT (the valid names)", WHERE
// the flag or the file's line and key (parameters::source_of).
template <typename E>
E parse_flag(const parameters::DesignFields& f, std::string_view key, std::string_view flag,
             const std::string& text, std::string_view what) {
  if (const auto v = parse_name<E>(text)) {
    return *v;
  }
  throw design::DesignError(fmt::format("{}: unknown {}; use one of {}",
                                        parameters::source_of(f.origins, key, flag, text), what,
                                        fmt::join(names_of<E>(), ", ")));
}

// A value that must be > 0 (a limit, the sampling period).
double positive(const parameters::DesignFields& f, std::string_view key, std::string_view flag,
                double value, std::string_view what) {
  if (!(value > 0.0 && std::isfinite(value))) {
    throw design::DesignError(
        fmt::format("{}: {} must be > 0; give a positive value",
                    parameters::source_of(f.origins, key, flag, fmt::format("{}", value)), what));
  }
  return value;
}

// The limit `key` (i_max, n_max, m_r_max) per-unit: as given, or from its SI value on the
// plant's bases (5.7), which a state-space plant does not have. With `what`, it must be > 0.
// Where a limit was given and its value as written, with its unit ("--i-max 30A").
std::string limit_source(const parameters::DesignFields& f, const plant_models::PhysicalValue& v,
                         std::string_view key, std::string_view flag, plant_models::Quantity q) {
  return parameters::source_of(
      f.origins, key, flag,
      fmt::format("{}{}", v.value, v.si ? plant_models::si_unit(q) : std::string_view()));
}

double limit_per_unit(const parameters::DesignFields& f,
                      const std::optional<plant_models::PhysicalValue>& given, std::string_view key,
                      std::string_view flag, plant_models::Quantity q,
                      const plant_models::PlantParameters& plant, const char* what = nullptr) {
  const plant_models::PhysicalValue& v = given.value();
  const auto source = [&] { return limit_source(f, v, key, flag, q); };
  double per_unit = 0.0;
  try {
    per_unit = v.per_unit(q, plant);
  } catch (const std::invalid_argument& e) {
    throw design::DesignError(fmt::format("{}: {}", source(), e.what()));
  }
  if (what != nullptr && !(per_unit > 0.0 && std::isfinite(per_unit))) {
    throw design::DesignError(
        fmt::format("{}: {} must be > 0; give a positive value", source(), what));
  }
  return per_unit;
}

// The largest current the amplifier of a plant file delivers, when it says (the default
// i_max is 1, the nominal current, otherwise).
constexpr double kDefaultCurrentLimit = 1.0;

// i_max: as given, within the amplifier's current limit, or that limit by default.
double current_limit(const parameters::DesignFields& f, const plant_models::PlantParameters& p) {
  const std::optional<double> amplifier = p.defaults.current_limit;
  if (!f.i_max) {
    return amplifier.value_or(kDefaultCurrentLimit);
  }
  const double i_max = limit_per_unit(f, f.i_max, "i_max", "--i-max",
                                      plant_models::Quantity::Current, p, "the current limit");
  if (amplifier && i_max > *amplifier * (1.0 + 1e-12)) {
    const double I_n = p.nominal.I_n;
    throw design::DesignError(fmt::format(
        "{}: the current limit i_max = {:.4g} ({:.4g} A) is above the amplifier's current_limit "
        "{:.4g} A ({:.4g} per-unit) of the plant file: the drive cannot deliver it; give at most "
        "that, or leave i_max out to take it",
        limit_source(f, *f.i_max, "i_max", "--i-max", plant_models::Quantity::Current), i_max,
        i_max * I_n, *amplifier * I_n, *amplifier));
  }
  return i_max;
}

// Runs parse on a value a file gave, prefixing its refusal with the file's line and key (a
// flag's refusal names the flag already).
template <typename Parse>
auto located(const parameters::DesignFields& f, std::string_view key, const Parse& parse) {
  const auto origin = f.origins.find(key);
  if (origin == f.origins.end()) {
    return parse();
  }
  try {
    return parse();
  } catch (const std::exception& e) {
    throw design::DesignError(fmt::format("{}: {}", origin->second, e.what()));
  }
}

}  // namespace

parameters::DesignFields design_defaults() {
  parameters::DesignFields d;
  d.plant = "rigid";
  d.te = 2.5e-3;
  d.kw = "zi";
  d.method = "sampled";
  d.design_model = "elastic";
  d.n_max = plant_models::PhysicalValue{0.6, false};
  d.m_r_max = plant_models::PhysicalValue{1.0, false};
  // structure, poles, speed model, speed limit and i_max: chosen by the plant or structure
  return d;
}

// braking-curve[:SHARE]: the braking current i_b as a share of i_max, 0.9 by default (the
// margin of about 10 % on the current of 5.6.8).
double braking_share(const std::string& mode, const std::string& where) {
  constexpr std::string_view prefix = "braking-curve:";
  if (!mode.starts_with(prefix)) {
    return design::kDefaultBrakingShare;
  }
  const auto share = finite_number(mode.substr(prefix.size()));
  if (!share || !(*share > 0.0) || *share > 1.0) {
    throw design::DesignError(fmt::format(
        "{}: braking-curve:SHARE needs the braking current's share of i_max in (0, 1]", where));
  }
  return *share;
}

design::Limits design_limits(const parameters::DesignFields& f, const design::DesignRequest& r) {
  design::Limits l;
  using plant_models::Quantity;
  l.i_max = current_limit(f, r.plant);
  l.n_max =
      limit_per_unit(f, f.n_max, "n_max", "--n-max", Quantity::Speed, r.plant, "the speed limit");
  l.m_r_max = limit_per_unit(f, f.m_r_max, "m_r_max", "--mr-max", Quantity::Torque, r.plant);
  // The bench of fig. 5.34 runs six segments (5.7.15); elsewhere a fixed limit is the
  // neutral default (the segments depend on m_r,max and n_max, which the user must choose).
  const bool bench =
      r.plant.preset == "rigid" && r.structure == design::Structure::PositionIntegrator;
  const std::string mode = f.speed_limit.value_or(bench ? "segments:6" : "fixed");
  const std::string where = parameters::source_of(f.origins, "speed_limit", "--speed-limit", mode);
  if (mode == "none") {
    l.speed_limit = design::SpeedLimitMode::None;
  } else if (mode == "fixed") {
    l.speed_limit = design::SpeedLimitMode::Fixed;
  } else if (mode.starts_with("segments:")) {
    l.speed_limit = design::SpeedLimitMode::Segments;
    const auto n = finite_number(mode.substr(9));
    if (!n || *n != std::floor(*n) || *n < 1 || *n > 1e6) {
      throw design::DesignError(fmt::format("{}: segments:N needs a whole number N >= 1", where));
    }
    l.segment_count = static_cast<int>(*n);
  } else if (mode == "braking-curve" || mode.starts_with("braking-curve:")) {
    l.speed_limit = design::SpeedLimitMode::BrakingCurve;
    l.braking_current = braking_share(mode, where) * l.i_max;
  } else {
    throw design::DesignError(
        fmt::format("{}: use none, fixed, segments:N or braking-curve[:SHARE]", where));
  }
  return l;
}

design::DesignRequest design_request(const parameters::DesignFields& f) {
  return design_request(
      f, located(f, "preset", [&] { return build_plant(f.plant.value(), f.plant_set); }));
}

design::DesignRequest design_request(const parameters::DesignFields& f,
                                     const plant_models::PlantParameters& plant) {
  design::DesignRequest r;
  r.plant = plant;
  const auto default_structure = [&] {
    switch (r.plant.kind) {
      case plant_models::PlantKind::Rigid:
        return "position-integrator";
      case plant_models::PlantKind::TwoMass:
        return "two-mass-partial";
      case plant_models::PlantKind::StateSpace:
        return "state-feedback";
    }
    return "";
  };
  const std::string structure_name = f.structure.value_or(default_structure());
  r.structure =
      parse_flag<design::Structure>(f, "structure", "--structure", structure_name, "structure");
  if (design::info(r.structure).plant != r.plant.kind) {
    throw design::DesignError(fmt::format("structure {} needs the {} plant, not {}", structure_name,
                                          name_of(design::info(r.structure).plant),
                                          name_of(r.plant.kind)));
  }
  r.method = parse_flag<design::Method>(f, "method", "--method", *f.method, "method");
  r.T_E = positive(f, "te", "--te", f.te.value(), "the sampling period T_E");
  r.kw = located(f, "kw", [&] { return parse_reference_gain(f.kw.value()); });
  if (f.speed_model) {
    r.speed_model = parse_flag<design::SpeedModel>(f, "speed_model", "--speed-model",
                                                   *f.speed_model, "speed model");
  }
  const std::string& design_model = f.design_model.value();
  if (design_model != "elastic" && design_model != "rigid") {
    throw design::DesignError(fmt::format(
        "{}: unknown design model; use elastic or rigid",
        parameters::source_of(f.origins, "design_model", "--design-model", design_model)));
  }
  r.rigid_design_model = design_model == "rigid";
  if (!f.poles) {
    return design::with_default_poles(r);  // every other field set: the rule designs with them
  }
  r.poles = located(f, "poles", [&] { return parse_pole_list(*f.poles); });
  return r;
}

parameters::DesignFields DesignOptions::flags() const {
  parameters::DesignFields f = given;
  f.plant_set = parse_plant_set(set);
  return f;
}

namespace {

// A limit flag: a bare number is per-unit, a unit suffix (of the flag's quantity) SI.
void add_limit_option(CLI::App& cmd, const char* flag, const char* help, plant_models::Quantity q,
                      std::optional<plant_models::PhysicalValue>& field, double default_value) {
  cmd.add_option_function<std::string>(
         flag,
         [&field, q](const std::string& text) { field = plant_models::parse_physical(text, q); },
         help)
      ->check(physical_check(q))
      ->default_str(fmt::format("{}", default_value));
}

}  // namespace

CLI::Validator physical_check(plant_models::Quantity q) {
  return {[q](const std::string& text) {
            std::string why;
            return plant_models::parse_physical(text, q, &why) ? std::string() : why;
          },
          "", ""};
}

CLI::Validator units_check() {
  return {[](const std::string& text) {
            return text == "pu" || text == "si"
                       ? std::string()
                       : "'" + text + "': the units are pu (per-unit, the default) or si";
          },
          "", ""};
}

parameters::DesignFields DesignOptions::with_defaults() const {
  return parameters::overlay(design_defaults(), flags());
}

void DesignOptions::add_to(CLI::App& cmd, const char* step_help) {
  const parameters::DesignFields d = design_defaults();
  parameters::DesignFields& g = given;
  add_plant_flags(cmd, g.plant, *d.plant, set);
  cmd.add_option("--structure", g.structure,
                 "speed, position, position-integrator, two-mass-complete, two-mass-partial, "
                 "two-mass-load, state-feedback, state-feedback-integrator (default: "
                 "position-integrator, two-mass-partial or state-feedback by plant)");
  cmd.add_option("--te", g.te, "sampling period T_E [s]")
      ->check(finite_number_check())
      ->default_str(fmt::format("{}", *d.te));
  cmd.add_option("--poles", g.poles,
                 "continuous-time poles [rad/s], comma-separated, a+bj implies a-bj "
                 "(default: the thesis' choice for the structure, scaled to the plant by the "
                 "quantization of its measurements; the result's pole_rule says how)");
  cmd.add_option("--kw", g.kw, "K_w: xR, zi, zi:P, pi, pi:P or a number")->default_str(*d.kw);
  cmd.add_option("--method", g.method,
                 fmt::format("{}", fmt::join(names_of<design::Method>(), ", ")))
      ->default_str(*d.method);
  cmd.add_option("--speed-model", g.speed_model,
                 "speed the design models: ideal or difference (default: difference for "
                 "sampled two-mass designs, else ideal)");
  cmd.add_option("--design-model", g.design_model,
                 "two-mass-load only: elastic, or rigid (design on T_m = T_M + T_L, 6.14.2)")
      ->default_str(*d.design_model);
  using plant_models::Quantity;
  add_limit_option(cmd, "--i-max",
                   "current limit: per-unit, or 2.5A, 800mA (default: the plant file's "
                   "amplifier current_limit, else 1)",
                   Quantity::Current, g.i_max, kDefaultCurrentLimit);
  add_limit_option(cmd, "--n-max", "speed limit: per-unit, or 3000rpm, 314rad/s", Quantity::Speed,
                   g.n_max, d.n_max->value);
  cmd.add_option("--speed-limit", g.speed_limit,
                 "none, fixed, segments:N, or braking-curve[:SHARE] (braking on the ideal "
                 "characteristic of 5.6.4 with SHARE of i_max, default 0.9) (default: "
                 "segments:6 for the thesis bench, else fixed)");
  add_limit_option(cmd, "--mr-max",
                   "largest resistant torque the speed segments must hold (5.6.8): per-unit, "
                   "or 1.5Nm, 800mNm",
                   Quantity::Torque, g.m_r_max, d.m_r_max->value);
  cmd.add_option("--step", step, step_help)->check(finite_number_check());
}

}  // namespace slimo::cli
