#include "cli/simulation_options.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "cli/numbers.hpp"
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

// --torque-step T0:M_R: the load torque becomes M_R at t = T0.
parameters::ScenarioStep torque_step(const std::string& flag) {
  const auto colon = flag.find(':');
  if (colon == std::string::npos) {
    throw std::runtime_error(fmt::format("--torque-step '{}': write T0:M_R", flag));
  }
  const double t0 = parse_number(flag.substr(0, colon), "--torque-step T0");
  const double m_r = parse_number(flag.substr(colon + 1), "--torque-step M_R");
  if (!(t0 >= 0.0)) {
    throw std::runtime_error(fmt::format("--torque-step '{}': T0 must be >= 0", flag));
  }
  return {t0, m_r};
}

// The torque steps in time order (a stable sort: steps at one time keep the flags' order).
std::vector<parameters::ScenarioStep> parse_torque_steps(const std::vector<std::string>& flags) {
  std::vector<parameters::ScenarioStep> steps;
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
  const double stiction = parse_number(flag.substr(0, comma), "--friction STATIC");
  const double coulomb = comma == std::string::npos
                             ? stiction
                             : parse_number(flag.substr(comma + 1), "--friction COULOMB");
  if (!(coulomb >= 0.0) || !(stiction >= coulomb)) {
    throw std::runtime_error(
        fmt::format("--friction {}: needs STATIC >= COULOMB >= 0 (per-unit torques)", flag));
  }
  return {std::nullopt, coulomb, stiction};
}

}  // namespace

parameters::Scenario run_defaults() {
  parameters::Scenario s;
  s.design = design_defaults();
  parameters::RunFields& r = s.run;
  r.friction = {0.0, 0.0, 0.0};
  r.motor_friction = {0.0, 0.0, 0.0};
  r.mode = "hybrid-real";
  r.delay = 0.0;
  const sil::DacSettings dac;
  r.dac_bits = dac.bits;
  r.dac_full_scale = dac.full_scale;
  r.in_position_band = sil::TraceRecording{}.in_position_band;
  r.json = false;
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
  return s;
}

parameters::Scenario SimulationOptions::fields() const {
  const parameters::Scenario file =
      scenario.empty() ? parameters::Scenario{} : parameters::read_scenario(scenario);
  return parameters::overlay(parameters::overlay(run_defaults(), file), flags());
}

void SimulationOptions::add_to(CLI::App& cmd) {
  const parameters::Scenario d = run_defaults();
  cmd.add_option("--scenario", scenario,
                 "a scenario TOML file (scenarios/); flags given here override it");
  design.add_to(cmd, "set point of the step (theta_c, or n_c for speed); default 25");
  cmd.add_option("--params", params, "run this parameter set (TOML) instead of designing");
  cmd.add_option("--gains", gains, "override gains: K_n=39.91,K_theta=17.5,...");
  cmd.add_option("--mode", given.mode,
                 "hybrid-real, hybrid-ideal, hybrid-pwm, continuous-real, continuous-ideal")
      ->default_str(*d.run.mode);
  cmd.add_option("--duration", given.duration, "simulated time [s] (default from the step)")
      ->check(finite_number_check());
  cmd.add_option("--speed", given.speed,
                 "fed-back speed: difference, observer, ideal (default: the one the design "
                 "models: ideal for the rigid drive, difference for the two-mass axis)");
  cmd.add_option("--torque", torque, "constant resistant torque m_r (per-unit)")
      ->check(finite_number_check());
  cmd.add_option("--torque-step", torque_steps,
                 "T0:M_R: the load torque becomes M_R at t = T0 (repeatable)");
  cmd.add_option("--friction", friction,
                 "STATIC[,COULOMB]: dry friction with stiction on the load (rigid: the motor)");
  cmd.add_option("--delay", given.delay, "computation delay sampling -> DAC [s]")
      ->check(finite_number_check())
      ->default_str(fmt::format("{}", *d.run.delay));
  cmd.add_option("--in-position-band", given.in_position_band,
                 "in position: the measured error |theta_c - theta_measured| (the encoder "
                 "reading) within this many counts from then to the end, 20 ms at least")
      ->check(CLI::PositiveNumber)
      ->check(finite_number_check())
      ->default_str(fmt::format("{}", *d.run.in_position_band));
  cmd.add_option("--trace", given.trace, "write the trace (CSV)");
  cmd.add_option("--plot", given.plot, "render the plot with gnuplot (FILE.png, FILE.svg)");
  cmd.add_flag("--json", json, "print the metrics as one JSON object");
}

void SimulationOptions::add_link_to(CLI::App& cmd) {
  cmd.add_option("--candump", candump,
                 "record the bus traffic as a candump log, stamped with the SIL's time");
  cmd.add_option("--node", node, "the controller's node id (1..63)")
      ->check(CLI::Range(1, 63))
      ->capture_default_str();
}

}  // namespace slimo::cli
