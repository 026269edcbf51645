#include "cli/sil_command.hpp"
#include "cli/command_errors.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "can/can_bus.hpp"
#include "cli/numbers.hpp"
#include "cli/plant_options.hpp"
#include "cli/simulation_options.hpp"
#include "design/design_analysis.hpp"
#include "design/design_error.hpp"
#include "design/time_optimal_bound.hpp"
#include "io/output_paths.hpp"
#include "parameters/current_loop_choice.hpp"
#include "parameters/firmware_parameters.hpp"
#include "parameters/parameter_file.hpp"
#include "parameters/scenario_file.hpp"
#include "sil/can_sil.hpp"
#include "sil/continuous_simulation.hpp"
#include "sil/hybrid_simulation.hpp"
#include "sil/metrics.hpp"
#include "sil/pil/pil_run.hpp"
#include "sil/run_bounds.hpp"
#include "sil/sil_outputs.hpp"
#include "sil/time_optimal_run.hpp"

namespace slimo::cli {

namespace {

sil::SimulationMode parse_mode(const parameters::RunFields& f) {
  const std::string& m = f.mode.value();
  if (const auto mode = parse_name<sil::SimulationMode>(m)) {
    return *mode;
  }
  throw std::runtime_error(fmt::format("{}: unknown mode; use one of {}",
                                       parameters::source_of(f.origins, "mode", "--mode", m),
                                       fmt::join(names_of<sil::SimulationMode>(), ", ")));
}

// The --speed name of a speed source (the parameter file's "sensor" is --speed ideal).
std::string_view speed_name(firmware::SpeedSource s) {
  return s == firmware::SpeedSource::Sensor ? "ideal" : name_of(s);
}

firmware::SpeedSource parse_speed(const parameters::RunFields& f) {
  const std::string& s = *f.speed;
  if (s == "difference") {
    return firmware::SpeedSource::Difference;
  }
  if (s == "observer") {
    return firmware::SpeedSource::Observer;
  }
  if (s == "ideal") {
    return firmware::SpeedSource::Sensor;  // the true speed, sampled
  }
  throw std::runtime_error(fmt::format("{}: unknown speed; use difference, observer or ideal",
                                       parameters::source_of(f.origins, "speed", "--speed", s)));
}

// Explicit values for gains of the structure (--gains, the scenario's [design] gains). The
// list stacks the file's entries and the flags'; the last entry of a name is the one that
// applies, so an earlier one is neither applied nor checked.
void apply_gains(const parameters::RunFields& f, design::Gains& gains) {
  for (auto it = f.gains.begin(); it != f.gains.end(); ++it) {
    const std::string& name = it->first;
    const double value = it->second;
    if (std::any_of(std::next(it), f.gains.end(), [&](const auto& e) { return e.first == name; })) {
      continue;
    }
    double* gain = gains.find(name);
    if (gain == nullptr) {
      const auto origin = parameters::origin_of(f.origins, fmt::format("gains.{}", name));
      const std::string where = origin ? fmt::format("{} = {}", *origin, value)
                                       : fmt::format("--gains {}={}", name, value);
      throw std::runtime_error(fmt::format("{}: {} is not a gain of this structure; use one of {}",
                                           where, name, gains.names()));
    }
    *gain = value;
  }
}

// What one run takes, resolved: the stacked fields and what only flags say.
struct Run {
  std::string_view command;  // for the progress line, the plot title and the text report
  const SimulationOptions& options;
  parameters::Scenario fields;  // defaults, scenario file, flags
  double step = 0.0;            // the first set point
};

// The first set point: the scenario's or --step, else the bench's (25, or 0.02 for speed).
double first_setpoint(const parameters::Scenario& fields) {
  const bool speed = fields.design.structure == "speed";
  return !fields.run.setpoints.empty() ? fields.run.setpoints.front().value : speed ? 0.02 : 25.0;
}

// The files a run streams its rows to as it makes them (--trace, the plot's data), so that
// no trace is kept in memory whatever the duration.
class RunFiles {
 public:
  RunFiles(const parameters::RunFields& f, const TraceSink& sink) : f_(f), sink_(sink) {}

  // Opens the files for a run of this plant; returns what the run does with its rows. The
  // trace is in `units`; the plot's data stays per-unit, as the plot reads it.
  sil::TraceRecording open(bool two_mass, const sil::OutputUnits& units) {
    if (!f_.trace.value_or("").empty()) {
      trace_.emplace(*f_.trace, two_mass, units);
    }
    if (!f_.plot.value_or("").empty()) {
      plot_.emplace(sil::plot_data_path(*f_.plot), two_mass);
    }
    if (sink_) {
      rows_ = sink_(two_mass, units);
    }
    sil::TraceRecording recording;
    recording.in_position_band = f_.in_position_band.value();
    recording.rate = f_.trace_rate.value_or(0.0);
    recording.events = f_.trace_events.value_or(false);
    if (trace_ || plot_ || rows_) {
      recording.on_row = [this](const sil::TraceRow& row) {
        for (auto* file : {&trace_, &plot_}) {
          if (*file) {
            (*file)->row(row);
          }
        }
        if (rows_) {
          rows_(row);
        }
      };
    }
    return recording;
  }

  // Throws io::OutputError when the last bytes of a file cannot be written.
  void close() {
    for (auto* file : {&trace_, &plot_}) {
      if (*file) {
        (*file)->close();
      }
    }
  }

 private:
  const parameters::RunFields& f_;
  const TraceSink& sink_;
  std::optional<sil::TraceWriter> trace_, plot_;
  std::function<void(const sil::TraceRow&)> rows_;
};

// How a hybrid run reaches its controller (a bus, the image in QEMU); `extra` gets the
// command's own figures for the report.
using Controller =
    std::function<sil::SimulationResult(const sil::HybridSetup&, nlohmann::json& extra)>;

parameters::ParameterFile parameter_set(const Run& run) {
  if (!run.options.params.empty()) {
    return parameters::read_parameter_file(run.options.params);
  }
  const design::DesignRequest request = design_request(run.fields.design);
  const design::Limits limits = design_limits(run.fields.design, request);
  const design::DesignResult d = design::design_controller(request);
  const design::DesignAnalysis a = design::analyse(d, limits, std::nullopt);
  return parameters::from_design(d, a, limits);
}

// The plant the run simulates: the set's own, or with --params FILE the file's with --set and
// the scenario's [plant] set over it, a plant the controller was not designed for (a mismatch
// study: the controller runs the file's set unchanged).
plant_models::PlantParameters simulated_plant(const Run& run,
                                              const parameters::ParameterFile& set) {
  plant_models::PlantParameters plant = set.plant;
  if (!run.options.params.empty()) {
    apply_plant_set(plant, run.fields.design.plant_set);
  }
  return plant;
}

// The units of the run's result and trace (--units) on the simulated plant's bases.
sil::OutputUnits output_units(const Run& run, const parameters::ParameterFile& set) {
  return sil::output_units(run.fields.run.units.value(), simulated_plant(run, set),
                           set.gains.record.k_i, design::info(set.structure).speed_control);
}

}  // namespace

double default_duration(const parameters::ParameterFile& p, double step) {
  if (design::info(p.structure).speed_control) {
    return 0.2;
  }
  // Travel at the speed limit plus time to settle.
  const double n = p.limits.speed_limit == design::SpeedLimitMode::None ? 1.0 : p.limits.n_max;
  return 0.5 + std::abs(step) * p.plant.T_theta / n;
}

namespace {

std::vector<sil::TimedValue> timed(const std::vector<parameters::ScenarioStep>& steps) {
  std::vector<sil::TimedValue> out;
  out.reserve(steps.size());
  for (const auto& s : steps) {
    out.push_back({s.t, s.value});
  }
  return out;
}

std::vector<sil::TimedValue> setpoints_of(const Run& run) {
  const auto& given = run.fields.run.setpoints;
  return given.empty() ? std::vector<sil::TimedValue>{{0.0, run.step}} : timed(given);
}

// A torque per-unit on the plant's bases (6.14), within the drive's range; `where` names it.
double per_unit_torque(const plant_models::PhysicalValue& v, const plant_models::PlantParameters& p,
                       const std::string& where) {
  double m = 0.0;
  try {
    m = v.per_unit(plant_models::Quantity::Torque, p);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(fmt::format("{}: {}", where, e.what()));
  }
  if (v.si) {
    check_torque(m, fmt::format("{} = {} Nm ({} per-unit)", where, v.value, m));
  }
  return m;
}

// The run's friction; a value neither a flag nor the scenario gives is the plant file's
// ([friction], [motor_friction]; a per-unit plant's viscous too), else 0. The flags and the
// scenario check their own values; a mix of theirs and the file's must still hold stiction >=
// coulomb (6.9.1).
plant_models::Friction friction_of(const parameters::FrictionFields& f, double viscous,
                                   double coulomb, double stiction, std::string_view table,
                                   const plant_models::PlantParameters& p) {
  const auto torque = [&](const auto& given, double otherwise) {
    return given ? per_unit_torque(*given, p, fmt::format("[{}] (--friction)", table)) : otherwise;
  };
  const plant_models::Friction out{f.viscous.value_or(viscous), torque(f.coulomb, coulomb),
                                   torque(f.stiction, stiction)};
  check_torque(out.stiction, fmt::format("[{}] stiction {:.6g} per-unit", table, out.stiction));
  if (out.stiction < out.coulomb) {
    throw std::runtime_error(
        fmt::format("[{}] (--friction, the scenario, the plant file for what they leave out): "
                    "stiction {:.6g} < coulomb {:.6g} per-unit on the plant's bases; stiction "
                    "must be >= coulomb",
                    table, out.stiction, out.coulomb));
  }
  return out;
}

plant_models::Friction load_friction(const parameters::RunFields& f,
                                     const plant_models::PlantParameters& p) {
  return friction_of(f.friction, p.defaults.viscous, p.defaults.coulomb, p.defaults.stiction,
                     "friction", p);
}

plant_models::Friction motor_friction(const parameters::RunFields& f,
                                      const plant_models::PlantParameters& p) {
  return friction_of(f.motor_friction, 0.0, p.defaults.motor_coulomb, p.defaults.motor_stiction,
                     "motor_friction", p);
}

// The torque steps, and the constant --torque from t = 0 before them, per-unit on the
// simulated plant's bases (an SI torque is referred to the motor shaft: m = M / M_n).
std::vector<sil::TimedValue> torque_of(const Run& run, const plant_models::PlantParameters& p) {
  std::vector<sil::TimedValue> steps;
  const auto& given = run.fields.run.torque;
  steps.reserve(given.size() + 1);
  const plant_models::PhysicalValue& constant = run.options.torque;
  if (constant.value != 0.0) {
    steps.push_back({0.0, per_unit_torque(constant, p, "--torque")});
  }
  for (std::size_t i = 0; i < given.size(); ++i) {
    const auto& s = given[i];
    const auto origin = parameters::origin_of(run.fields.run.origins, fmt::format("torque.{}", i));
    steps.push_back(
        {s.t, per_unit_torque({s.value, s.si}, p,
                              origin ? *origin : fmt::format("--torque-step {}", s.t))});
  }
  return steps;
}

// The digital loop a run asks for ([run] current_loop, --current-loop), or none (the analog
// loop of its mode).
parameters::CurrentLoopChoice current_loop_choice(const parameters::RunFields& f) {
  const std::string& text = f.current_loop.value();
  const auto choice = parameters::parse_current_loop(text);
  if (const auto* why = std::get_if<std::string>(&choice)) {
    throw std::runtime_error(fmt::format(
        "{}: {}", parameters::source_of(f.origins, "current_loop", "--current-loop", text), *why));
  }
  return std::get<parameters::CurrentLoopChoice>(choice);
}

std::optional<double> digital_rate(const parameters::RunFields& f) {
  return current_loop_choice(f).digital_rate;
}

// The fully digital sliding mode in place of hybrid-real's comparator, when the run asks for
// it: its ADC checked against the rate and against the current limit it must read.
void apply_current_loop(const parameters::RunFields& f, sil::SimulationMode mode,
                        const firmware::ParameterSet& p, sil::CurrentLoopSettings& loop) {
  const parameters::CurrentLoopChoice choice = current_loop_choice(f);
  const std::optional<double> rate = choice.digital_rate;
  if (!rate) {
    return;
  }
  const std::string& text = f.current_loop.value();
  if (mode != sil::SimulationMode::HybridReal) {
    throw std::runtime_error(fmt::format(
        "{}: the digital loop samples hybrid-real's law; --mode {} has an analog loop of its "
        "own: use --mode hybrid-real",
        parameters::source_of(f.origins, "current_loop", "--current-loop", text), name_of(mode)));
  }
  sil::DigitalCurrentLoop& d = loop.digital;
  d.sample_rate = *rate;
  d.pwm = choice.pwm;
  d.adc_bits = f.adc_bits.value();
  d.adc_full_scale = f.adc_full_scale.value();
  d.adc_delay = f.adc_delay.value();
  const auto name = [&f](const char* key, const char* flag, auto value) {
    return parameters::source_of(f.origins, key, flag, fmt::format("{}", value));
  };
  if (const auto e = parameters::adc_settings_error(
          sil::adc_settings(loop, p), {name("adc_bits", "--adc-bits", d.adc_bits),
                                       name("adc_full_scale", "--adc-full-scale", d.adc_full_scale),
                                       name("adc_delay", "--adc-delay", d.adc_delay)})) {
    throw std::runtime_error(*e);
  }
  loop.kind = sil::CurrentLoopKind::Digital;
}

// The continuous regulator (chapter 1): designed with the continuous method, run by
// run_continuous with its continuous coefficients.
sil::SimulationResult run_continuous_mode(const Run& run, sil::SimulationMode mode,
                                          parameters::ParameterFile& set_out, RunFiles& files) {
  if (!run.options.params.empty()) {
    throw std::runtime_error(
        "--params runs the firmware's parameter set, but the continuous modes run the "
        "chapter-1 regulator designed here: use --mode hybrid-real, hybrid-ideal or hybrid-pwm "
        "with --params, or drop --params");
  }
  parameters::DesignFields d = run.fields.design;
  if (d.method == "sampled") {
    d.method = "continuous";  // the continuous modes run the chapter-1 coefficients
  }
  if (digital_rate(run.fields.run)) {
    throw std::runtime_error(fmt::format(
        "{}: the digital loop samples the hybrid controller's law; use --mode hybrid-real",
        parameters::source_of(run.fields.run.origins, "current_loop", "--current-loop",
                              run.fields.run.current_loop.value())));
  }
  const design::DesignRequest request = design_request(d);
  if (request.plant.kind != plant_models::PlantKind::Rigid) {
    throw std::runtime_error(fmt::format(
        "the continuous modes run the rigid drive's continuous regulator (5.4-5.5, 5.7.10); "
        "simulate the {} plant with --mode hybrid-real, hybrid-ideal or hybrid-pwm",
        name_of(request.plant.kind)));
  }
  const design::Limits limits = design_limits(d, request);
  if (limits.speed_limit == design::SpeedLimitMode::BrakingCurve) {
    throw std::runtime_error(
        "--speed-limit braking-curve: the braking curve is the firmware's "
        "(firmware/braking_curve.hpp); run it with --mode hybrid-real, hybrid-ideal or hybrid-pwm");
  }
  design::DesignResult result = design::design_controller(request);
  const design::DesignAnalysis a = design::analyse(result, limits, std::nullopt);
  apply_gains(run.fields.run, *result.continuous_gains);
  set_out = parameters::from_design(result, a, limits);
  sil::ContinuousSetup setup = sil::continuous_setup(result, a.segments, a.k_mn, limits.i_max);
  setup.setpoints = setpoints_of(run);
  setup.resistant_torque = torque_of(run, request.plant);
  setup.friction = load_friction(run.fields.run, request.plant);
  setup.loop.kind = sil::loop_kind(mode);
  setup.loop.delta_sh = request.plant.delta_sh;
  setup.loop.u_max = request.plant.u_max;
  setup.loop.u_min = request.plant.u_min();
  setup.duration = run_duration(run.fields.run, default_duration(set_out, run.step), set_out.T_E);
  setup.progress = run.command;
  setup.recording = files.open(false, output_units(run, set_out));
  return sil::run_continuous(setup);
}

sil::SimulationResult run_hybrid_mode(const Run& run, sil::SimulationMode mode,
                                      const Controller& controller, parameters::ParameterFile& set,
                                      RunFiles& files, nlohmann::json& extra) {
  const parameters::RunFields& f = run.fields.run;
  const std::string& params = run.options.params;
  set = parameter_set(run);
  if (!f.gains.empty()) {
    apply_gains(f, set.gains);
    // The speed limiter's coefficient is the speed gains' sum (2.24, 6.81): it follows them,
    // so that the limit stays the speed x_lim the set was designed with.
    set.k_mn = set.gains.record.K_nM + set.gains.record.K_nL;
  }
  if (f.speed) {
    set.measurement.speed_source = parse_speed(f);
  }
  sil::HybridSetup setup;
  setup.plant = simulated_plant(run, set);
  const std::string origin = params.empty() ? "the design" : params;
  setup.parameters = parameters::to_valid_firmware(set, origin);
  parameters::check_current_limit_fits_dac(setup.parameters, f.dac_full_scale.value(), origin);
  setup.setpoints = setpoints_of(run);
  setup.resistant_torque = torque_of(run, setup.plant);
  setup.friction = load_friction(f, setup.plant);
  setup.motor_friction = motor_friction(f, setup.plant);
  setup.dac = {f.dac_bits.value(), f.dac_full_scale.value()};
  setup.loop.kind = sil::loop_kind(mode);
  setup.loop.delta_sh = setup.plant.delta_sh;  // the analog loop is the simulated plant's
  setup.loop.u_max = setup.plant.u_max;
  setup.loop.u_min = setup.plant.u_min();
  apply_current_loop(f, mode, setup.parameters, setup.loop);
  setup.delay = f.delay.value();
  setup.duration = run_duration(f, default_duration(set, run.step), set.T_E);
  if (setup.loop.kind == sil::CurrentLoopKind::Digital &&
      setup.duration * setup.loop.digital.sample_rate > sil::kMaxCurrentSamples) {
    throw std::runtime_error(fmt::format(
        "{}: {:.3g} s at {:g} Hz is {:.3g} samples of the current, more than {:g} in one run; "
        "shorten the run or lower the rate",
        parameters::source_of(f.origins, "current_loop", "--current-loop", *f.current_loop),
        setup.duration, setup.loop.digital.sample_rate,
        setup.duration * setup.loop.digital.sample_rate, sil::kMaxCurrentSamples));
  }
  setup.progress = run.command;
  if (!(setup.delay >= 0.0) || setup.delay >= set.T_E) {
    throw std::runtime_error(fmt::format(
        "{}: the delay must be in [0, T_E = {} s); give a shorter delay",
        parameters::source_of(f.origins, "delay", "--delay", fmt::format("{}", setup.delay)),
        set.T_E));
  }
  setup.recording =
      files.open(set.plant.kind == plant_models::PlantKind::TwoMass, output_units(run, set));
  return controller(setup, extra);
}

// The bound of the run's first step (sil/time_optimal_run.hpp). A speed structure has none.
std::optional<design::BoundRequest> bound_request(const Run& run,
                                                  const parameters::ParameterFile& set) {
  if (design::info(set.structure).speed_control) {
    return std::nullopt;
  }
  const plant_models::PlantParameters plant = simulated_plant(run, set);
  return sil::first_step_bound(plant, set.limits, setpoints_of(run), torque_of(run, plant),
                               load_friction(run.fields.run, plant),
                               motor_friction(run.fields.run, plant));
}

// The bound's profile's sampling for a plot: finer than the bridge's fastest switching.
constexpr double kBoundProfilePeriod = 1e-4;  // s

// The bound's profile for the run's plot, when the move has one.
std::optional<sil::BoundOverlay> bound_overlay(const std::optional<design::BoundRequest>& r) {
  if (!r) {
    return std::nullopt;
  }
  try {
    const bool rigid_equivalent = r->plant.kind == plant_models::PlantKind::TwoMass;
    return sil::BoundOverlay{
        design::time_optimal_profile(*r, kBoundProfilePeriod),
        rigid_equivalent ? "time-optimal bound (rigid T_M + T_L)" : "time-optimal bound"};
  } catch (const design::DesignError&) {
    return std::nullopt;  // the JSON says why
  }
}

// The text report's line for the datagrams the bus refused (`refused_datagrams`), if any.
std::string refusals_line(const nlohmann::json& j) {
  if (!j.contains("refused_datagrams")) {
    return "";
  }
  std::vector<can::TransportRefusal> refusals;
  for (const auto& [reason, count] : j["refused_datagrams"].items()) {
    refusals.push_back({reason, count.get<std::uint64_t>()});
  }
  return "  " + can::refusals_text(refusals) + "\n";
}

// 0 for a run that settled or was short (not_settled), 3 for one that faulted or was aborted;
// 4 for not_settled when the user requires the run to settle.
ExitStatus exit_status(sil::Outcome outcome, bool require_settled) {
  if (outcome == sil::Outcome::Faulted || outcome == sil::Outcome::Aborted) {
    return kExitRunFailed;
  }
  return outcome == sil::Outcome::NotSettled && require_settled ? kExitNotSettled : kExitOk;
}

// Refuses two files of the run on one path: the inputs and every output.
void check_paths(const SimulationOptions& o, const parameters::RunFields& f) {
  std::vector<io::NamedPath> paths = {{"--scenario", o.scenario},
                                      {"--params", o.params},
                                      {"--trace", f.trace.value_or("")},
                                      {"--candump", o.candump}};
  if (!f.plot.value_or("").empty()) {
    const auto plot = sil::plot_files(*f.plot);
    paths.insert(paths.end(), plot.begin(), plot.end());
  }
  io::check_distinct(paths);
}

// Refuses a trace rate with no trace to give it to (a file, or `sink`: a caller's), and event
// rows asked for without a rate (without one every event is in the trace already).
void check_trace_rate(const parameters::RunFields& f, bool sink) {
  const bool traced = sink || !f.trace.value_or("").empty() || !f.plot.value_or("").empty();
  if (f.trace_rate && !traced) {
    throw std::runtime_error(fmt::format(
        "{}: a rate for the trace's rows needs a trace (--trace FILE) or a plot (--plot FILE)",
        parameters::source_of(f.origins, "trace_rate", "--trace-rate",
                              fmt::format("{}", *f.trace_rate))));
  }
  if (f.trace_events.value_or(false) && !f.trace_rate) {
    throw std::runtime_error(fmt::format(
        "{}: event rows are added to a fixed-rate trace (--trace-rate HZ); without a rate "
        "every event is in the trace already",
        parameters::source_of(f.origins, "trace_events", "--trace-events", "true")));
  }
}

// A run of `command`; `hybrid_only`: the controller steps the firmware, so no continuous mode.
int run_simulation(std::string_view command, const SimulationOptions& o, bool hybrid_only,
                   const Controller& controller) {
  return report_errors(command, [&] {
    Run run{command, o, o.fields()};
    const parameters::RunFields& f = run.fields.run;
    const std::string& mode_text = f.mode.value();
    const sil::SimulationMode mode = parse_mode(f);
    check_run_bounds(f, o.torque);
    check_paths(o, f);
    check_trace_rate(f, o.trace_sink != nullptr);
    run.step = first_setpoint(run.fields);
    if (hybrid_only && !sil::is_hybrid(mode)) {
      throw std::runtime_error(fmt::format(
          "--mode {}: a PIL run steps the firmware on the target, so it is a hybrid mode",
          mode_text));
    }
    parameters::ParameterFile set;
    nlohmann::json extra = nlohmann::json::object();
    RunFiles files(f, o.trace_sink);
    const sil::SimulationResult result =
        sil::is_hybrid(mode) ? run_hybrid_mode(run, mode, controller, set, files, extra)
                             : run_continuous_mode(run, mode, set, files);
    files.close();
    const std::optional<design::BoundRequest> bound = bound_request(run, set);
    if (!f.plot.value_or("").empty()) {
      sil::write_plot(*f.plot, result,
                      fmt::format("slimo {}: {} {}, step {}, {}", command, name_of(set.plant.kind),
                                  design::info(set.structure).name, run.step, mode_text),
                      bound_overlay(bound));
    }
    nlohmann::json j = sil::result_json(result);
    j["mode"] = mode_text;
    j["current_loop"] = f.current_loop.value();
    j["structure"] = design::info(set.structure).name;
    j["step"] = run.step;
    j["te"] = set.T_E;
    j["in_position_band"] = f.in_position_band.value();
    // The fed-back speed the firmware ran with (--speed's names); the continuous regulator
    // feeds back the true speed.
    j["speed"] = sil::is_hybrid(mode) ? speed_name(set.measurement.speed_source) : "ideal";
    j.update(sil::time_optimal_json(bound, result.metrics));
    j.update(extra);
    const sil::OutputUnits units = output_units(run, set);
    if (f.json.value()) {
      sil::convert_result(j, units);
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << sil::metrics_text(result, j, std::string(command), units) << refusals_line(j);
    }
    const ExitStatus status = exit_status(sil::outcome_of(result), o.require_settled);
    if (status != kExitOk) {  // said on stderr too, for a user who reads only the JSON's exit
      report_failure(command, status,
                     (status == kExitNotSettled ? "the run did not settle (--require-settled): "
                                                : "the run ") +
                         sil::outcome_text(result));
    }
    return status;
  });
}

// The bus between the plant and the controller: `slimo sil` and `slimo plant`.
struct BusOptions {
  std::string bus = can::kInprocBus;
  double pace = 0.0;                 // > 0: at most this many times real time
  bool download_parameters = false;  // write the set to the controller first (a bare board)
  std::uint32_t run_id = 0;          // 0: chosen at random

  void add_to(CLI::App& cmd) {
    cmd.add_option("--run-id", run_id,
                   "the run's identifier on the bus (default: random), for recordings that "
                   "compare byte for byte; its low byte must not be 0")
        ->check(CLI::Validator(
            [](const std::string& text) {
              const unsigned long long id = std::strtoull(text.c_str(), nullptr, 0);
              return id > 0xFFFFFFFFULL || (id & 0xFFU) == 0
                         ? std::string("a run id is 1..4294967295 with a non-zero low byte")
                         : std::string();
            },
            "RUN_ID"));
    cmd.add_option("--bus", bus,
                   "the CAN bus between the plant and the controller: inproc (in-process, "
                   "deterministic; sil only), udp:GROUP[:PORT] (python-can's udp_multicast), "
                   "socketcan:IFACE, or SLCAN over a serial stream: slcan:tcp:HOST:PORT (e.g. "
                   "QEMU's -serial tcp:..,server=on) or slcan:PATH[@BAUD] (a pty or adapter)")
        ->capture_default_str();
    cmd.add_option("--pace", pace,
                   fmt::format("run at most this many times faster than real time, so that slow "
                               "bus listeners keep up (0: as fast as possible; at most {:g})",
                               sil::kMaxPace))
        ->check(
            bounded_number_check(0.0, sil::kMaxPace, "0 runs as fast as possible, 1 in real time"));
    cmd.add_flag("--download-parameters", download_parameters,
                 "write this run's parameter set to the controller before the run (unlock, "
                 "words, CRC commit): a board that boots without one, such as the image in QEMU");
  }

  // The run over the bus; `start_controller`: this process starts the controller (sil), or
  // one already runs elsewhere (plant).
  // `extra` gets the run's id, the frames of other runs the controller refused and what the
  // plant's transport refused (`refused_datagrams`: reason -> count).
  [[nodiscard]] sil::SimulationResult run(const sil::HybridSetup& setup, const SimulationOptions& o,
                                          bool start_controller, nlohmann::json& extra) const {
    if (start_controller && bus.starts_with("slcan:")) {
      throw std::runtime_error(
          "--bus slcan:… reaches a controller on a serial line (a board): run the plant side "
          "with slimo plant, or slimo pil for the image in QEMU");
    }
    if (!start_controller && bus == can::kInprocBus) {
      throw std::runtime_error(
          "slimo plant talks to a controller in another process: give --bus udp:GROUP[:PORT]");
    }
    sil::BusRun r;
    r.bus = bus;
    r.candump = o.candump;
    r.node_id = static_cast<std::uint8_t>(o.node);
    r.pace = pace;
    r.download_parameters = download_parameters;
    r.start_controller = start_controller;
    r.run_id = run_id;
    sil::BridgeReport report;
    r.report = &report;
    std::vector<can::TransportRefusal> refusals;
    r.refusals = &refusals;
    sil::SimulationResult result = sil::run_hybrid_on_bus(setup, r);
    extra["run_id"] = fmt::format("0x{:08X}", report.run_id);
    extra["foreign_frames"] =
        report.closed ? nlohmann::json(report.foreign_frames) : nlohmann::json();
    if (!refusals.empty()) {
      nlohmann::json& counts = extra["refused_datagrams"] = nlohmann::json::object();
      for (const auto& [reason, count] : refusals) {
        counts[std::string(reason)] = count;
      }
    }
    return result;
  }
};

// The image in QEMU: `slimo pil`.
struct TargetOptions {
  std::string machine = "mps2-an386";
  std::string image;  // default: next to slimo, the machine's
  std::string qemu = "qemu-system-arm";
  int icount_shift = 6;  // QEMU -icount shift: 64 ns per instruction, 0.625 per 40 ns tick

  void add_to(CLI::App& cmd) {
    std::vector<std::string> machines;
    for (const auto& m : pil::kTargetMachines) {
      machines.emplace_back(m.name);
    }
    cmd.add_option("--machine", machine,
                   "the QEMU machine: mps2-an386 (Arm's MPS2 board) or netduinoplus2 (an "
                   "STM32F405, the ODrive v3 port's netduinoplus2 variant)")
        ->check(CLI::IsMember(machines))
        ->capture_default_str();
    cmd.add_option("--image", image,
                   "the firmware image (default: the machine's SIL-bridge image beside this "
                   "slimo's build: build/cortex-m4f/bin/slimo-mps2-an386.elf, "
                   "build/odrive-v3/bin/slimo-odrive-v3-netduinoplus2.elf)");
    cmd.add_option("--qemu", qemu, "the QEMU system emulator to run it in")->capture_default_str();
    cmd.add_option("--icount-shift", icount_shift,
                   "QEMU -icount shift: each instruction takes 2^N ns of virtual time, so the "
                   "board timer's ticks count instructions")
        ->check(CLI::Range(0, 10))
        ->capture_default_str();
  }

  // The run on the image; `extra` gets the target's figures.
  sil::SimulationResult run(const sil::HybridSetup& setup, const SimulationOptions& o,
                            nlohmann::json& extra) const {
    pil::PilRun run;
    const pil::TargetMachine& target = pil::target_machine(machine);
    run.qemu.machine = target.name;
    run.qemu.image = image.empty()
                         ? pil::default_image(std::filesystem::canonical("/proc/self/exe"), target)
                         : std::filesystem::path(image);
    run.qemu.qemu = qemu;
    run.qemu.icount_shift = icount_shift;
    run.candump = o.candump;
    run.node_id = static_cast<std::uint8_t>(o.node);
    pil::PilResult r = pil::run_hybrid_on_target(setup, run);
    extra["image"] = run.qemu.image.string();
    extra["machine"] = machine;
    extra["icount_shift"] = icount_shift;
    extra["steps"] = r.cost.steps;
    extra["step_ticks_mean"] = r.cost.mean_ticks();
    extra["step_ticks_max"] = r.cost.max_ticks;
    if (!r.board) {  // the run aborted: what the board would have said is unknown
      for (const char* key :
           {"timer_hz", "step_instructions_mean", "step_instructions_max",
            "step_instructions_resolution", "stack_used_bytes", "stack_size_bytes"}) {
        extra[key] = nullptr;
      }
      return std::move(r.simulation);
    }
    extra["timer_hz"] = r.board->timer_hz;
    extra["step_instructions_mean"] = r.instructions(r.cost.mean_ticks());
    extra["step_instructions_max"] = r.instructions(r.cost.max_ticks);
    // One timer tick is this many instructions: the counts' resolution.
    extra["step_instructions_resolution"] = r.instructions(1.0);
    extra["stack_used_bytes"] = r.board->stack_used_bytes;
    extra["stack_size_bytes"] = r.board->stack_size_bytes;
    return std::move(r.simulation);
  }
};

// `slimo sil` and `slimo plant`: the same flags, the controller started here or elsewhere.
struct BusCommandOptions {
  SimulationOptions run;
  BusOptions bus;
};

// `slimo pil`.
struct PilCommandOptions {
  SimulationOptions run;
  TargetOptions target;
};

constexpr const char* kVerdictHelp =
    "The result says how the run ended: outcome settled (the error to the commanded set point "
    "stayed within 2 % of the step for the last 20 ms or more), not_settled (a run may be short "
    "on purpose), faulted (the drive latched a fault: faults lists each with its time, code "
    "and name) or aborted (abort_reason); final_state is the drive's state at the end. "
    "Metrics refer to the commanded set points; one the run did not reach is null in JSON and "
    "\"not reached\" in text.\n"
    "Exit status: 0 settled or not_settled, 3 faulted or aborted, 4 not_settled with "
    "--require-settled, 2 bad input or a failed write.";

// A run command's flags: the run's, the command's own way to the controller, the link's.
template <typename Options>
CLI::App* add_run_command(CLI::App& app, const char* name, const char* description,
                          SimulationOptions& run, Options& own) {
  CLI::App* cmd = app.add_subcommand(name, description);
  cmd->footer(kVerdictHelp);
  run.add_to(*cmd);
  own.add_to(*cmd);
  run.add_link_to(*cmd);
  return cmd;
}

void add_bus_command(CLI::App& app, int& exit_code, const char* name, const char* description,
                     bool start_controller, TraceSink sink = {}) {
  auto o = std::make_shared<BusCommandOptions>();
  o->run.trace_sink = std::move(sink);
  CLI::App* cmd = add_run_command(app, name, description, o->run, o->bus);
  cmd->callback([o, name, start_controller, &exit_code] {
    exit_code = run_simulation(name, o->run, false, [&](const auto& setup, auto& extra) {
      return o->bus.run(setup, o->run, start_controller, extra);
    });
  });
}

}  // namespace

sil::SimulationResult run_on_axis(std::string_view command, const SimulationOptions& o,
                                  const AxisChange& change, bool download, nlohmann::json& extra,
                                  const std::string& bus) {
  Run run{command, o, o.fields()};
  check_run_bounds(run.fields.run, o.torque);
  check_paths(o, run.fields.run);
  const sil::SimulationMode mode = parse_mode(run.fields.run);
  if (!sil::is_hybrid(mode)) {
    throw std::runtime_error(
        fmt::format("{}: the drive's firmware runs in a hybrid mode", command));
  }
  RunFiles files(run.fields.run, o.trace_sink);
  parameters::ParameterFile set;
  BusOptions options;
  options.bus = bus;
  const bool here = bus == can::kInprocBus;
  options.download_parameters = download || !here;  // a drive elsewhere: a bare board's path
  return run_hybrid_mode(
      run, mode,
      [&](const sil::HybridSetup& setup, nlohmann::json& report) {
        sil::HybridSetup changed = setup;
        change(changed);
        return options.run(changed, run.options, here, report);
      },
      set, files, extra);
}

PreparedRun prepare_run(std::string_view command, const SimulationOptions& o) {
  Run run{command, o, o.fields()};
  const parameters::RunFields& f = run.fields.run;
  check_run_bounds(f, o.torque);
  check_paths(o, f);
  const sil::SimulationMode mode = parse_mode(f);
  if (!sil::is_hybrid(mode)) {
    throw std::runtime_error(fmt::format(
        "--mode {}: {} runs the firmware, so a hybrid mode (hybrid-real, hybrid-ideal or "
        "hybrid-pwm)",
        f.mode.value(), command));
  }
  for (const auto& [key, file] : {std::pair{"trace", f.trace}, std::pair{"plot", f.plot}}) {
    if (file) {  // a scenario's [output]: the command has no such flag
      throw std::runtime_error(fmt::format(
          "{}: {} writes one table for all its runs, not a run's {}; drop the key (slimo sil "
          "writes a single run's)",
          parameters::source_of(f.origins, key, key, *file), command, key));
    }
  }
  run.step = first_setpoint(run.fields);
  PreparedRun prepared;
  RunFiles files(f, o.trace_sink);
  nlohmann::json extra;
  (void)run_hybrid_mode(
      run, mode,
      [&](const sil::HybridSetup& setup, nlohmann::json&) {
        prepared.setup = setup;
        return sil::SimulationResult{};
      },
      prepared.set, files, extra);
  prepared.setup.progress.clear();
  prepared.setup.recording.on_row = nullptr;  // its files end here; the metrics stay
  prepared.mode = f.mode.value();
  prepared.units = f.units.value();
  prepared.duration_given = f.duration.has_value();
  return prepared;
}

void add_sil_command(CLI::App& app, int& exit_code) {
  add_sil_command(app, exit_code, {});
}

void add_sil_command(CLI::App& app, int& exit_code, TraceSink sink) {
  add_bus_command(app, exit_code, "sil",
                  "run the firmware against the plant and the emulated analog current loop; with "
                  "no flags, the bench of thesis fig. 5.34",
                  true, std::move(sink));
}

void add_pil_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<PilCommandOptions>();
  CLI::App* cmd = add_run_command(
      app, "pil",
      "processor in the loop: the same run as `slimo sil` with the firmware image on an "
      "emulated Cortex-M4F (QEMU mps2-an386) over SLCAN; --json adds the instructions per "
      "control step",
      o->run, o->target);
  cmd->callback([o, &exit_code] {
    exit_code = run_simulation("pil", o->run, true, [&](const auto& setup, auto& extra) {
      return o->target.run(setup, o->run, extra);
    });
  });
}

void add_plant_command(CLI::App& app, int& exit_code) {
  add_bus_command(app, exit_code, "plant",
                  "run the plant and the analog current loop as a CAN node, in lockstep with a "
                  "`slimo controller` on the same bus",
                  false);
}

}  // namespace slimo::cli
