// `slimo decode LOG [--node N | --dbc FILE...] [--csv | --json] [--out FILE]`: every frame of a
// candump log decoded, with its message, sender, signals, physical values and units, by the
// built-in definitions or by DBC files; exit 1 when frames are unknown or lines rejected.
#pragma once

#include <CLI/CLI.hpp>

namespace slimo::cli {

void add_decode_command(CLI::App& app, int& exit_code);

}  // namespace slimo::cli
