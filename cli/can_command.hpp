// `slimo can …`: the CAN protocol's tools.
//   slimo can dbc [--node N]        prints the DBC of the protocol for the drive at node N
//   slimo can tables FILE.toml      prints the firmware tables generated from the definition
#pragma once

#include <CLI/CLI.hpp>

namespace slimo::cli {

void add_can_command(CLI::App& app, int& exit_code);

}  // namespace slimo::cli
