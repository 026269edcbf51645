// The plant flags shared by the commands: --plant NAME|FILE.toml and --set NAME=VALUE.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "plant_models/plant_parameters.hpp"

namespace slimo::cli {

struct PlantOptions {
  std::string plant = "rigid";
  std::vector<std::string> overrides;  // NAME=VALUE

  void add_to(CLI::App& command);
  // Throws std::runtime_error with a clear sentence (unknown preset, bad NAME=VALUE ...).
  [[nodiscard]] plant_models::PlantParameters build() const;
};

// Parses a finite number or throws std::runtime_error naming `what`.
[[nodiscard]] double parse_number(const std::string& text, const std::string& what);

}  // namespace slimo::cli
