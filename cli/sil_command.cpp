#include "cli/sil_command.hpp"
#include "cli/command_errors.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "cli/design_options.hpp"
#include "design/design_error.hpp"
#include "parameters/firmware_parameters.hpp"
#include "parameters/parameter_file.hpp"
#include "parameters/scenario_file.hpp"
#include "sil/can_sil.hpp"
#include "sil/continuous_simulation.hpp"
#include "sil/hybrid_simulation.hpp"
#include "sil/metrics.hpp"
#include "sil/pil/pil_run.hpp"
#include "sil/sil_outputs.hpp"

namespace slimo::cli {

namespace {

struct SilOptions {
  std::string scenario;
  DesignOptions design;
  std::vector<sil::TimedValue> setpoints;      // from a scenario; else one --step at t = 0
  std::vector<sil::TimedValue> torque_steps;   // from a scenario or --torque-step
  std::vector<std::string> torque_step_flags;  // T0:M_R
  plant_models::Friction friction;             // the load (rigid: the motor)
  plant_models::Friction motor_friction;       // two-mass: the motor side
  std::string friction_flag;                   // STATIC[,COULOMB]
  sil::DacSettings dac;
  std::string params;
  std::string gains;  // K=V,...
  std::string mode = "hybrid-real";
  std::optional<double> duration;
  std::optional<std::string> speed;  // default: the speed the design models, or the file's
  double torque = 0.0;
  double delay = 0.0;
  std::string trace;
  std::string plot;
  bool json = false;
  std::string bus = "inproc";        // the CAN transport between the plant and the controller
  std::string candump;               // record the bus traffic (candump log)
  int node = 1;                      // the controller's node id
  double pace = 0.0;                 // > 0: at most this many times real time
  bool download_parameters = false;  // write the set to the controller first (a bare board)
  std::string command = "sil";       // sil; plant: the controller is another process; pil
  bool external_controller = false;  // plant
  std::string image;                 // pil: the firmware image (default: next to slimo)
  std::string qemu = "qemu-system-arm";
  int icount_shift = 6;  // pil: QEMU -icount shift: 64 ns per instruction, 0.625 per 40 ns tick
};

sil::SimulationMode parse_mode(const std::string& m) {
  if (const auto mode = parse_name<sil::SimulationMode>(m)) {
    return *mode;
  }
  throw std::runtime_error(
      fmt::format("unknown --mode '{}' ({})", m, fmt::join(names_of<sil::SimulationMode>(), ", ")));
}

firmware::SpeedSource parse_speed(const std::string& s) {
  if (s == "difference") {
    return firmware::SpeedSource::Difference;
  }
  if (s == "observer") {
    return firmware::SpeedSource::Observer;
  }
  if (s == "ideal") {
    return firmware::SpeedSource::Sensor;  // the true speed, sampled
  }
  throw std::runtime_error(fmt::format("unknown --speed '{}' (difference, observer, ideal)", s));
}

// --gains K_n=39.91,K_theta=17.5: explicit values for gains of the structure.
void apply_gains(const std::string& list, design::Gains& gains) {
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw std::runtime_error(fmt::format("--gains '{}': write NAME=VALUE,...", item));
    }
    const std::string name = item.substr(0, eq);
    double* gain = gains.find(name);
    if (gain == nullptr) {
      throw std::runtime_error(fmt::format(
          "--gains: {} is not a gain of this structure (gains: {})", name, gains.names()));
    }
    *gain = parse_number(item.substr(eq + 1), "--gains " + name);
  }
}

parameters::ParameterFile parameter_set(const SilOptions& o) {
  if (!o.params.empty()) {
    return parameters::read_parameter_file(o.params);
  }
  const design::DesignRequest request = o.design.request();
  const design::Limits limits = o.design.limits(request);
  const design::DesignResult d = design::design_controller(request);
  const design::DesignAnalysis a = design::analyse(d, limits, std::nullopt);
  return parameters::from_design(d, a, limits);
}

double default_duration(const parameters::ParameterFile& p, double step) {
  if (design::info(p.structure).speed_control) {
    return 0.2;
  }
  // Travel at the speed limit plus time to settle.
  const double n = p.limits.speed_limit == design::SpeedLimitMode::None ? 1.0 : p.limits.n_max;
  return 0.5 + std::abs(step) * p.plant.T_theta / n;
}

std::vector<sil::TimedValue> setpoints_of(const SilOptions& o, double step) {
  return o.setpoints.empty() ? std::vector<sil::TimedValue>{{0.0, step}} : o.setpoints;
}

// --torque-step T0:M_R: the load torque becomes M_R at t = T0.
sil::TimedValue torque_step(const std::string& flag) {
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

// --friction STATIC[,COULOMB]: dry friction on the load; COULOMB defaults to STATIC.
plant_models::Friction friction_of(const SilOptions& o) {
  plant_models::Friction f = o.friction;
  if (o.friction_flag.empty()) {
    return f;
  }
  const auto comma = o.friction_flag.find(',');
  f.stiction = parse_number(o.friction_flag.substr(0, comma), "--friction STATIC");
  f.coulomb = comma == std::string::npos
                  ? f.stiction
                  : parse_number(o.friction_flag.substr(comma + 1), "--friction COULOMB");
  if (!(f.coulomb >= 0.0) || !(f.stiction >= f.coulomb)) {
    throw std::runtime_error(fmt::format(
        "--friction {}: needs STATIC >= COULOMB >= 0 (per-unit torques)", o.friction_flag));
  }
  return f;
}

std::vector<sil::TimedValue> torque_of(const SilOptions& o) {
  std::vector<sil::TimedValue> steps = o.torque_steps;
  for (const auto& flag : o.torque_step_flags) {
    steps.push_back(torque_step(flag));
  }
  std::stable_sort(steps.begin(), steps.end(),
                   [](const auto& a, const auto& b) { return a.t < b.t; });
  if (o.torque != 0.0) {
    steps.insert(steps.begin(), {0.0, o.torque});
  }
  return steps;
}

// The continuous regulator (chapter 1): designed with the continuous method, run by
// run_continuous with its continuous coefficients.
sil::SimulationResult run_continuous_mode(const SilOptions& o, sil::SimulationMode mode,
                                          double step, std::optional<double>& duration_out,
                                          parameters::ParameterFile& set_out) {
  DesignOptions d = o.design;
  if (d.method == "sampled") {
    d.method = "continuous";  // the continuous modes run the chapter-1 coefficients
  }
  const design::DesignRequest request = d.request();
  if (request.plant.kind != plant_models::PlantKind::Rigid) {
    throw std::runtime_error(fmt::format(
        "the continuous modes run the rigid drive's continuous regulator (5.4-5.5, 5.7.10); "
        "simulate the {} plant with --mode hybrid-real, hybrid-ideal or hybrid-pwm",
        name_of(request.plant.kind)));
  }
  const design::Limits limits = d.limits(request);
  design::DesignResult result = design::design_controller(request);
  const design::DesignAnalysis a = design::analyse(result, limits, std::nullopt);
  if (!o.gains.empty()) {
    apply_gains(o.gains, *result.continuous_gains);
  }
  set_out = parameters::from_design(result, a, limits);
  sil::ContinuousSetup setup = sil::continuous_setup(result, a.segments, a.k_mn, limits.i_max);
  setup.setpoints = setpoints_of(o, step);
  setup.resistant_torque = torque_of(o);
  setup.friction = friction_of(o);
  setup.loop.kind = sil::loop_kind(mode);
  setup.loop.delta_sh = request.plant.delta_sh;
  setup.loop.u_max = request.plant.u_max;
  setup.loop.u_min = request.plant.u_min();
  setup.duration = duration_out.value_or(default_duration(set_out, step));
  setup.progress = o.command;
  duration_out = setup.duration;
  return sil::run_continuous(setup);
}

// slimo pil: the run on the image in QEMU; `extra` gets the target's figures.
sil::SimulationResult run_on_target(const sil::HybridSetup& setup, const SilOptions& o,
                                    nlohmann::json& extra) {
  pil::PilRun run;
  run.qemu.image = o.image.empty()
                       ? pil::default_image(std::filesystem::canonical("/proc/self/exe"))
                       : std::filesystem::path(o.image);
  run.qemu.qemu = o.qemu;
  run.qemu.icount_shift = o.icount_shift;
  run.candump = o.candump;
  run.node_id = static_cast<std::uint8_t>(o.node);
  pil::PilResult r = pil::run_hybrid_on_target(setup, run);
  extra["image"] = run.qemu.image.string();
  extra["icount_shift"] = o.icount_shift;
  extra["steps"] = r.cost.steps;
  extra["step_ticks_mean"] = r.cost.mean_ticks();
  extra["step_ticks_max"] = r.cost.max_ticks;
  extra["timer_hz"] = r.board.timer_hz;
  extra["step_instructions_mean"] = r.instructions(r.cost.mean_ticks());
  extra["step_instructions_max"] = r.instructions(r.cost.max_ticks);
  // One timer tick is this many instructions: the counts' resolution.
  extra["step_instructions_resolution"] = r.instructions(1.0);
  extra["stack_used_bytes"] = r.board.stack_used_bytes;
  extra["stack_size_bytes"] = r.board.stack_size_bytes;
  return std::move(r.simulation);
}

sil::SimulationResult run_hybrid_mode(const SilOptions& o, sil::SimulationMode mode, double step,
                                      parameters::ParameterFile& set, nlohmann::json& extra) {
  set = parameter_set(o);
  if (!o.gains.empty()) {
    apply_gains(o.gains, set.gains);
  }
  if (o.speed) {
    set.measurement.speed_source = parse_speed(*o.speed);
  }
  sil::HybridSetup setup;
  setup.plant = set.plant;
  setup.parameters = parameters::to_valid_firmware(set, o.params.empty() ? "the design" : o.params);
  setup.setpoints = setpoints_of(o, step);
  setup.resistant_torque = torque_of(o);
  setup.friction = friction_of(o);
  setup.motor_friction = o.motor_friction;
  setup.dac = o.dac;
  setup.loop.kind = sil::loop_kind(mode);
  setup.loop.delta_sh = set.plant.delta_sh;
  setup.loop.u_max = set.plant.u_max;
  setup.loop.u_min = set.plant.u_min();
  setup.delay = o.delay;
  setup.duration = o.duration.value_or(default_duration(set, step));
  setup.progress = o.command;
  if (!(o.delay >= 0.0) || o.delay >= set.T_E) {
    throw std::runtime_error(fmt::format("--delay {} must be in [0, T_E)", o.delay));
  }
  if (o.command == "pil") {
    return run_on_target(setup, o, extra);
  }
  sil::BusRun bus;
  bus.bus = o.bus;
  bus.candump = o.candump;
  bus.node_id = static_cast<std::uint8_t>(o.node);
  bus.pace = o.pace;
  bus.download_parameters = o.download_parameters;
  bus.start_controller = !o.external_controller;
  if (!o.external_controller && o.bus.rfind("slcan:", 0) == 0) {
    throw std::runtime_error(
        "--bus slcan:… reaches a controller on a serial line (a board): run the plant side with "
        "slimo plant, or slimo pil for the image in QEMU");
  }
  if (o.external_controller && o.bus == "inproc") {
    throw std::runtime_error(
        "slimo plant talks to a controller in another process: give --bus udp:GROUP[:PORT]");
  }
  return sil::run_hybrid_on_bus(setup, bus);
}

int run(const SilOptions& o) {
  return report_errors(o.command, [&] {
    const sil::SimulationMode mode = parse_mode(o.mode);
    if (o.duration && !(*o.duration > 0.0)) {
      throw std::runtime_error("--duration must be > 0");
    }
    std::optional<double> duration = o.duration;
    parameters::ParameterFile set;
    const bool speed = o.design.structure == "speed";
    const double step = !o.setpoints.empty() ? o.setpoints.front().value
                                             : o.design.step.value_or(speed ? 0.02 : 25.0);
    if (!std::isfinite(step)) {
      throw std::runtime_error("--step must be a finite number");
    }
    if (o.command == "pil" && !sil::is_hybrid(mode)) {
      throw std::runtime_error(fmt::format(
          "--mode {}: a PIL run steps the firmware on the target, so it is a hybrid mode", o.mode));
    }
    nlohmann::json extra = nlohmann::json::object();
    const sil::SimulationResult result = sil::is_hybrid(mode)
                                             ? run_hybrid_mode(o, mode, step, set, extra)
                                             : run_continuous_mode(o, mode, step, duration, set);
    const sil::Metrics m = sil::compute_metrics(result);
    if (!o.trace.empty()) {
      sil::write_trace_csv(o.trace, result);
    }
    if (!o.plot.empty()) {
      sil::write_plot(
          o.plot, result,
          fmt::format("slimo {}: {} {}, step {}, {}", o.command, name_of(set.plant.kind),
                      design::info(set.structure).name, step, o.mode));
    }
    nlohmann::json j = sil::metrics_json(m);
    j["mode"] = o.mode;
    j["structure"] = design::info(set.structure).name;
    j["step"] = step;
    j["te"] = set.T_E;
    j.update(extra);
    if (o.json) {
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << sil::metrics_text(m, j, o.command);
    }
    return 0;
  });
}

std::string gains_list(const std::vector<std::pair<std::string, double>>& gains) {
  std::string out;
  for (const auto& [name, value] : gains) {
    out += fmt::format("{}{}={}", out.empty() ? "" : ",", name, value);
  }
  return out;
}

// The scenario's values, then every flag given on the command line over them.
SilOptions with_scenario(const SilOptions& cli, const CLI::App& cmd) {
  const parameters::Scenario sc = parameters::read_scenario(cli.scenario);
  SilOptions o;
  o.scenario = cli.scenario;
  DesignOptions& d = o.design;
  d.plant.plant = sc.plant.value_or(d.plant.plant);
  for (const auto& [name, value] : sc.plant_set) {
    d.plant.overrides.push_back(fmt::format("{}={}", name, value));
  }
  d.structure = sc.structure.value_or(d.structure);
  d.te = sc.te.value_or(d.te);
  d.poles = sc.poles.value_or(d.poles);
  d.kw = sc.kw.value_or(d.kw);
  d.method = sc.method.value_or(d.method);
  d.speed_model = sc.speed_model.value_or(d.speed_model);
  d.design_model = sc.design_model.value_or(d.design_model);
  d.i_max = sc.i_max.value_or(d.i_max);
  d.n_max = sc.n_max.value_or(d.n_max);
  d.m_r_max = sc.m_r_max.value_or(d.m_r_max);
  d.speed_limit = sc.speed_limit.value_or(d.speed_limit);
  o.gains = gains_list(sc.gains);
  o.mode = sc.mode.value_or(o.mode);
  o.duration = sc.duration ? sc.duration : o.duration;
  o.speed = sc.speed ? sc.speed : o.speed;
  o.delay = sc.delay.value_or(o.delay);
  o.dac.bits = sc.dac_bits.value_or(o.dac.bits);
  o.dac.full_scale = sc.dac_full_scale.value_or(o.dac.full_scale);
  for (const auto& p : sc.setpoints) {
    o.setpoints.push_back({p.t, p.value});
  }
  for (const auto& m : sc.torque) {
    o.torque_steps.push_back({m.t, m.value});
  }
  o.friction = sc.friction;
  o.motor_friction = sc.motor_friction;
  o.trace = sc.trace.value_or("");
  o.plot = sc.plot.value_or("");
  o.json = sc.json;
  const auto given = [&cmd](const char* flag) {
    return cmd.get_option_no_throw(flag) != nullptr && cmd.count(flag) > 0;  // pil has no --bus
  };
  const auto take = [&given](const char* flag, auto& target, const auto& value) {
    if (given(flag)) {
      target = value;
    }
  };
  take("--plant", d.plant.plant, cli.design.plant.plant);
  if (given("--set")) {
    d.plant.overrides.insert(d.plant.overrides.end(), cli.design.plant.overrides.begin(),
                             cli.design.plant.overrides.end());
  }
  take("--structure", d.structure, cli.design.structure);
  take("--te", d.te, cli.design.te);
  take("--poles", d.poles, cli.design.poles);
  take("--kw", d.kw, cli.design.kw);
  take("--method", d.method, cli.design.method);
  take("--speed-model", d.speed_model, cli.design.speed_model);
  take("--design-model", d.design_model, cli.design.design_model);
  take("--i-max", d.i_max, cli.design.i_max);
  take("--n-max", d.n_max, cli.design.n_max);
  take("--mr-max", d.m_r_max, cli.design.m_r_max);
  take("--speed-limit", d.speed_limit, cli.design.speed_limit);
  if (given("--step")) {
    o.setpoints = {{0.0, *cli.design.step}};
  }
  take("--params", o.params, cli.params);
  if (given("--gains")) {
    o.gains = o.gains.empty() ? cli.gains : o.gains + "," + cli.gains;
  }
  take("--mode", o.mode, cli.mode);
  take("--duration", o.duration, cli.duration);
  take("--speed", o.speed, cli.speed);
  take("--torque", o.torque, cli.torque);
  if (given("--torque-step")) {
    o.torque_steps.clear();
    o.torque_step_flags = cli.torque_step_flags;
  }
  take("--friction", o.friction_flag, cli.friction_flag);
  take("--delay", o.delay, cli.delay);
  take("--trace", o.trace, cli.trace);
  take("--plot", o.plot, cli.plot);
  take("--json", o.json, true);
  take("--bus", o.bus, cli.bus);
  take("--node", o.node, cli.node);
  take("--pace", o.pace, cli.pace);
  take("--download-parameters", o.download_parameters, true);
  o.command = cli.command;
  o.external_controller = cli.external_controller;
  take("--candump", o.candump, cli.candump);
  o.image = cli.image;
  o.qemu = cli.qemu;
  o.icount_shift = cli.icount_shift;
  return o;
}

}  // namespace

namespace {

enum class Controller { InProcessOrChild, External, Target };

void add_pil_options(CLI::App& cmd, SilOptions& o) {
  cmd.add_option("--image", o.image,
                 "the firmware image (default: build/cortex-m4f/bin/slimo-mps2-an386.elf "
                 "beside this slimo's build)");
  cmd.add_option("--qemu", o.qemu, "the QEMU system emulator to run it in")->capture_default_str();
  cmd.add_option("--icount-shift", o.icount_shift,
                 "QEMU -icount shift: each instruction takes 2^N ns of virtual time, so the "
                 "board timer's ticks count instructions")
      ->check(CLI::Range(0, 10))
      ->capture_default_str();
}

void add_bus_options(CLI::App& cmd, SilOptions& o) {
  cmd.add_option("--bus", o.bus,
                 "the CAN bus between the plant and the controller: inproc (in-process, "
                 "deterministic; sil only), udp:GROUP[:PORT] (python-can's udp_multicast), "
                 "socketcan:IFACE, or SLCAN over a serial stream: slcan:tcp:HOST:PORT (e.g. "
                 "QEMU's -serial tcp:..,server=on) or slcan:PATH[@BAUD] (a pty or adapter)")
      ->capture_default_str();
  cmd.add_option("--pace", o.pace,
                 "run at most this many times faster than real time, so that slow bus "
                 "listeners keep up (0: as fast as possible)")
      ->check(CLI::NonNegativeNumber);
  cmd.add_flag("--download-parameters", o.download_parameters,
               "write this run's parameter set to the controller before the run (unlock, "
               "words, CRC commit): a board that boots without one, such as the image in QEMU");
}

void add_simulation_command(CLI::App& app, int& exit_code, const char* name,
                            const char* description, Controller controller) {
  auto options = std::make_shared<SilOptions>();
  options->command = name;
  options->external_controller = controller == Controller::External;
  CLI::App* cmd = app.add_subcommand(name, description);
  cmd->add_option("--scenario", options->scenario,
                  "a scenario TOML file (scenarios/); flags given here override it");
  options->design.add_to(*cmd, "set point of the step (theta_c, or n_c for speed); default 25");
  cmd->add_option("--params", options->params,
                  "run this parameter set (TOML) instead of designing");
  cmd->add_option("--gains", options->gains, "override gains: K_n=39.91,K_theta=17.5,...");
  cmd->add_option("--mode", options->mode,
                  "hybrid-real, hybrid-ideal, hybrid-pwm, continuous-real, continuous-ideal")
      ->capture_default_str();
  cmd->add_option("--duration", options->duration, "simulated time [s] (default from the step)");
  cmd->add_option("--speed", options->speed,
                  "fed-back speed: difference, observer, ideal (default: the one the design "
                  "models: ideal for the rigid drive, difference for the two-mass axis)");
  cmd->add_option("--torque", options->torque, "constant resistant torque m_r (per-unit)");
  cmd->add_option("--torque-step", options->torque_step_flags,
                  "T0:M_R: the load torque becomes M_R at t = T0 (repeatable)");
  cmd->add_option("--friction", options->friction_flag,
                  "STATIC[,COULOMB]: dry friction with stiction on the load (rigid: the motor)");
  cmd->add_option("--delay", options->delay, "computation delay sampling -> DAC [s]")
      ->capture_default_str();
  cmd->add_option("--trace", options->trace, "write the trace (CSV)");
  cmd->add_option("--plot", options->plot, "render the plot with gnuplot (FILE.png, FILE.svg)");
  cmd->add_flag("--json", options->json, "print the metrics as one JSON object");
  if (controller == Controller::Target) {
    add_pil_options(*cmd, *options);
  } else {
    add_bus_options(*cmd, *options);
  }
  cmd->add_option("--candump", options->candump,
                  "record the bus traffic as a candump log, stamped with the SIL's time");
  cmd->add_option("--node", options->node, "the controller's node id (1..63)")
      ->check(CLI::Range(1, 63))
      ->capture_default_str();
  cmd->callback([options, cmd, &exit_code] {
    if (options->scenario.empty()) {
      exit_code = run(*options);
      return;
    }
    exit_code = report_errors(options->command, [&] { return run(with_scenario(*options, *cmd)); });
  });
}

}  // namespace

void add_sil_command(CLI::App& app, int& exit_code) {
  add_simulation_command(app, exit_code, "sil",
                         "run the firmware against the plant and the emulated analog current "
                         "loop; with no flags, the bench of thesis fig. 5.34",
                         Controller::InProcessOrChild);
  add_simulation_command(app, exit_code, "plant",
                         "run the plant and the analog current loop as a CAN node, in lockstep "
                         "with a `slimo controller` on the same bus",
                         Controller::External);
  add_simulation_command(app, exit_code, "pil",
                         "processor in the loop: the same run as `slimo sil` with the firmware "
                         "image on an emulated Cortex-M4F (QEMU mps2-an386) over SLCAN; --json "
                         "adds the instructions per control step",
                         Controller::Target);
}

}  // namespace slimo::cli
