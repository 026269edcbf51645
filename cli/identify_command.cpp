#include "cli/identify_command.hpp"
#include "cli/command_errors.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "can/log_decoder.hpp"
#include "cli/design_options.hpp"
#include "cli/plant_options.hpp"
#include "cli/sil_command.hpp"
#include "cli/simulation_options.hpp"
#include "identification/experiment_record.hpp"
#include "identification/identification_plot.hpp"
#include "identification/logged_experiment.hpp"
#include "identification/rigid_identification.hpp"
#include "io/output_file.hpp"
#include "io/output_paths.hpp"
#include "parameters/experiment_file.hpp"
#include "parameters/firmware_parameters.hpp"
#include "parameters/parameter_file.hpp"
#include "parameters/plant_file.hpp"
#include "plant_models/per_unit_bases.hpp"

namespace slimo::cli {

namespace {

using identification::RigidIdentification;
using identification::RigidMechanics;

struct IdentifyOptions {
  std::string log;  // a candump log of the experiment; empty with --sil
  bool sil = false;
  std::optional<std::string> plant;
  std::vector<std::string> set;
  std::string friction, torque, kind, experiment, candump, out, plot, params;
  int node = 1;
  bool json = false;
};

// An experiment that ended in a fault or was aborted: a verdict (exit 3), not bad input.
class ExperimentFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What an identification starts from: the drive that ran the experiment and what it measured.
struct Experiment {
  identification::KnownDrive drive;
  identification::ExperimentRecord record;
  std::string source;                   // "the SIL" or the log's path
  std::optional<nlohmann::json> truth;  // --sil: the simulated axis
  std::vector<std::string> warnings;
};

// The plant the drive's known side comes from: --params' or --plant/--set's.
plant_models::PlantParameters known_plant(const IdentifyOptions& o) {
  return o.params.empty() ? build_plant(o.plant.value_or("rigid"), parse_plant_set(o.set))
                          : parameters::read_parameter_file(o.params).plant;
}

// The axis to identify: --kind, else the plant's kind. The one kind identified so far is the
// rigid one (a two-mass axis as its rigid equivalent with --kind rigid, T_m = T_M + T_L).
void check_kind(const IdentifyOptions& o, const plant_models::PlantParameters& plant) {
  const std::string kind = o.kind.empty() ? std::string(name_of(plant.kind)) : o.kind;
  if (kind == "rigid") {
    return;
  }
  if (kind == "two-mass") {
    throw std::runtime_error(fmt::format(
        "{}: the two-mass identification (resonance, k_t, delta_0) is not built yet; slimo "
        "identifies the rigid mechanics (--kind rigid: a two-mass axis as its rigid "
        "equivalent)",
        o.kind.empty() ? fmt::format("--plant {} is a two-mass axis", plant.preset)
                       : std::string("--kind two-mass")));
  }
  throw std::runtime_error(
      fmt::format("--plant {}: a {} plant has no mechanics to identify", plant.preset, kind));
}

// Refuses a line that names no source, or both, and flags that belong to the other source.
void check_sources(const IdentifyOptions& o) {
  if (o.sil == !o.log.empty()) {
    throw std::runtime_error(
        o.sil ? "give either --sil or a LOG, not both"
              : "name the experiment's data: --sil (run it on a simulated axis) or a candump LOG");
  }
  if (o.log.empty()) {
    return;
  }
  if (o.kind.empty()) {
    throw std::runtime_error(
        "a LOG does not say which axis it is: give --kind rigid (or two-mass)");
  }
  for (const auto& [flag, value] :
       {std::pair{"--friction", o.friction}, std::pair{"--torque", o.torque},
        std::pair{"--experiment", o.experiment}, std::pair{"--candump", o.candump}}) {
    if (!value.empty()) {
      throw std::runtime_error(fmt::format(
          "{} describes the simulated run (--sil); a LOG's experiment ran already", flag));
    }
  }
}

void check_paths(const IdentifyOptions& o) {
  std::vector<io::NamedPath> paths = {{"LOG", o.log},         {"--experiment", o.experiment},
                                      {"--params", o.params}, {"--candump", o.candump},
                                      {"--out", o.out},       {"--plant", o.plant.value_or("")}};
  if (!o.plot.empty()) {
    const auto plot = identification::identification_plot_files(o.plot);
    paths.insert(paths.end(), plot.begin(), plot.end());
  }
  io::check_distinct(paths);
}

parameters::ExperimentFile experiment_of(const IdentifyOptions& o) {
  const firmware::IdentificationSet defaults = identification::rigid_experiment();
  if (o.experiment.empty()) {
    return {defaults, "", {}};
  }
  return parameters::read_experiment_file(o.experiment, defaults);
}

nlohmann::json mechanics_json(const RigidMechanics& m) {
  return {{"T_m", m.T_m},
          {"coulomb", m.coulomb},
          {"coulomb_forward", m.coulomb_forward},
          {"coulomb_backward", m.coulomb_backward},
          {"viscous", m.viscous},
          {"resistant_torque", m.resistant_torque}};
}

// The first fault of a run that ended in one, said with what to change.
std::string experiment_failure(const sil::SimulationResult& r) {
  if (r.abort_time) {
    return fmt::format("the experiment was aborted at t = {:.4g} s: {}", *r.abort_time,
                       r.abort_reason);
  }
  const auto& f = r.faults.front();
  const std::string change =
      f.code == firmware::FaultCode::IdentificationTravel
          ? ": the axis left its window; widen the experiment's travel, or lower its amplitude "
            "or raise k_p"
      : f.code == firmware::FaultCode::IdentificationSpeed
          ? ": the axis ran faster than the speed limit; lower the amplitude or the period, or "
            "raise k_d"
          : "";
  return fmt::format("the drive faulted at t = {:.4g} s with {} ({}){}", f.t, name_of(f.code),
                     static_cast<int>(f.code), change);
}

Experiment sil_experiment(const IdentifyOptions& o) {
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
  IdentificationRun run;
  const sil::SimulationResult r = run_identification_experiment(so, experiment_of(o), run);
  if (r.abort_time || !r.faults.empty()) {
    throw ExperimentFailed(experiment_failure(r));
  }
  Experiment e;
  e.drive = {run.plant, run.parameters};
  e.record = identification::record_of(r.identification, static_cast<double>(run.parameters.T_E));
  e.source = "the SIL";
  e.truth = nlohmann::json{{"T_m", run.plant.T_m},
                           {"coulomb", run.friction.coulomb},
                           {"stiction", run.friction.stiction},
                           {"viscous", run.friction.viscous},
                           {"resistant_torque", run.resistant_torque}};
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
  d.plant = plant.preset;
  d.speed_limit = "fixed";
  const design::DesignRequest request = [&] {
    design::DesignRequest r = design_request(d);
    r.plant = plant;
    return r;
  }();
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
          {"peak_current", peak / k_i}};
}

// The plant file of the identified axis: the known plant with the identified mechanics and
// friction (stiction unknown: taken as the Coulomb friction).
std::string plant_file_text(const Experiment& e, const RigidIdentification& id) {
  plant_models::PlantParameters p = e.drive.plant;
  p.kind = plant_models::PlantKind::Rigid;
  p.preset = "identified";
  p.T_m = id.estimate.T_m;
  p.defaults.coulomb = std::max(id.estimate.coulomb, 0.0);
  p.defaults.stiction = p.defaults.coulomb;
  p.defaults.viscous = std::max(id.estimate.viscous, 0.0);
  const RigidMechanics& h = id.half_width;
  return parameters::per_unit_plant_text(
      p, {fmt::format("identified by slimo identify from {} (the electrical side and the "
                      "encoder: plant {})",
                      e.source, e.drive.plant.preset),
          fmt::format("95 % intervals: T_m +-{:.3g} s, coulomb +-{:.3g}, viscous +-{:.3g}", h.T_m,
                      h.coulomb, h.viscous),
          fmt::format("resistant torque m_r = {:.6g} +-{:.3g} (a run's --torque, not the "
                      "plant's); stiction not identified: taken as coulomb",
                      id.estimate.resistant_torque, h.resistant_torque)});
}

std::string identification_text(const nlohmann::json& j) {
  const auto& p = j["parameters"];
  const auto& h = j["confidence"];
  const auto row = [&](const char* name, const char* label, const char* unit) {
    return fmt::format("  {:<18} {:<12.6g} +- {:.3g}{}\n", label, p[name].get<double>(),
                       h[name].get<double>(), unit);
  };
  const std::string source = j["source"].get<std::string>();
  std::string text = fmt::format("slimo identify: {} axis from {} ({:.6g} s, {} samples)\n",
                                 j["kind"].get<std::string>(), source == "sil" ? "the SIL" : source,
                                 j["experiment"]["duration_s"].get<double>(),
                                 j["experiment"]["samples"].get<std::size_t>());
  text += row("T_m", "T_m", " s") + row("coulomb", "coulomb", "") +
          row("coulomb_forward", "  forward", "") + row("coulomb_backward", "  backward", "") +
          row("resistant_torque", "resistant torque", "") + row("viscous", "viscous", "");
  const auto& fit = j["fit"];
  text += fmt::format(
      "  fit                rms {:.3g} counts over {} samples, runs {} forward, "
      "{} backward, {} left out\n",
      fit["rms_residual"].get<double>(), fit["samples_used"].get<std::size_t>(),
      fit["runs_forward"].get<int>(), fit["runs_backward"].get<int>(),
      fit["runs_left_out"].get<int>());
  if (j.contains("simulated")) {
    const auto& s = j["simulated"];
    text += fmt::format(
        "  simulated axis     T_m {:.6g} s, coulomb {:.6g}, viscous {:.6g}, "
        "resistant torque {:.6g}\n",
        s["T_m"].get<double>(), s["coulomb"].get<double>(), s["viscous"].get<double>(),
        s["resistant_torque"].get<double>());
  }
  for (const auto& w : j["warnings"]) {
    text += fmt::format("  warning: {}\n", w.get<std::string>());
  }
  if (!j["plant_file"].is_null()) {
    text += fmt::format("  plant file         {} (slimo design --plant {})\n",
                        j["plant_file"].get<std::string>(), j["plant_file"].get<std::string>());
  }
  return text;
}

int identify(const IdentifyOptions& o) {
  check_sources(o);
  check_paths(o);
  check_kind(o, known_plant(o));
  Experiment e;
  RigidIdentification id;
  try {
    e = o.sil ? sil_experiment(o) : log_experiment(o);
  } catch (const ExperimentFailed& failed) {
    report_failure("identify", kExitRunFailed, failed.what());
    return kExitRunFailed;
  }
  try {
    id = identification::identify_rigid(e.drive, e.record);
  } catch (const identification::IdentificationError& error) {
    report_failure("identify", kExitNotIdentified, error.what());
    return kExitNotIdentified;
  }
  nlohmann::json j;
  j["kind"] = "rigid";
  j["source"] = o.sil ? "sil" : o.log;
  j["plant"] = e.drive.plant.preset;
  j["method"] =
      "equation error on the runs of motion (the equation of motion integrated twice, each "
      "run's start projected out); 95 % intervals by the jackknife over the runs";
  j["parameters"] = mechanics_json(id.estimate);
  j["confidence"] = mechanics_json(id.half_width);
  j["viscous_determined"] = id.viscous_determined;
  j["experiment"] = experiment_json(e);
  j["fit"] = {{"rms_residual", id.rms_residual},   {"rms_residual_unit", "counts"},
              {"samples_used", id.samples_used},   {"runs_forward", id.runs_forward},
              {"runs_backward", id.runs_backward}, {"runs_left_out", id.runs_left_out}};
  std::vector<std::string> warnings = e.warnings;
  warnings.insert(warnings.end(), id.warnings.begin(), id.warnings.end());
  j["warnings"] = warnings;
  if (e.truth) {
    j["simulated"] = *e.truth;
  }
  j["plant_file"] = o.out.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.out);
  if (!o.out.empty()) {
    io::write_file(o.out, plant_file_text(e, id));
  }
  if (!o.plot.empty()) {
    identification::write_identification_plot(
        o.plot, e.record, id.model_counts,
        fmt::format("slimo identify: the rigid axis from {}, T_m = {:.4g} s", e.source,
                    id.estimate.T_m));
  }
  std::cout << (o.json ? j.dump(2) + "\n" : identification_text(j));
  return kExitOk;
}

}  // namespace

void add_identify_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<IdentifyOptions>();
  CLI::App* cmd = app.add_subcommand(
      "identify",
      "identify the axis' mechanics from an experiment the drive runs on it: in the SIL "
      "(--sil), or from a candump LOG of one; JSON, a plant file for slimo design --plant, a "
      "plot");
  cmd->footer(
      "The drive runs the experiment in its IDENTIFYING state (current steps held near the "
      "start by a centring loop; docs/identification.md) and streams its encoder counts and "
      "w_1 at every T_E; the identification sees only that. Per-unit on the plant's bases.\n"
      "Exit status: 0 identified; 2 bad input (a flag, file, log) or a failed write; 3 the "
      "experiment faulted (the axis left its window or its speed limit); 5 the data do not "
      "determine the plant (too little motion, too few runs in a direction), with what to "
      "change.");
  cmd->add_option("LOG", o->log, "a candump log of the experiment (a bench's; --kind required)");
  cmd->add_flag("--sil", o->sil, "run the experiment on the simulated axis --plant/--set say");
  add_plant_flags(*cmd, o->plant, "rigid", o->set);
  cmd->add_option("--kind", o->kind, "the axis to identify: rigid (two-mass: not yet)")
      ->check(CLI::IsMember({"rigid", "two-mass"}));
  cmd->add_option("--friction", o->friction,
                  "--sil: dry friction on the simulated axis, STATIC[,COULOMB] (per-unit or N m)");
  cmd->add_option("--torque", o->torque,
                  "--sil: a constant resistant torque on the simulated axis (per-unit or N m)")
      ->check(physical_check(plant_models::Quantity::Torque));
  cmd->add_option("--experiment", o->experiment,
                  "--sil: the experiment, a TOML [experiment] table (keys it leaves out: the "
                  "default, 3 s of current steps of +-0.3)");
  cmd->add_option("--candump", o->candump, "--sil: record the bus traffic as a candump log");
  cmd->add_option("--params", o->params,
                  "the drive's parameter set (TOML): --sil runs it; a LOG's drive ran it "
                  "(default: the log's own, else the design for --plant)");
  cmd->add_option("--node", o->node, "the drive's node id")
      ->check(CLI::Range(1, 63))
      ->capture_default_str();
  cmd->add_option("--out", o->out, "write the identified plant as a plant file (TOML)");
  cmd->add_option("--plot", o->plot,
                  "render the measured counts against the model's with gnuplot (FILE.png, .svg, "
                  ".pdf; no extension: both .png and .svg)");
  cmd->add_flag("--json", o->json, "print the result as JSON");
  cmd->callback(
      [o, &exit_code] { exit_code = report_errors("identify", [&] { return identify(*o); }); });
}

}  // namespace slimo::cli
