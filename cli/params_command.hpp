// `slimo params FILE.toml [--out FILE.bin] [--json]`: converts a TOML parameter set to the
// binary set the firmware runs, validates it with the firmware's own rules and reports it.
#pragma once

#include <CLI/CLI.hpp>

namespace slimo::cli {

void add_params_command(CLI::App& app, int& exit_code);

}  // namespace slimo::cli
