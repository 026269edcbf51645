#include "cli/simulation_options.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "cli/numbers.hpp"
#include "sil/run_bounds.hpp"
#include "sil/simulation_types.hpp"

namespace slimo::cli {

namespace {

// --gains K_n=39.91,K_theta=17.5: explicit values for gains of the structure.
std::vector<std::pair<std::string, double>> gain_list(const std::string& list) {
  std::vector<std::pair<std::string, double>> gains;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    gains.push_back(parse_assignment(item, "--gains", "NAME=VALUE,..."));
  }
  return gains;
}

// A torque: per-unit, or in N m with its unit ("0.5Nm", "500mNm").
plant_models::PhysicalValue parse_torque(const std::string& text, std::string_view what) {
  std::string why;
  if (const auto v = plant_models::parse_physical(text, plant_models::Quantity::Torque, &why)) {
    return *v;
  }
  throw std::runtime_error(fmt::format("{} '{}': {}", what, text, why));
}

// --torque-step T0:M_R: the load torque becomes M_R at t = T0.
parameters::ScenarioStep torque_step(const std::string& flag) {
  const auto colon = flag.find(':');
  if (colon == std::string::npos) {
    throw std::runtime_error(fmt::format("--torque-step '{}': write T0:M_R", flag));
  }
  const double t0 = parse_number(flag.substr(0, colon), "--torque-step T0");
  const plant_models::PhysicalValue m_r = parse_torque(flag.substr(colon + 1), "--torque-step M_R");
  if (!(t0 >= 0.0)) {
    throw std::runtime_error(fmt::format("--torque-step '{}': T0 must be >= 0", flag));
  }
  return {t0, m_r.value, m_r.si};
}

// The torque steps in time order (a stable sort: steps at one time keep the flags' order).
std::vector<parameters::ScenarioStep> parse_torque_steps(const std::vector<std::string>& flags) {
  std::vector<parameters::ScenarioStep> steps;
  steps.reserve(flags.size());
  for (const auto& flag : flags) {
    steps.push_back(torque_step(flag));
  }
  std::stable_sort(steps.begin(), steps.end(),
                   [](const auto& a, const auto& b) { return a.t < b.t; });
  return steps;
}

// --friction STATIC[,COULOMB]: dry friction on the load; COULOMB defaults to STATIC.
parameters::FrictionFields parse_friction(const std::string& flag) {
  if (flag.empty()) {
    return {};
  }
  const auto comma = flag.find(',');
  const auto stiction = parse_torque(flag.substr(0, comma), "--friction STATIC");
  const auto coulomb = comma == std::string::npos
                           ? stiction
                           : parse_torque(flag.substr(comma + 1), "--friction COULOMB");
  // In one unit the order is checked here; a per-unit and an SI value, once on the plant.
  if (!(coulomb.value >= 0.0) || !(stiction.value >= 0.0) ||
      (coulomb.si == stiction.si && !(stiction.value >= coulomb.value))) {
    throw std::runtime_error(fmt::format(
        "--friction {}: needs STATIC >= COULOMB >= 0 (per-unit torques, or in N m)", flag));
  }
  return {std::nullopt, coulomb, stiction};
}

// A design field, the flag that sets it and the scenario key that sets it.
struct DesignFieldName {
  const char* flag;
  const char* key;
  bool (*given)(const parameters::DesignFields&);
};

using F = parameters::DesignFields;
constexpr std::array kDesignFieldNames{
    DesignFieldName{"--plant", "[plant] preset", [](const F& f) { return f.plant.has_value(); }},
    DesignFieldName{"--structure", "[design] structure",
                    [](const F& f) { return f.structure.has_value(); }},
    DesignFieldName{"--te", "[design] te", [](const F& f) { return f.te.has_value(); }},
    DesignFieldName{"--poles", "[design] poles", [](const F& f) { return f.poles.has_value(); }},
    DesignFieldName{"--kw", "[design] kw", [](const F& f) { return f.kw.has_value(); }},
    DesignFieldName{"--method", "[design] method", [](const F& f) { return f.method.has_value(); }},
    DesignFieldName{"--speed-model", "[design] speed_model",
                    [](const F& f) { return f.speed_model.has_value(); }},
    DesignFieldName{"--design-model", "[design] design_model",
                    [](const F& f) { return f.design_model.has_value(); }},
    DesignFieldName{"--i-max", "[limits] i_max", [](const F& f) { return f.i_max.has_value(); }},
    DesignFieldName{"--n-max", "[limits] n_max", [](const F& f) { return f.n_max.has_value(); }},
    DesignFieldName{"--mr-max", "[limits] m_r_max",
                    [](const F& f) { return f.m_r_max.has_value(); }},
    DesignFieldName{"--speed-limit", "[limits] speed_limit",
                    [](const F& f) { return f.speed_limit.has_value(); }},
};

// --params FILE runs that set as it is: a field that would change the plant it was designed
// for or its design cannot apply, so it is refused by name rather than ignored. `where`
// names the field as the user wrote it: the flag, or the scenario file and key.
void refuse_design_fields(const parameters::DesignFields& given,
                          const std::function<std::string(const DesignFieldName&)>& where) {
  for (const auto& name : kDesignFieldNames) {
    if (name.given(given)) {
      throw std::runtime_error(fmt::format(
          "{} would change the design, but --params runs its parameter set as it is: drop it, "
          "or design anew (slimo design ... --params-out FILE) and run that file (--set "
          "NAME=VALUE, [plant] set, --gains and --speed do apply: --set to the simulated plant "
          "only)",
          where(name)));
    }
  }
}

// What to do about a value beyond a bound of the run.
constexpr std::string_view kSplit = "split a longer study into several runs";

void check_steps(const std::vector<parameters::ScenarioStep>& steps, const parameters::Origins& o,
                 std::string_view key, std::string_view flag, double max_value) {
  if (steps.size() > sil::kMaxScheduledSteps) {
    throw std::runtime_error(fmt::format("{} {} steps: at most {} in one run; {}", flag,
                                         steps.size(), sil::kMaxScheduledSteps, kSplit));
  }
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const auto& s = steps[i];
    // A file's [[setpoint]] t, value; --step gives one set point at t = 0; --torque-step T0:M_R.
    const auto origin = parameters::origin_of(o, fmt::format("{}.{}", key, i));
    const std::string where = origin ? fmt::format("{} t = {}, value = {}", *origin, s.t, s.value)
                              : key == "setpoint" ? fmt::format("{} {}", flag, s.value)
                                                  : fmt::format("{} {}:{}", flag, s.t, s.value);
    if (s.t > sil::kMaxDurationS) {
      throw std::runtime_error(fmt::format("{}: the time {} s is beyond the longest run ({} s); {}",
                                           where, s.t, sil::kMaxDurationS, kSplit));
    }
    if (!s.si && std::abs(s.value) > max_value) {  // an SI torque: once on the plant
      throw std::runtime_error(
          fmt::format("{}: |value| must be <= {:g} (per-unit); give a value in the drive's range",
                      where, max_value));
    }
  }
}

}  // namespace

void check_run_bounds(const parameters::RunFields& f, const plant_models::PhysicalValue& torque) {
  if (f.duration && !(*f.duration > 0.0 && *f.duration <= sil::kMaxDurationS)) {
    throw std::runtime_error(fmt::format(
        "{}: the duration must be > 0 and <= {} s (the longest run); {}",
        parameters::source_of(f.origins, "duration", "--duration", fmt::format("{}", *f.duration)),
        sil::kMaxDurationS, kSplit));
  }
  check_steps(f.setpoints, f.origins, "setpoint", "--step", sil::kMaxSetpoint);
  check_steps(f.torque, f.origins, "torque", "--torque-step", sil::kMaxTorque);
  if (!torque.si) {  // an SI torque: once on the plant
    check_torque(torque.value, fmt::format("--torque {}", torque.value));
  }
}

void check_torque(double per_unit, const std::string& where) {
  if (!(std::abs(per_unit) <= sil::kMaxTorque)) {
    throw std::runtime_error(
        fmt::format("{}: |m_r| must be <= {:g} (per-unit); give a torque in the drive's range",
                    where, sil::kMaxTorque));
  }
}

double run_duration(const parameters::RunFields& f, double fallback, double T_E) {
  const double duration = f.duration.value_or(fallback);
  const std::string where =
      f.duration
          ? parameters::source_of(f.origins, "duration", "--duration", fmt::format("{}", duration))
          : fmt::format("the default duration for this step, {:.6g} s,", duration);
  if (duration > sil::kMaxDurationS) {
    throw std::runtime_error(fmt::format("{} is beyond the longest run ({} s); give --duration",
                                         where, sil::kMaxDurationS));
  }
  if (duration / T_E > sil::kMaxControlSteps) {
    throw std::runtime_error(fmt::format(
        "{}: {:.3g} samplings of T_E = {} s, more than {} in one run; shorten the run or "
        "lengthen --te",
        where, duration / T_E, T_E, sil::kMaxControlSteps));
  }
  return duration;
}

parameters::Scenario run_defaults() {
  parameters::Scenario s;
  s.design = design_defaults();
  parameters::RunFields& r = s.run;
  // friction: the plant file's, else none (cli/sil_command.cpp)
  r.mode = "hybrid-real";
  r.delay = 0.0;
  const sil::DacSettings dac;
  r.dac_bits = dac.bits;
  r.dac_full_scale = dac.full_scale;
  r.current_loop = "analog";
  const sil::DigitalCurrentLoop adc;
  r.adc_bits = adc.adc_bits;
  r.adc_full_scale = adc.adc_full_scale;
  r.adc_delay = adc.adc_delay;
  r.in_position_band = sil::TraceRecording{}.in_position_band;
  r.json = false;
  r.units = "pu";
  return s;  // speed, duration and set points: chosen by the design; no trace, no plot
}

parameters::Scenario SimulationOptions::flags() const {
  parameters::Scenario s;
  s.design = design.flags();
  s.run = given;
  s.run.gains = gain_list(gains);
  s.run.torque = parse_torque_steps(torque_steps);
  s.run.friction = parse_friction(friction);
  if (design.step) {
    s.run.setpoints = {{0.0, *design.step}};
  }
  if (json) {
    s.run.json = true;
  }
  if (trace_events) {
    s.run.trace_events = true;
  }
  return s;
}

parameters::Scenario SimulationOptions::fields() const {
  const parameters::Scenario file =
      scenario.empty() ? parameters::Scenario{} : parameters::read_scenario(scenario);
  const parameters::Scenario given_flags = flags();
  if (!params.empty()) {
    refuse_design_fields(given_flags.design, [](const auto& n) { return std::string(n.flag); });
    refuse_design_fields(file.design,
                         [this](const auto& n) { return fmt::format("{}: {}", scenario, n.key); });
  }
  return parameters::overlay(parameters::overlay(run_defaults(), file), given_flags);
}

void SimulationOptions::add_to(CLI::App& cmd, bool run_outputs) {
  const parameters::Scenario d = run_defaults();
  cmd.add_option("--scenario", scenario,
                 "a scenario TOML file (scenarios/); flags given here override it");
  design.add_to(cmd, "set point of the step (theta_c, or n_c for speed); default 25");
  cmd.add_option("--params", params,
                 "run this parameter set (TOML) instead of designing; --set and a scenario's "
                 "[plant] set then change the simulated plant only (a mismatch study), and the "
                 "flags and scenario keys that would change the design are refused");
  cmd.add_option("--gains", gains, "override gains: K_n=39.91,K_theta=17.5,...");
  cmd.add_option("--mode", given.mode,
                 "hybrid-real, hybrid-ideal, hybrid-pwm, continuous-real, continuous-ideal")
      ->default_str(*d.run.mode);
  cmd.add_option(
         "--duration", given.duration,
         fmt::format("simulated time [s], at most {} (default from the step)", sil::kMaxDurationS))
      ->check(finite_number_check());
  cmd.add_option("--speed", given.speed,
                 "fed-back speed: difference, observer, ideal (the true speed, sampled); "
                 "default: the parameter set's: observer for a design on the instantaneous "
                 "speed (the rigid drive), difference for one that models it (the two-mass "
                 "axis)");
  cmd.add_option_function<std::string>(
         "--torque", [this](const std::string& text) { torque = parse_torque(text, "--torque"); },
         "constant resistant torque m_r: per-unit, or in N m (0.5Nm, 500mNm)")
      ->check(physical_check(plant_models::Quantity::Torque));
  cmd.add_option("--torque-step", torque_steps,
                 "T0:M_R: the load torque becomes M_R (per-unit, or 0.5Nm) at t = T0 "
                 "(repeatable)");
  cmd.add_option("--friction", friction,
                 "STATIC[,COULOMB]: dry friction with stiction on the load (rigid: the motor), "
                 "per-unit torques or in N m (1.5Nm,1Nm); default: the plant file's");
  cmd.add_option("--delay", given.delay, "computation delay sampling -> DAC [s]")
      ->check(finite_number_check())
      ->default_str(fmt::format("{}", *d.run.delay));
  cmd.add_option("--current-loop", given.current_loop,
                 "analog (the mode's emulated analog loop) or digital:FS: the fully digital "
                 "sliding mode of a board without the analog loop, the current sampled at FS "
                 "Hz by the ADC below and the bridge switched by the sampled law (hybrid-real); "
                 "or digital-pwm:FS: the same law selecting the +-96 % duty of a fixed-frequency "
                 "PWM whose updates come at FS Hz (the carrier at FS/2)")
      ->default_str(*d.run.current_loop);
  cmd.add_option("--adc-bits", given.adc_bits, "digital loop: the current ADC's bits")
      ->default_str(fmt::format("{}", *d.run.adc_bits));
  cmd.add_option("--adc-full-scale", given.adc_full_scale,
                 "digital loop: the current at the ADC's largest code (per-unit)")
      ->check(finite_number_check())
      ->default_str(fmt::format("{}", *d.run.adc_full_scale));
  cmd.add_option("--adc-delay", given.adc_delay,
                 "digital loop: the sample to the bridge's new state (conversion and "
                 "interrupt) [s]")
      ->check(finite_number_check())
      ->default_str(fmt::format("{}", *d.run.adc_delay));
  cmd.add_option("--in-position-band", given.in_position_band,
                 "in position: the measured error |theta_c - theta_measured| (the encoder "
                 "reading) within this many counts from then to the end, 20 ms at least")
      ->check(positive_number_check(parameters::kMaxInPositionBand,
                                    "the band is in encoder counts, such as 1", "the band",
                                    "counts, such as 1"))
      ->default_str(fmt::format("{}", *d.run.in_position_band));
  if (run_outputs) {
    add_outputs_to(cmd);
  }
  cmd.add_flag("--json", json, "print the metrics as one JSON object");
  cmd.add_flag("--require-settled", require_settled,
               "exit 4 (not_settled) when the run did not settle, for a check that needs the "
               "axis in position (else not_settled exits 0: a run may be short on purpose)");
  cmd.add_option("--units", given.units,
                 "pu (per-unit, the thesis' and the default) or si: the result and the trace "
                 "in SI on the plant's bases, each key and column named with its unit "
                 "(theta_rad, i_A; docs/units.md)")
      ->check(units_check());
}

void SimulationOptions::add_outputs_to(CLI::App& cmd) {
  cmd.add_option("--trace", given.trace, "write the trace (CSV): a row at every event");
  cmd.add_option("--plot", given.plot, "render the plot with gnuplot (FILE.png, FILE.svg)");
  cmd.add_option("--trace-rate", given.trace_rate,
                 "the trace's and the plot's rows at this rate instead, HZ rows per simulated "
                 "second (the exact state at t = k/HZ); a small file to plot")
      ->check(positive_number_check(parameters::kMaxTraceRate,
                                    "give rows per second of simulated time, such as 1000",
                                    "the rate", "Hz, such as 1000"));
  cmd.add_flag("--trace-events", trace_events,
               "with --trace-rate: every event's row too (each switching of the bridge)");
}

void SimulationOptions::add_link_to(CLI::App& cmd) {
  cmd.add_option("--candump", candump,
                 "record the bus traffic as a candump log, stamped with the SIL's time");
  cmd.add_option("--node", node, "the controller's node id (1..63)")
      ->check(CLI::Range(1, 63))
      ->capture_default_str();
}

}  // namespace slimo::cli
