// `slimo completion bash`: a bash completion script for every command, subcommand and flag,
// made from the commands' own definitions (so that it never lags behind them):
//   source <(slimo completion bash)
#pragma once

#include <CLI/CLI.hpp>

namespace slimo::cli {

void add_completion_command(CLI::App& app, int& exit_code);

}  // namespace slimo::cli
