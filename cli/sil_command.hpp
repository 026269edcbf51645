// `slimo sil`: the firmware in lockstep with the plant and the emulated analog current loop.
#pragma once

#include <CLI/CLI.hpp>

namespace slimo::cli {

void add_sil_command(CLI::App& app, int& exit_code);

}  // namespace slimo::cli
