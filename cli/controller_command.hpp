// `slimo controller --bus B --params FILE [--node N] [--dac-bits B] [--dac-full-scale F]`:
// the firmware on the host HAL as a CAN node, until SIGINT or SIGTERM. The parameter file is
// the TOML set (slimo design --params-out) or the binary one (slimo params --out).
#pragma once

#include <CLI/CLI.hpp>

namespace slimo::cli {

void add_controller_command(CLI::App& app, int& exit_code);

}  // namespace slimo::cli
