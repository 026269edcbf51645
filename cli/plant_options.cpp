#include "cli/plant_options.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "plant_models/datasheet_motor.hpp"
#include "parameters/plant_file.hpp"

namespace slimo::cli {

double parse_number(const std::string& text, const std::string& what) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(v)) {
    throw std::runtime_error(fmt::format("{}: '{}' is not a finite number", what, text));
  }
  return v;
}

void PlantOptions::add_to(CLI::App& command) {
  command
      .add_option("--plant", plant,
                  "plant preset (rigid, two-mass, maxon-f2260-881), or a datasheet or state-space "
                  "TOML file")
      ->capture_default_str();
  command.add_option("--set", overrides, "override a plant parameter, NAME=VALUE (repeatable)");
}

plant_models::PlantParameters PlantOptions::build() const {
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
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw std::runtime_error(fmt::format("--set '{}': write NAME=VALUE", o));
    }
    const std::string name = o.substr(0, eq);
    const double value = parse_number(o.substr(eq + 1), "--set " + name);
    if (const auto problem = plant_models::set_parameter(*p, name, value)) {
      throw std::runtime_error(*problem);
    }
  }
  return *p;
}

}  // namespace slimo::cli
