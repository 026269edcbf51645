// `slimo campaign`: one controller, many SIL runs on perturbed plants (grids and Monte Carlo
// draws), on every core or in shards for a cluster (thesis 6.11.1: the plant is not the one
// designed for).
#pragma once

#include <CLI/CLI.hpp>

namespace slimo::cli {

void add_campaign_command(CLI::App& app, int& exit_code);

}  // namespace slimo::cli
