// `slimo sweep`: closed-loop pole loci over a grid of one plant parameter and/or one gain's
// scale, the design held fixed (thesis 6.11, 6.13); shards and their merge.
#pragma once

#include <CLI/CLI.hpp>

namespace slimo::cli {

// Registers the subcommand; the callback runs the sweep (or the merge) and sets the exit code.
void add_sweep_command(CLI::App& app, int& exit_code);

}  // namespace slimo::cli
