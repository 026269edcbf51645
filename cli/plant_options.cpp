#include "cli/plant_options.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "cli/numbers.hpp"
#include "parameters/plant_file.hpp"
#include "plant_models/datasheet_motor.hpp"

namespace slimo::cli {

void add_plant_flags(CLI::App& command, std::optional<std::string>& plant,
                     const std::string& default_plant, std::vector<std::string>& set) {
  command
      .add_option("--plant", plant,
                  "plant preset (rigid, two-mass, maxon-f2260-881), or a datasheet or state-space "
                  "TOML file")
      ->default_str(default_plant);
  command.add_option("--set", set, "override a plant parameter, NAME=VALUE (repeatable)");
}

std::vector<std::pair<std::string, double>> parse_plant_set(const std::vector<std::string>& set) {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& text : set) {
    out.push_back(parse_assignment(text, "--set", "NAME=VALUE"));
  }
  return out;
}

plant_models::PlantParameters build_plant(const std::string& plant,
                                          const std::vector<std::pair<std::string, double>>& set) {
  std::optional<plant_models::PlantParameters> p = plant_models::preset(plant);
  if (!p && plant.ends_with(".toml")) {
    p = parameters::read_plant_file(plant);
  }
  if (!p) {
    std::string names;
    for (const auto n : plant_models::preset_names()) {
      names += names.empty() ? "" : ", ";
      names += n;
    }
    throw std::runtime_error(
        fmt::format("unknown plant '{}' (presets: {}; or a datasheet or state-space .toml file)",
                    plant, names));
  }
  apply_plant_set(*p, set);
  return *p;
}

void apply_plant_set(plant_models::PlantParameters& p,
                     const std::vector<std::pair<std::string, double>>& set) {
  for (const auto& [name, value] : set) {
    if (const auto problem = plant_models::set_parameter(p, name, value)) {
      throw std::runtime_error(*problem);
    }
  }
}

}  // namespace slimo::cli
