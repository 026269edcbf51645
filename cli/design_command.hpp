// `slimo design`: from a plant and a pole choice to the controller's parameter set.
#pragma once

#include <CLI/CLI.hpp>

namespace slimo::cli {

// Registers the subcommand; the callback runs the design and sets the exit code.
void add_design_command(CLI::App& app, int& exit_code);

}  // namespace slimo::cli
