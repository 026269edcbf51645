// `slimo sil`, `plant` and `pil`: the firmware in lockstep with the plant and the emulated
// analog current loop, in-process, over a bus, or as the image in QEMU.
#pragma once

#include <CLI/CLI.hpp>

#include "cli/simulation_options.hpp"

namespace slimo::cli {

void add_sil_command(CLI::App& app, int& exit_code);
// The same command for a caller in this process (the Python module): each trace row of the
// run also goes to `sink`.
void add_sil_command(CLI::App& app, int& exit_code, TraceSink sink);
// `slimo plant`: the plant side of a run on a bus, with a `slimo controller` elsewhere.
void add_plant_command(CLI::App& app, int& exit_code);
// `slimo pil`: the firmware image on the emulated Cortex-M4F over SLCAN.
void add_pil_command(CLI::App& app, int& exit_code);

}  // namespace slimo::cli
