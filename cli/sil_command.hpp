// `slimo sil`, `plant` and `pil`: the firmware in lockstep with the plant and the emulated
// analog current loop, in-process, over a bus, or as the image in QEMU.
#pragma once

#include <CLI/CLI.hpp>

#include "cli/simulation_options.hpp"
#include "parameters/experiment_file.hpp"
#include "plant_models/dry_friction.hpp"
#include "sil/simulation_types.hpp"

namespace slimo::cli {

void add_sil_command(CLI::App& app, int& exit_code);
// The same command for a caller in this process (the Python module): each trace row of the
// run also goes to `sink`.
void add_sil_command(CLI::App& app, int& exit_code, TraceSink sink);
// `slimo plant`: the plant side of a run on a bus, with a `slimo controller` elsewhere.
void add_plant_command(CLI::App& app, int& exit_code);
// `slimo pil`: the firmware image on the emulated Cortex-M4F over SLCAN.
void add_pil_command(CLI::App& app, int& exit_code);

// What the drive and the axis of an identification experiment were (the SIL's truth).
struct IdentificationRun {
  plant_models::PlantParameters plant;
  firmware::ParameterSet parameters{};
  plant_models::Friction friction;
  double resistant_torque = 0.0;  // the last load step's (per-unit)
};

// `slimo identify --sil`: the experiment run on the axis `o` describes as `slimo sil` would
// (the plant, --set, the friction and torque, the in-process bus and its --candump), the
// drive IDENTIFYING from t = 0. Throws std::runtime_error for bad options and for an
// experiment the drive refuses (naming its key).
[[nodiscard]] sil::SimulationResult run_identification_experiment(
    const SimulationOptions& o, const parameters::ExperimentFile& experiment,
    IdentificationRun& out);

}  // namespace slimo::cli
