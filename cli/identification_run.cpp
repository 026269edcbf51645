#include "cli/identification_run.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "can/bus_factory.hpp"
#include "can/log_decoder.hpp"
#include "cli/design_options.hpp"
#include "cli/drive_experiment.hpp"
#include "cli/plant_options.hpp"
#include "cli/sil_command.hpp"
#include "identification/experiment_replicas.hpp"
#include "identification/logged_experiment.hpp"
#include "parameters/experiment_file.hpp"
#include "parameters/firmware_parameters.hpp"
#include "parameters/parameter_file.hpp"
#include "parameters/plant_file.hpp"
#include "plant_models/per_unit_bases.hpp"

namespace slimo::cli {

using identification::RigidIdentification;
using identification::RigidMechanics;
using identification::TwoMassIdentification;
using identification::TwoMassMechanics;

parameters::ExperimentFile experiment_of(const IdentifyOptions& o, AxisKind kind) {
  const firmware::IdentificationSet defaults = kind == AxisKind::TwoMass
                                                   ? identification::two_mass_experiment()
                                                   : identification::rigid_experiment();
  if (o.experiment.empty()) {
    return {defaults, "", {}};
  }
  return parameters::read_experiment_file(o.experiment, defaults);
}

bool on_drive(const IdentifyOptions& o) {
  return !o.sil && o.log.empty() && o.bus != can::kInprocBus;
}

namespace {

nlohmann::json mechanics_json(const TwoMassMechanics& m) {
  return {{"T_M", m.T_M},         {"T_L", m.T_L},          {"k_t", m.k_t},
          {"delta_0", m.delta_0}, {"coulomb", m.coulomb},  {"motor_coulomb", m.motor_coulomb},
          {"omega_0", m.omega_0}, {"omega_0L", m.omega_0L}};
}

nlohmann::json mechanics_json(const RigidMechanics& m) {
  return {{"T_m", m.T_m},
          {"coulomb", m.coulomb},
          {"coulomb_forward", m.coulomb_forward},
          {"coulomb_backward", m.coulomb_backward},
          {"viscous", m.viscous},
          {"resistant_torque", m.resistant_torque}};
}

// The experiment run on the simulated axis; its truth kept for the report.
Experiment sil_experiment(const IdentifyOptions& o, AxisKind kind) {
  const parameters::ExperimentFile experiment = experiment_of(o, kind);
  Experiment e;
  nlohmann::json extra;
  const sil::SimulationResult r = run_on_axis(
      "identify", axis_options(o),
      [&](sil::HybridSetup& s) {
        if (const auto refused = parameters::experiment_refusal(experiment, s.parameters, 0.0F)) {
          throw std::runtime_error(*refused);
        }
        s.identification = experiment.set;
        s.current_sense = !o.no_current_sense;
        s.setpoints.clear();
        // the experiment and the sample its last step streams
        s.duration = static_cast<double>(experiment.set.duration) +
                     2.0 * static_cast<double>(s.parameters.T_E);
        e.drive = {s.plant, s.parameters};
        e.truth = SimulatedAxis{s.plant, s.friction,
                                s.resistant_torque.empty() ? 0.0 : s.resistant_torque.back().value};
      },
      false, extra, o.bus);
  if (r.abort_time || !r.faults.empty()) {
    throw ExperimentFailed(experiment_failure(r));
  }
  e.record =
      identification::record_of(r.identification, static_cast<double>(e.drive.parameters.T_E));
  e.source = "the SIL";
  e.experiment = experiment.set;
  return e;
}

// The parameter set the logged drive ran: the log's preamble, else --params, else the design
// for the known plant (said: k_i, T_E and the current limit then are a guess).
firmware::ParameterSet logged_drive_set(const IdentifyOptions& o,
                                        const identification::LoggedExperiment& logged,
                                        const plant_models::PlantParameters& plant,
                                        std::vector<std::string>& warnings) {
  if (!o.params.empty()) {
    return parameters::to_valid_firmware(parameters::read_parameter_file(o.params), o.params);
  }
  if (logged.parameters) {
    return *logged.parameters;
  }
  warnings.push_back(fmt::format(
      "{} holds no parameter set: k_i, T_E and the current limit are those slimo designs for "
      "the plant {}; give --params FILE, the set the drive ran",
      o.log, plant.preset));
  parameters::DesignFields d = design_defaults();
  d.speed_limit = "fixed";
  const design::DesignRequest request = design_request(d, plant);
  const design::Limits limits = design_limits(d, request);
  const design::DesignResult result = design::design_controller(request);
  return parameters::to_valid_firmware(
      parameters::from_design(result, design::analyse(result, limits, std::nullopt), limits),
      "the design");
}

Experiment log_experiment(const IdentifyOptions& o) {
  const can::DecodedLog log =
      can::decode_log_file(o.log, can::builtin_decoder(static_cast<std::uint8_t>(o.node)));
  const identification::LoggedExperiment logged = identification::logged_experiment(log);
  if (logged.samples.empty()) {
    throw std::runtime_error(fmt::format(
        "{}: no IdentificationSample frame of node {} in {} lines: not a log of an "
        "identification experiment (slimo identify --sil --candump LOG records one; a drive "
        "streams them while IDENTIFYING)",
        o.log, o.node, log.lines));
  }
  Experiment e;
  e.source = o.log;
  const plant_models::PlantParameters plant = known_plant(o);
  e.drive = {plant, logged_drive_set(o, logged, plant, e.warnings)};
  const double T_E = static_cast<double>(e.drive.parameters.T_E);
  const double period = identification::sample_period(logged);
  if (logged.samples.size() >= 2 && std::abs(period - T_E) > 0.01 * T_E) {
    throw std::runtime_error(fmt::format(
        "{}: its samples are {:.6g} s apart, but the drive's T_E is {:.6g} s: give --params "
        "FILE, the set the drive ran",
        o.log, period, T_E));
  }
  if (log.rejected.total() > 0 || log.unknown > 0) {
    e.warnings.push_back(fmt::format(
        "{}: {} lines rejected and {} frames unknown (passed over; `slimo decode` lists them)",
        o.log, log.rejected.total(), log.unknown));
  }
  e.record = identification::record_of(logged.samples, T_E);
  e.experiment = logged.experiment;
  return e;
}

// What the experiment took of the axis: its time, its largest excursion from the start and
// the largest current it asked for (per-unit).
nlohmann::json experiment_json(const Experiment& e) {
  const auto [low, high] = std::minmax_element(e.record.motor.begin(), e.record.motor.end());
  double peak = 0.0;
  for (const double w : e.record.w1) {
    peak = std::max(peak, std::abs(w));
  }
  const double N_cap = e.drive.plant.N_cap;
  const double k_i = static_cast<double>(e.drive.parameters.gains.k_i);
  // T_E is the drive's float: its double is 0.0024999999441..., the time 2.99999993 s.
  return {{"duration_s", std::round(e.record.duration() * 1e6) / 1e6},
          {"samples", e.record.size()},
          {"travel", static_cast<double>(std::max(std::abs(*low), std::abs(*high))) / N_cap},
          {"peak_current", peak / k_i},
          // The mechanics' input: the board's measured current, or the analog loop emulated
          // from w_1 on the known electrical constants.
          {"current", e.record.current.empty() ? "emulated from w_1" : "measured"}};
}

}  // namespace

// The plant the drive's known side comes from: --params' or --plant/--set's.
plant_models::PlantParameters known_plant(const IdentifyOptions& o) {
  return o.params.empty() ? build_plant(o.plant.value_or("rigid"), parse_plant_set(o.set))
                          : parameters::read_parameter_file(o.params).plant;
}

// The axis to identify: --kind, else the plant's kind (a two-mass axis as its rigid
// equivalent with --kind rigid, T_m = T_M + T_L).
AxisKind axis_kind(const IdentifyOptions& o, const plant_models::PlantParameters& plant) {
  const std::string kind = o.kind.empty() ? std::string(name_of(plant.kind)) : o.kind;
  if (kind == "rigid") {
    return AxisKind::Rigid;
  }
  if (kind == "two-mass") {
    return AxisKind::TwoMass;
  }
  throw std::runtime_error(
      fmt::format("--plant {}: a {} plant has no mechanics to identify", plant.preset, kind));
}

// Refuses a line that names no source, or both, and flags that belong to the other source.
void check_sources(const IdentifyOptions& o) {
  if (o.sil && !o.log.empty()) {
    throw std::runtime_error("give either --sil or a LOG, not both");
  }
  if (!o.sil && o.log.empty() && !on_drive(o)) {
    throw std::runtime_error(
        "name the experiment's data: --sil (run it on a simulated axis), --bus B (run it on a "
        "drive's own axis) or a candump LOG");
  }
  if (o.sil) {
    return;
  }
  if (o.kind.empty()) {
    throw std::runtime_error(
        fmt::format("{} does not say which axis it is: give --kind rigid (or two-mass)",
                    on_drive(o) ? "a drive's axis" : "a LOG"));
  }
  for (const auto& [flag, value] :
       {std::pair{"--friction", o.friction}, std::pair{"--torque", o.torque}}) {
    if (!value.empty()) {
      throw std::runtime_error(
          fmt::format("{} describes the simulated axis (--sil); {}", flag,
                      on_drive(o) ? "a drive's axis is what it is" : "a LOG's ran already"));
    }
  }
  if (on_drive(o)) {
    return;
  }
  for (const auto& [flag, value] :
       {std::pair{"--experiment", o.experiment}, std::pair{"--candump", o.candump},
        std::pair{"--bus", o.bus == can::kInprocBus ? std::string() : o.bus}}) {
    if (!value.empty()) {
      throw std::runtime_error(
          fmt::format("{} describes a run (--sil or --bus); a LOG's experiment ran already", flag));
    }
  }
}

// The first fault of a run that ended in one, said with what to change.
std::string experiment_failure(const sil::SimulationResult& r) {
  if (r.abort_time) {
    return fmt::format("the experiment was aborted at t = {:.4g} s: {}", *r.abort_time,
                       r.abort_reason);
  }
  const auto& f = r.faults.front();
  return fmt::format("the drive faulted at t = {:.4g} s with {}", f.t, fault_text(f.code));
}

std::string fault_text(firmware::FaultCode code) {
  const std::string change =
      code == firmware::FaultCode::IdentificationTravel
          ? ": the axis left its window; widen the experiment's travel, or lower its amplitude "
            "or raise k_p"
      : code == firmware::FaultCode::IdentificationSpeed
          ? ": the axis ran faster than the speed limit; lower the amplitude or the period, or "
            "raise k_d"
          : "";
  return fmt::format("{} ({}){}", name_of(code), static_cast<int>(code), change);
}

SimulationOptions axis_options(const IdentifyOptions& o) {
  SimulationOptions so;
  so.design.given.plant = o.plant;
  so.design.set = o.set;
  so.friction = o.friction;
  so.candump = o.candump;
  so.node = o.node;
  so.params = o.params;
  // The drive needs a valid set, whose gains the experiment does not use: a fixed speed limit
  // designs for every plant (segments need a plant the thesis' bench is like).
  if (o.params.empty()) {
    so.design.given.speed_limit = "fixed";
  }
  if (!o.torque.empty()) {
    std::string why;
    const auto m = plant_models::parse_physical(o.torque, plant_models::Quantity::Torque, &why);
    if (!m) {
      throw std::runtime_error(fmt::format("--torque '{}': {}", o.torque, why));
    }
    so.torque = *m;
  }
  return so;
}

namespace {

Experiment experiment_from_source(const IdentifyOptions& o, AxisKind kind) {
  if (o.sil) {
    return sil_experiment(o, kind);
  }
  if (!on_drive(o)) {
    return log_experiment(o);
  }
  const parameters::ExperimentFile experiment = experiment_of(o, kind);
  Experiment e = drive_experiment(o, experiment);
  e.experiment = experiment.set;
  return e;
}

}  // namespace

Experiment run_experiment(const IdentifyOptions& o, AxisKind kind) {
  Experiment e = experiment_from_source(o, kind);
  if (o.no_current_sense) {  // the fit emulates the loop from w_1, whatever the drive streamed
    e.record.current.clear();
  }
  e.drive.current_sense = !e.record.current.empty();  // and so do the replicas
  return e;
}

namespace {

nlohmann::json common_json(const IdentifyOptions& o, const Experiment& e, const char* kind,
                           const std::vector<std::string>& found) {
  nlohmann::json j;
  j["kind"] = kind;
  j["units"] = "pu";
  j["source"] = o.sil ? "sil" : on_drive(o) ? "drive" : o.log;
  j["drive_bus"] = o.sil || on_drive(o) ? nlohmann::json(o.bus) : nlohmann::json(nullptr);
  j["plant"] = e.drive.plant.preset;
  j["experiment"] = experiment_json(e);
  std::vector<std::string> warnings = e.warnings;
  warnings.insert(warnings.end(), found.begin(), found.end());
  j["warnings"] = warnings;
  return j;
}

nlohmann::json rigid_json(const IdentifyOptions& o, const Experiment& e,
                          const RigidIdentification& id) {
  nlohmann::json j = common_json(o, e, "rigid", id.warnings);
  j["method"] =
      "equation error on the runs of motion (the equation of motion integrated twice, each "
      "run's start projected out); 95 % intervals by the jackknife over the runs";
  j["parameters"] = mechanics_json(id.estimate);
  j["confidence"] = mechanics_json(id.half_width);
  j["viscous_determined"] = id.viscous_determined;
  j["fit"] = {{"rms_residual", id.rms_residual},   {"rms_residual_unit", "counts"},
              {"samples_used", id.samples_used},   {"runs_forward", id.runs_forward},
              {"runs_backward", id.runs_backward}, {"runs_left_out", id.runs_left_out}};
  if (e.truth) {
    j["simulated"] = {{"T_m", e.truth->plant.T_m},
                      {"coulomb", e.truth->friction.coulomb},
                      {"stiction", e.truth->friction.stiction},
                      {"viscous", e.truth->friction.viscous},
                      {"resistant_torque", e.truth->resistant_torque}};
  }
  return j;
}

nlohmann::json two_mass_json(const IdentifyOptions& o, const Experiment& e,
                             const TwoMassIdentification& id) {
  nlohmann::json j = common_json(o, e, "two-mass", id.warnings);
  j["method"] =
      "output error: the exact sampled two-mass model (a rigid body and the twist's "
      "oscillator, driven by the current) fitted to both encoders' counts, its linear unknowns "
      "by least squares inside, omega_0, delta_0 and T_L / T_M by Levenberg-Marquardt from a "
      "grid; 95 % intervals from the fit's Jacobian, clustered over 0.15 s";
  j["parameters"] = mechanics_json(id.estimate);
  j["confidence"] = mechanics_json(id.half_width);
  j["fit"] = {{"rms_residual", id.rms_residual},
              {"rms_residual_unit", "counts"},
              {"samples_used", id.samples_used},
              {"segments", id.segments},
              {"iterations", id.iterations}};
  if (e.truth) {
    const plant_models::PlantParameters& p = e.truth->plant;
    const plant_models::TwoMassEigenfrequencies f = plant_models::two_mass_eigenfrequencies(p);
    j["simulated"] = {{"T_M", p.T_M},
                      {"T_L", p.T_L},
                      {"k_t", p.k_t},
                      {"delta_0", p.delta_0},
                      {"omega_0", f.omega_0},
                      {"omega_0L", f.omega_0L},
                      {"coulomb", e.truth->friction.coulomb},
                      {"stiction", e.truth->friction.stiction}};
  }
  return j;
}

}  // namespace

std::string source_text(const nlohmann::json& identification) {
  std::string source = identification["source"].get<std::string>();
  if (source != "sil" && source != "drive") {
    return source;
  }
  const std::string bus = identification["drive_bus"].get<std::string>();
  if (source == "drive") {
    return fmt::format("the drive on {}, its own axis", bus);
  }
  return bus == can::kInprocBus ? "the SIL" : fmt::format("the SIL, the drive on {}", bus);
}

nlohmann::json identification_json(const IdentifyOptions& o, const Experiment& e,
                                   const Identification& id) {
  if (const auto* two_mass = std::get_if<TwoMassIdentification>(&id)) {
    return two_mass_json(o, e, *two_mass);
  }
  return rigid_json(o, e, std::get<RigidIdentification>(id));
}

namespace {

// The plant file of the identified axis: the known plant with the identified mechanics and
// friction (stiction unknown: taken as the Coulomb friction).
plant_models::PlantParameters identified_plant(const Experiment& e, const RigidIdentification& id) {
  plant_models::PlantParameters p = e.drive.plant;
  p.kind = plant_models::PlantKind::Rigid;
  p.preset = "identified";
  p.T_m = id.estimate.T_m;
  p.defaults.coulomb = std::max(id.estimate.coulomb, 0.0);
  p.defaults.stiction = p.defaults.coulomb;
  p.defaults.viscous = std::max(id.estimate.viscous, 0.0);
  return p;
}

plant_models::PlantParameters identified_plant(const Experiment& e,
                                               const TwoMassIdentification& id) {
  plant_models::PlantParameters p = e.drive.plant;
  p.kind = plant_models::PlantKind::TwoMass;
  p.preset = "identified";
  p.T_M = id.estimate.T_M;
  p.T_L = id.estimate.T_L;
  p.k_t = id.estimate.k_t;
  p.delta_0 = id.estimate.delta_0;
  p.defaults.coulomb = std::max(id.estimate.coulomb, 0.0);
  p.defaults.stiction = p.defaults.coulomb;
  p.defaults.motor_coulomb = std::max(id.estimate.motor_coulomb, 0.0);
  p.defaults.motor_stiction = p.defaults.motor_coulomb;
  p.defaults.viscous = 0.0;
  return p;
}

std::string source_comment(const Experiment& e) {
  return fmt::format(
      "identified by slimo identify from {} (the electrical side and the encoder: plant {})",
      e.source, e.drive.plant.preset);
}

std::string plant_file_text(const Experiment& e, const TwoMassIdentification& id) {
  const TwoMassMechanics& h = id.half_width;
  return parameters::per_unit_plant_text(
      identified_plant(e, id),
      {source_comment(e),
       fmt::format("95 % intervals: T_M +-{:.3g} s, T_L +-{:.3g} s, k_t +-{:.3g}, delta_0 "
                   "+-{:.3g}, coulomb +-{:.3g}, motor coulomb +-{:.3g}",
                   h.T_M, h.T_L, h.k_t, h.delta_0, h.coulomb, h.motor_coulomb),
       fmt::format("resonance omega_0 = {:.6g} +-{:.3g} rad/s, antiresonance omega_0L = {:.6g} "
                   "+-{:.3g} rad/s; stiction not identified: taken as coulomb; no viscous term",
                   id.estimate.omega_0, h.omega_0, id.estimate.omega_0L, h.omega_0L)});
}

std::string plant_file_text(const Experiment& e, const RigidIdentification& id) {
  const plant_models::PlantParameters p = identified_plant(e, id);
  const RigidMechanics& h = id.half_width;
  return parameters::per_unit_plant_text(
      p, {source_comment(e),
          fmt::format("95 % intervals: T_m +-{:.3g} s, coulomb +-{:.3g}, viscous +-{:.3g}", h.T_m,
                      h.coulomb, h.viscous),
          fmt::format("resistant torque m_r = {:.6g} +-{:.3g} (a run's --torque, not the "
                      "plant's); stiction not identified: taken as coulomb",
                      id.estimate.resistant_torque, h.resistant_torque)});
}

}  // namespace

plant_models::PlantParameters identified_plant(const Experiment& e, const Identification& id) {
  return std::visit([&](const auto& found) { return identified_plant(e, found); }, id);
}

std::string plant_file_text(const Experiment& e, const Identification& id) {
  return std::visit([&](const auto& found) { return plant_file_text(e, found); }, id);
}

identification::IdentificationFigure identification_figure(const Experiment& e,
                                                           const Identification& id) {
  identification::IdentificationFigure f;
  if (const auto* two_mass = std::get_if<TwoMassIdentification>(&id)) {
    const TwoMassMechanics& m = two_mass->estimate;
    f.title = fmt::format(
        "slimo identify: the two-mass axis from {}, T_M = {:.4g} s, T_L = {:.4g} s, k_t = {:.4g}, "
        "delta_0 = {:.3g}",
        e.source, m.T_M, m.T_L, m.k_t, m.delta_0);
    f.model_motor = two_mass->model_motor_counts;
    f.model_load = two_mass->model_load_counts;
    f.motor_response = two_mass->motor_response;
    f.load_response = two_mass->load_response;
    return f;
  }
  const auto& rigid = std::get<RigidIdentification>(id);
  f.title = fmt::format("slimo identify: the rigid axis from {}, T_m = {:.4g} s", e.source,
                        rigid.estimate.T_m);
  f.model_motor = rigid.model_counts;
  return f;
}

nlohmann::json identification_in_si(nlohmann::json j, const plant_models::PlantParameters& p) {
  const plant_models::PerUnitBases b = plant_models::bases_of(p);
  // T_m = J Omega_n / M_n (5.13); a torque m = M / M_n; k_v per unit of speed (6.9.1).
  const struct {
    const char* key;
    const char* si;
    double factor;
  } kConversions[] = {
      {"T_m", "J_kg_m2", b.torque_Nm / b.speed_rad_s},
      {"T_M", "J_M_kg_m2", b.torque_Nm / b.speed_rad_s},
      {"T_L", "J_L_kg_m2", b.torque_Nm / b.speed_rad_s},
      {"k_t", "K_theta_Nm_per_rad", b.torque_Nm / b.position_rad},
      {"motor_coulomb", "motor_coulomb_Nm", b.torque_Nm},
      {"coulomb", "coulomb_Nm", b.torque_Nm},
      {"coulomb_forward", "coulomb_forward_Nm", b.torque_Nm},
      {"coulomb_backward", "coulomb_backward_Nm", b.torque_Nm},
      {"stiction", "stiction_Nm", b.torque_Nm},
      {"resistant_torque", "resistant_torque_Nm", b.torque_Nm},
      {"viscous", "viscous_Nm_s_per_rad", b.torque_Nm / b.speed_rad_s},
      {"travel", "travel_rad", b.position_rad},
      {"peak_current", "peak_current_A", b.current_A},
  };
  for (const char* group : {"parameters", "confidence", "simulated", "experiment"}) {
    if (!j.contains(group)) {
      continue;
    }
    nlohmann::json& g = j[group];
    for (const auto& c : kConversions) {
      if (g.contains(c.key)) {
        g[c.si] = g[c.key].get<double>() * c.factor;
        g.erase(c.key);
      }
    }
  }
  j["units"] = "si";
  return j;
}

void add_axis_flags(CLI::App& cmd, IdentifyOptions& o, const char* candump_help) {
  cmd.add_flag("--sil", o.sil, "run the experiment on the simulated axis --plant/--set say");
  add_plant_flags(cmd, o.plant, "rigid", o.set);
  cmd.add_option("--friction", o.friction,
                 "--sil: dry friction on the simulated axis, STATIC[,COULOMB] (per-unit or N m)");
  cmd.add_option("--torque", o.torque,
                 "--sil: a constant resistant torque on the simulated axis (per-unit or N m)")
      ->check(physical_check(plant_models::Quantity::Torque));
  cmd.add_option(
      "--experiment", o.experiment,
      "--sil or --bus: the experiment, a TOML [experiment] table (keys it leaves out: the "
      "default, 3 s of current steps of +-0.3; two-mass: 3 s of a PRBS of +-0.6)");
  cmd.add_option("--bus", o.bus,
                 "the bus to the drive. With --sil: inproc (its firmware in this process), or a "
                 "drive's own, which then runs the experiment against the simulated axis "
                 "(slcan:tcp:HOST:PORT: the image in QEMU; slcan:PATH[@BAUD], socketcan:IFACE, "
                 "udp:GROUP[:PORT]); the drive gets its parameter set first. Without --sil: the "
                 "drive runs the experiment on its own axis, with --params' set (downloaded) or "
                 "the one it holds")
      ->capture_default_str();
  cmd.add_flag("--no-current-sense", o.no_current_sense,
               "the fit emulates the analog loop from the streamed w_1 rather than take the "
               "board's measured current (IdentificationCurrent, the mean over each T_E): with "
               "--sil a simulated board without a current sense (the thesis' analog board); with "
               "a LOG or a drive, its current frames left aside");
  cmd.add_option("--candump", o.candump, candump_help);
  cmd.add_option("--kind", o.kind,
                 "the axis to identify: rigid or two-mass (default with --sil: the plant's "
                 "kind; required for a drive's axis or a LOG)")
      ->check(CLI::IsMember({"rigid", "two-mass"}));
  cmd.add_option("--params", o.params,
                 "the drive's parameter set (TOML): --sil runs it; --bus downloads it to the "
                 "drive (default: the set the drive holds); a LOG's drive ran it (default: the "
                 "log's own, else the design for --plant)");
  cmd.add_flag("--clear-faults", o.clear_faults,
               "--bus without --sil: clear a fault the drive latched before the run (said in the "
               "result); without it such a drive is refused, its fault named");
  cmd.add_option("--node", o.node, "the drive's node id")
      ->check(CLI::Range(1, 63))
      ->capture_default_str();
}

namespace {

// Replicas of the experiment the estimator's error is measured on: 40 give a half-width to
// about 11 % (a root mean square's relative error, 1 / sqrt(2 n)).
constexpr int kReplicas = 40;

// Each estimate's field, one list for the replicas' arithmetic.
std::array<double*, 6> fields_of(RigidMechanics& m) {
  return {
      &m.T_m, &m.viscous, &m.coulomb, &m.resistant_torque, &m.coulomb_forward, &m.coulomb_backward};
}
std::array<double*, 8> fields_of(TwoMassMechanics& m) {
  return {&m.T_M,     &m.T_L,           &m.k_t,     &m.delta_0,
          &m.coulomb, &m.motor_coulomb, &m.omega_0, &m.omega_0L};
}

// The identified axis the replicas run on.
identification::ReplicaAxis replica_axis(const Experiment& e, const RigidIdentification& id) {
  identification::ReplicaAxis axis;
  axis.plant = identified_plant(e, id);
  const plant_models::PlantFileDefaults& f = axis.plant.defaults;  // friction of no sign
  axis.friction = {f.viscous, f.coulomb, f.stiction};
  axis.resistant_torque = id.estimate.resistant_torque;
  return axis;
}
identification::ReplicaAxis replica_axis(const Experiment& e, const TwoMassIdentification& id) {
  identification::ReplicaAxis axis;
  axis.plant = identified_plant(e, id);
  axis.friction = {0.0, axis.plant.defaults.coulomb, axis.plant.defaults.stiction};
  axis.motor_friction = {0.0, axis.plant.defaults.motor_coulomb,
                         axis.plant.defaults.motor_stiction};
  return axis;
}

// What an identification of a replica should find: its axis.
RigidMechanics replica_truth(RigidMechanics m, const identification::Replica& r) {
  m.T_m = r.axis.plant.T_m;
  m.viscous = r.axis.friction.viscous;
  m.coulomb = r.axis.friction.coulomb;
  m.coulomb_forward = m.resistant_torque + m.coulomb;
  m.coulomb_backward = m.coulomb - m.resistant_torque;
  return m;
}
TwoMassMechanics replica_truth(TwoMassMechanics m, const identification::Replica& r) {
  m.T_M = r.axis.plant.T_M;
  m.T_L = r.axis.plant.T_L;
  m.coulomb = r.axis.friction.coulomb;
  m.motor_coulomb = r.axis.motor_friction.coulomb;
  const auto f = plant_models::two_mass_eigenfrequencies(r.axis.plant);
  m.omega_0 = f.omega_0;
  m.omega_0L = f.omega_0L;
  return m;
}

// A replica's estimate: the rigid fit as the axis' own; the two-mass fit started at the
// estimate (its grid search is the most of its time).
RigidMechanics replica_estimate(const Experiment& e, const RigidMechanics& /*near*/,
                                const identification::ExperimentRecord& r) {
  return identification::identify_rigid(e.drive, r).estimate;
}
TwoMassMechanics replica_estimate(const Experiment& e, const TwoMassMechanics& near,
                                  const identification::ExperimentRecord& r) {
  return identification::two_mass_estimate(e.drive, r, near);
}

// The warnings that say how well each parameter is known (a rigid axis' have their own).
std::vector<std::string> interval_warnings(const RigidIdentification& /*id*/) {
  return {};
}
std::vector<std::string> interval_warnings(const TwoMassIdentification& id) {
  return identification::precision_warnings(id);
}

// Each interval at least as wide as the estimator's error on replicas of the experiment
// (identification/experiment_replicas.hpp); a log that holds no experiment keeps the fit's
// intervals, and says so.
template <class Found>
void widen_by_replicas(const Experiment& e, Found& id) {
  if (!e.experiment) {
    id.warnings.push_back(
        "the log holds no experiment set (no IdentificationWrite frames): the intervals are the "
        "fit's alone, without the encoders' quantization fed back by the centring loop, which "
        "on random axes leaves them too narrow; record the download too");
    return;
  }
  constexpr std::size_t kFields = std::tuple_size_v<decltype(fields_of(id.estimate))>;
  std::array<std::vector<double>, kFields> errors;
  for (const auto& replica : identification::experiment_replicas(e.drive, replica_axis(e, id),
                                                                 *e.experiment, kReplicas)) {
    auto truth = replica_truth(id.estimate, replica);
    try {
      auto found = replica_estimate(e, id.estimate, replica.record);
      const auto got = fields_of(found), want = fields_of(truth);
      for (std::size_t q = 0; q < kFields; ++q) {
        errors[q].push_back(*got[q] - *want[q]);
      }
    } catch (const identification::IdentificationError&) {  // a replica the fit refuses
    }
  }
  if (const std::size_t used = errors[0].size(); 2 * used < static_cast<std::size_t>(kReplicas)) {
    id.warnings.push_back(fmt::format(
        "only {} of the experiment's {} replicas on the identified axis ran and could be "
        "identified (they left the window or the fit refused them): the intervals are mostly "
        "the fit's alone, and may be too narrow",
        used, kReplicas));
  }
  const std::vector<std::string> before = interval_warnings(id);
  const auto widths = fields_of(id.half_width);
  for (std::size_t q = 0; q < kFields; ++q) {
    *widths[q] = std::max(*widths[q], identification::replica_half_width(errors[q]));
  }
  // Said again for the intervals as they now are.
  for (const std::string& w : before) {
    std::erase(id.warnings, w);
  }
  const std::vector<std::string> after = interval_warnings(id);
  id.warnings.insert(id.warnings.begin(), after.begin(), after.end());
}

}  // namespace

ExitStatus identify_axis(std::string_view command, const IdentifyOptions& o, AxisKind kind,
                         Experiment& e, Identification& id) {
  try {
    e = run_experiment(o, kind);
  } catch (const ExperimentFailed& failed) {
    report_failure(command, kExitRunFailed, failed.what());
    return kExitRunFailed;
  }
  try {
    if (kind == AxisKind::TwoMass) {
      TwoMassIdentification two_mass = identification::identify_two_mass(e.drive, e.record);
      widen_by_replicas(e, two_mass);
      id = std::move(two_mass);
    } else {
      RigidIdentification rigid = identification::identify_rigid(e.drive, e.record);
      widen_by_replicas(e, rigid);
      id = std::move(rigid);
    }
  } catch (const identification::IdentificationError& error) {
    report_failure(command, kExitNotIdentified, error.what());
    return kExitNotIdentified;
  }
  return kExitOk;
}

}  // namespace slimo::cli
