// `slimo identify`: the plant's mechanics from an identification experiment the drive ran on
// its own axis, in the SIL (--sil) or recorded on a bench (a candump log); JSON, a plant file
// for `slimo design --plant FILE` and a plot of the measured against the model's response.
#pragma once

#include <CLI/CLI.hpp>

namespace slimo::cli {

void add_identify_command(CLI::App& app, int& exit_code);

}  // namespace slimo::cli
