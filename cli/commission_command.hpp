// `slimo commission`: identify the axis, design its controller by the thesis' rules from the
// identified plant, download the parameter set over the bus, make a verification step and
// report the identified parameters, the gains, the predicted and measured step, and the
// verdict.
#pragma once

#include <CLI/CLI.hpp>

namespace slimo::cli {

void add_commission_command(CLI::App& app, int& exit_code);

}  // namespace slimo::cli
