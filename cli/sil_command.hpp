// `slimo sil`, `plant` and `pil`: the firmware in lockstep with the plant and the emulated
// analog current loop, in-process, over a bus, or as the image in QEMU.
#pragma once

#include <functional>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli/simulation_options.hpp"
#include "parameters/parameter_file.hpp"
#include "sil/hybrid_simulation.hpp"

namespace slimo::cli {

void add_sil_command(CLI::App& app, int& exit_code);
// The same command for a caller in this process (the Python module): each trace row of the
// run also goes to `sink`.
void add_sil_command(CLI::App& app, int& exit_code, TraceSink sink);
// `slimo plant`: the plant side of a run on a bus, with a `slimo controller` elsewhere.
void add_plant_command(CLI::App& app, int& exit_code);
// `slimo pil`: the firmware image on the emulated Cortex-M4F over SLCAN.
void add_pil_command(CLI::App& app, int& exit_code);

// The duration of a run of set p with this first set point when none is given: 0.2 s for a
// speed structure, else the travel at the speed limit plus 0.5 s to settle.
[[nodiscard]] double default_duration(const parameters::ParameterFile& p, double step);

// Changes a run's setup (the axis and the drive slimo sil would run) before it runs.
using AxisChange = std::function<void(sil::HybridSetup&)>;

// A run on the axis `o` describes as `slimo sil` would build it (the plant, --set, the
// friction and torque, the set designed or --params), its setup then changed by `change`
// (an identification experiment, another parameter set, other set points), with o's
// --candump, over `bus`: inproc (the drive's firmware in this process), or the bus of a drive
// that runs elsewhere (slcan:tcp:HOST:PORT for the image in QEMU, a board on a serial line,
// socketcan:IFACE, udp:GROUP[:PORT]), whose set is then always written first; `download`:
// the drive's set is written over the bus first, as to a bare board. `extra` gets the bus'
// figures. Throws std::runtime_error for bad options (and what `change` throws).
[[nodiscard]] sil::SimulationResult run_on_axis(std::string_view command,
                                                const SimulationOptions& o,
                                                const AxisChange& change, bool download,
                                                nlohmann::json& extra, const std::string& bus);

// A run as `slimo sil` would build it from `o`, built but not run: its setup with the firmware
// called directly (no link, no progress line, no files), and the parameter set it runs.
struct PreparedRun {
  sil::HybridSetup setup;
  parameters::ParameterFile set;
  std::string mode;             // --mode's name
  std::string units;            // --units: "pu" or "si"
  bool duration_given = false;  // else the duration follows the step (default_duration)
};
// Throws std::runtime_error for bad options, a continuous mode among them.
[[nodiscard]] PreparedRun prepare_run(std::string_view command, const SimulationOptions& o);

}  // namespace slimo::cli
