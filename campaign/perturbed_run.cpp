#include "campaign/perturbed_run.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "parameters/current_loop_choice.hpp"
#include "parameters/firmware_parameters.hpp"
#include "sil/output_units.hpp"
#include "sil/run_bounds.hpp"
#include "sil/sil_outputs.hpp"
#include "sil/time_optimal_run.hpp"

namespace slimo::campaign {

namespace {

constexpr std::array kRunParameters{
    RunParameter{"step", "the set point of the step (theta_c, or n_c for speed)"},
    RunParameter{"torque", "the constant load torque m_r from t = 0 (as --torque)"},
    RunParameter{"friction",
                 "the load's (rigid: the motor's) stiction and Coulomb friction, "
                 "one value (as --friction M)"},
    RunParameter{"stiction", "the load's (rigid: the motor's) stiction m_s (as --friction)"},
    RunParameter{"coulomb", "the load's (rigid: the motor's) Coulomb friction m_c"},
    RunParameter{"viscous", "the load's (rigid: the motor's) viscous friction k_v"},
    RunParameter{"motor_stiction", "the two-mass axis' motor-side stiction"},
    RunParameter{"motor_coulomb", "the two-mass axis' motor-side Coulomb friction"},
    RunParameter{"delay", "the computation delay sampling -> DAC [s] (as --delay)"},
    RunParameter{"dac_bits", "the DAC's bits (a whole number, as --dac-bits)"},
    RunParameter{"dac_full_scale", "w_1 at the DAC's largest code (as --dac-full-scale)"},
    RunParameter{"encoder_phase", "where within a count both encoders read the start, [0, 1)"},
    RunParameter{"current_rate",
                 "the digital loop's sampling rate [Hz] (--current-loop digital:FS)"},
    RunParameter{"current_phase",
                 "where within its period the digital loop samples at t = 0, [0, 1)"},
    RunParameter{"adc_bits", "the digital loop's ADC bits (a whole number, as --adc-bits)"},
    RunParameter{"adc_full_scale", "the current at the ADC's largest code (as --adc-full-scale)"},
    RunParameter{"adc_delay", "the digital loop's sample to bridge delay [s] (as --adc-delay)"},
};

bool is_run_parameter(std::string_view name) {
  return std::ranges::any_of(kRunParameters, [&](const auto& p) { return p.name == name; });
}

bool is_plant_parameter(const plant_models::PlantParameters& plant, std::string_view name) {
  return std::ranges::any_of(plant_models::parameters_of(plant.kind),
                             [&](const auto* d) { return d->name == name; });
}

// The constant load torque from t = 0: replaces what the run had at t = 0.
void set_constant_torque(std::vector<sil::TimedValue>& torque, double value) {
  std::erase_if(torque, [](const sil::TimedValue& t) { return t.t <= 0.0; });
  torque.insert(torque.begin(), {0.0, value});
}

// A friction torque: finite and >= 0.
std::optional<std::string> friction_error(std::string_view name, double value) {
  if (!(value >= 0.0) || !std::isfinite(value) || value > sil::kMaxTorque) {
    return fmt::format("{} = {:.9g}: a friction is from 0 to {:g} (per-unit)", name, value,
                       sil::kMaxTorque);
  }
  return std::nullopt;
}

// A converter's bits: a whole number (their range is the converter's check, in setup_error).
std::optional<std::string> set_bits(std::string_view name, double v, std::string_view converter,
                                    int& bits) {
  if (v != std::floor(v) || !(std::abs(v) <= 64.0)) {
    return fmt::format("{} = {:.9g}: the {}'s bits are a whole number", name, v, converter);
  }
  bits = static_cast<int>(v);
  return std::nullopt;
}

// A digital loop's value, checked whole with the others by setup_error.
std::optional<std::string> set_digital_loop_parameter(sil::CurrentLoopSettings& loop,
                                                      std::string_view name, double v) {
  if (loop.kind != sil::CurrentLoopKind::Digital) {
    return fmt::format(
        "{} = {:.9g}: the campaign runs an analog loop; give --current-loop "
        "digital:FS to vary the digital loop's {}",
        name, v, name);
  }
  sil::DigitalCurrentLoop& d = loop.digital;
  if (name == "current_rate") {
    if (!(v >= parameters::kMinCurrentSampleRate && v <= parameters::kMaxCurrentSampleRate)) {
      return fmt::format("current_rate = {:.9g} Hz: the rate is {:g} to {:g} Hz", v,
                         parameters::kMinCurrentSampleRate, parameters::kMaxCurrentSampleRate);
    }
    d.sample_rate = v;
  } else if (name == "current_phase") {
    if (!(v >= 0.0 && v < 1.0)) {
      return fmt::format("current_phase = {:.9g}: a phase is in [0, 1) periods", v);
    }
    d.sample_phase = v;
  } else if (name == "adc_bits") {
    return set_bits(name, v, "ADC", d.adc_bits);
  } else if (name == "adc_full_scale") {
    d.adc_full_scale = v;
  } else {
    d.adc_delay = v;
  }
  return std::nullopt;
}

// Sets a run parameter; the error sentence for a value it cannot take.
std::optional<std::string> set_run_parameter(const CampaignBase& base, sil::HybridSetup& s,
                                             std::string_view name, double v) {
  if (name == "step") {
    if (!(std::abs(v) <= sil::kMaxSetpoint)) {
      return fmt::format("step = {:.9g}: |step| must be <= {:g}", v, sil::kMaxSetpoint);
    }
    s.setpoints.front().value = v;
    if (base.duration_for_step) {
      s.duration = base.duration_for_step(v);
    }
  } else if (name == "torque") {
    if (!(std::abs(v) <= sil::kMaxTorque)) {
      return fmt::format("torque = {:.9g}: |m_r| must be <= {:g}", v, sil::kMaxTorque);
    }
    set_constant_torque(s.resistant_torque, v);
  } else if (name == "friction") {
    if (auto e = friction_error(name, v)) {
      return e;
    }
    s.friction.stiction = s.friction.coulomb = v;
  } else if (name == "stiction" || name == "coulomb" || name == "viscous" ||
             name == "motor_stiction" || name == "motor_coulomb") {
    if (auto e = friction_error(name, v)) {
      return e;
    }
    plant_models::Friction& f = name.starts_with("motor_") ? s.motor_friction : s.friction;
    (name.ends_with("stiction")  ? f.stiction
     : name.ends_with("coulomb") ? f.coulomb
                                 : f.viscous) = v;
  } else if (name == "delay") {
    if (!(v >= 0.0 && v < s.parameters.T_E)) {
      return fmt::format("delay = {:.9g} s: the delay is in [0, T_E = {:g} s)", v,
                         static_cast<double>(s.parameters.T_E));
    }
    s.delay = v;
  } else if (name == "dac_bits") {
    return set_bits(name, v, "DAC", s.dac.bits);
  } else if (name == "dac_full_scale") {
    s.dac.full_scale = v;
  } else if (name.starts_with("current_") || name.starts_with("adc_")) {
    return set_digital_loop_parameter(s.loop, name, v);
  } else if (name == "encoder_phase") {
    if (!(v >= 0.0 && v < 1.0)) {
      return fmt::format("encoder_phase = {:.9g}: a phase is in [0, 1) counts", v);
    }
    s.motor_encoder_phase = s.load_encoder_phase = v;
  }
  return std::nullopt;
}

// What every run checks once its values are set: the plant's ranges, the dry friction's
// order, the DAC's bits and the current limit within its full scale.
std::optional<std::string> setup_error(const sil::HybridSetup& s) {
  if (auto e = plant_models::validate(s.plant)) {
    return e;
  }
  for (const auto* f : {&s.friction, &s.motor_friction}) {
    if (f->stiction < f->coulomb) {
      return fmt::format("a stiction of {:.9g} below its Coulomb friction {:.9g}: m_s >= m_c",
                         f->stiction, f->coulomb);
    }
  }
  if (auto e = parameters::dac_settings_error(s.dac.bits, s.dac.full_scale, "dac_bits",
                                              "dac_full_scale")) {
    return e;
  }
  if (s.loop.kind == sil::CurrentLoopKind::Digital) {
    const parameters::AdcSettings adc = sil::adc_settings(s.loop, s.parameters);
    if (auto e = parameters::adc_settings_error(
            adc, {fmt::format("adc_bits = {}", adc.bits),
                  fmt::format("adc_full_scale = {:.9g}", adc.full_scale),
                  fmt::format("adc_delay = {:.9g} s", adc.delay)})) {
      return e;
    }
  }
  try {
    parameters::check_current_limit_fits_dac(s.parameters, s.dac.full_scale, "the campaign");
  } catch (const std::exception& e) {
    return std::string(e.what());
  }
  return std::nullopt;
}

// The run's setup, or the reason it cannot run.
std::optional<std::string> perturb(const CampaignBase& base, sil::HybridSetup& s,
                                   const std::vector<std::string>& names,
                                   const std::vector<double>& values) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::optional<std::string> e = is_run_parameter(names[i])
                                       ? set_run_parameter(base, s, names[i], values[i])
                                       : plant_models::set_parameter(s.plant, names[i], values[i]);
    if (e) {
      return e;
    }
  }
  // The analog loop is the simulated plant's (as slimo sil builds it).
  s.loop.delta_sh = s.plant.delta_sh;
  s.loop.u_max = s.plant.u_max;
  s.loop.u_min = s.plant.u_min();
  return setup_error(s);
}

// The overshoot in encoder counts of the controlled side: what a machine's tolerance reads.
nlohmann::json overshoot_counts(const sil::SimulationResult& r, const sil::HybridSetup& s) {
  if (!r.metrics.overshoot_pct) {
    return nullptr;
  }
  return *r.metrics.overshoot_pct / 100.0 * std::abs(s.setpoints.front().value) * s.plant.N_cap;
}

}  // namespace

std::span<const RunParameter> run_parameters() {
  return kRunParameters;
}

void check_names(const CampaignBase& base, const std::vector<std::string>& names) {
  for (const auto& name : names) {
    if (is_run_parameter(name) || is_plant_parameter(base.setup.plant, name)) {
      if (name.starts_with("motor_") && base.setup.plant.kind != plant_models::PlantKind::TwoMass) {
        throw std::runtime_error(fmt::format(
            "{}: the rigid drive has one body; its friction is stiction, coulomb, viscous", name));
      }
      continue;
    }
    std::string plant, run;
    for (const auto* d : plant_models::parameters_of(base.setup.plant.kind)) {
      plant += fmt::format("{}{}", plant.empty() ? "" : ", ", d->name);
    }
    for (const auto& p : kRunParameters) {
      run += fmt::format("{}{}", run.empty() ? "" : ", ", p.name);
    }
    throw std::runtime_error(fmt::format(
        "{} is not a parameter a campaign varies: the {} plant's are {}; the run's are {}", name,
        name_of(base.setup.plant.kind), plant, run));
  }
}

RunOutcome run_one(const CampaignBase& base, const std::vector<std::string>& names,
                   const std::vector<double>& values) {
  sil::HybridSetup setup = base.setup;
  if (auto e = perturb(base, setup, names, values)) {
    return {"invalid", *e, nullptr};
  }
  sil::SimulationResult r;
  try {
    r = sil::run_hybrid(setup);
  } catch (const std::exception& e) {  // the firmware refused the set, say
    return {"invalid", e.what(), nullptr};
  }
  nlohmann::json j = sil::result_json(r);
  j["overshoot_counts"] = overshoot_counts(r, setup);
  std::optional<design::BoundRequest> bound;
  if (!base.speed_control) {
    bound = sil::first_step_bound(setup.plant, base.limits, setup.setpoints, setup.resistant_torque,
                                  setup.friction, setup.motor_friction);
  }
  j.update(sil::time_optimal_json(bound, r.metrics));
  sil::convert_result(j, sil::output_units(base.units, setup.plant, base.k_i, base.speed_control));
  RunOutcome out{j["outcome"].get<std::string>(), r.abort_reason, std::move(j)};
  return out;
}

}  // namespace slimo::campaign
