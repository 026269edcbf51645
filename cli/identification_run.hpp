// The identification of an axis as `slimo identify` and `slimo commission` run it: the
// experiment on the simulated axis (--sil) or from a candump log, what the drive was, and the
// result as JSON and as the identified plant.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "can/bus_factory.hpp"
#include "cli/command_errors.hpp"
#include "cli/simulation_options.hpp"
#include "identification/experiment_record.hpp"
#include "identification/identification_plot.hpp"
#include "identification/rigid_identification.hpp"
#include "identification/two_mass_identification.hpp"
#include "parameters/experiment_file.hpp"
#include "plant_models/dry_friction.hpp"
#include "plant_models/plant_parameters.hpp"
#include "sil/simulation_types.hpp"

namespace slimo::cli {

// The flags that say which axis, which experiment and which data.
struct IdentifyOptions {
  std::string log;  // a candump log of the experiment; empty with --sil
  bool sil = false;
  std::optional<std::string> plant;
  std::vector<std::string> set;
  std::string friction, torque, kind, experiment, candump, out, plot, params;
  int node = 1;
  bool json = false;
  bool clear_faults = false;      // a drive's own axis: clear a fault it latched before
  bool no_current_sense = false;  // --sil: the simulated board does not measure its current
  std::string units = "pu";
  std::string bus = can::kInprocBus;  // --sil: the drive's bus (inproc: its firmware here)
};

// An experiment or a run that ended in a fault or was aborted: a verdict (exit 3), not bad
// input.
class ExperimentFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The simulated axis (--sil): what the identification should find.
struct SimulatedAxis {
  plant_models::PlantParameters plant;
  plant_models::Friction friction;
  double resistant_torque = 0.0;  // the last load step's (per-unit)
};

enum class AxisKind { Rigid, TwoMass };

// What the identification found: the rigid mechanics or the two-mass axis'.
using Identification =
    std::variant<identification::RigidIdentification, identification::TwoMassIdentification>;

// What an identification starts from: the drive that ran the experiment and what it measured.
struct Experiment {
  identification::KnownDrive drive;
  identification::ExperimentRecord record;
  std::string source;                  // "the SIL" or the log's path
  std::optional<SimulatedAxis> truth;  // --sil
  std::vector<std::string> warnings;
  // The experiment the drive ran (a log: the one it was given, if the log holds it).
  std::optional<firmware::IdentificationSet> experiment;
};

// The flags of the axis and its experiment: --sil, --plant, --set, --friction, --torque,
// --experiment, --bus, --candump (its help `candump_help`).
void add_axis_flags(CLI::App& cmd, IdentifyOptions& o, const char* candump_help);

// The plant the drive's known side comes from: --params' or --plant/--set's.
[[nodiscard]] plant_models::PlantParameters known_plant(const IdentifyOptions& o);
// The axis to identify: --kind, else the plant's kind; refuses a plant with no mechanics.
[[nodiscard]] AxisKind axis_kind(const IdentifyOptions& o,
                                 const plant_models::PlantParameters& plant);
// Refuses a line that names no source, or both, and flags that belong to the other source.
void check_sources(const IdentifyOptions& o);

// The run options of the simulated axis (what `slimo sil` would take for it).
[[nodiscard]] SimulationOptions axis_options(const IdentifyOptions& o);
// A fault's name and code, with what to change for the experiment's own faults.
[[nodiscard]] std::string fault_text(firmware::FaultCode code);
// The first fault of a run that ended in one (or its abort), said with what to change.
[[nodiscard]] std::string experiment_failure(const sil::SimulationResult& r);

// The experiment the drive runs for the axis kind: --experiment's, else the kind's default.
[[nodiscard]] parameters::ExperimentFile experiment_of(const IdentifyOptions& o, AxisKind kind);
// Whether the experiment runs on a drive's own axis (--bus B, neither --sil nor a LOG).
[[nodiscard]] bool on_drive(const IdentifyOptions& o);

// The experiment for the axis kind on the simulated axis, on a drive's axis or from the log; throws
// ExperimentFailed for one that faulted, std::runtime_error for bad input.
[[nodiscard]] Experiment run_experiment(const IdentifyOptions& o, AxisKind kind);

// The experiment and the identification of the axis' mechanics from it, into e and id; a
// verdict is reported for `command` and returned: kExitRunFailed for an experiment that
// faulted, kExitNotIdentified for data that do not determine the plant; else kExitOk.
[[nodiscard]] ExitStatus identify_axis(std::string_view command, const IdentifyOptions& o,
                                       AxisKind kind, Experiment& e, Identification& id);

// The result as `slimo identify --json` gives it (docs/identification.md).
[[nodiscard]] nlohmann::json identification_json(const IdentifyOptions& o, const Experiment& e,
                                                 const Identification& id);
// Where identification_json()'s data came from, in words: the log, or the SIL with the drive
// in this process or on a bus.
[[nodiscard]] std::string source_text(const nlohmann::json& identification);
// identification_json() in SI on the plant's bases (--units si): the time constants as
// inertias [kg m^2] (T = J Omega_n / M_n, 5.13, 6.19), k_t as K_theta [N m/rad] (6.21), torques
// in N m, k_v in N m s/rad, the travel in rad, the peak current in A; "units": "si".
[[nodiscard]] nlohmann::json identification_in_si(nlohmann::json j,
                                                  const plant_models::PlantParameters& p);
// The known plant with the identified mechanics and friction (stiction: the Coulomb friction).
[[nodiscard]] plant_models::PlantParameters identified_plant(const Experiment& e,
                                                             const Identification& id);
// identified_plant() as a plant file, with where it comes from and its intervals.
[[nodiscard]] std::string plant_file_text(const Experiment& e, const Identification& id);
// The figure --plot draws of it.
[[nodiscard]] identification::IdentificationFigure identification_figure(const Experiment& e,
                                                                         const Identification& id);

}  // namespace slimo::cli
