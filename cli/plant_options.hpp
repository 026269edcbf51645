// The plant flags shared by the commands: --plant NAME|FILE.toml and --set NAME=VALUE.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "plant_models/plant_parameters.hpp"

namespace slimo::cli {

// Registers --plant (into `plant`, shown with its default) and --set (as text, for
// parse_plant_set).
void add_plant_flags(CLI::App& command, std::optional<std::string>& plant,
                     const std::string& default_plant, std::vector<std::string>& set);

// --set NAME=VALUE flags as pairs; throws std::runtime_error naming the bad one.
[[nodiscard]] std::vector<std::pair<std::string, double>> parse_plant_set(
    const std::vector<std::string>& set);

// The preset or plant file `plant` with the `set` values over it. Throws std::runtime_error
// with a clear sentence (unknown preset, unknown parameter, value out of range ...).
[[nodiscard]] plant_models::PlantParameters build_plant(
    const std::string& plant, const std::vector<std::pair<std::string, double>>& set);

// The `set` values over p, in order; throws std::runtime_error as build_plant does.
void apply_plant_set(plant_models::PlantParameters& p,
                     const std::vector<std::pair<std::string, double>>& set);

}  // namespace slimo::cli
