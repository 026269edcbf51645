// The plant and design flags shared by `slimo design`, `sweep`, `sil`, `plant` and `pil` (the
// SIL designs the controller itself with the same meaning of every flag). They fill the design
// fields of the scenario record (parameters/scenario_file.hpp): a flag not given stays empty,
// so that a scenario's value shows through; design_defaults() lies under both.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "design/controller_design.hpp"
#include "design/design_analysis.hpp"
#include "parameters/scenario_file.hpp"

namespace slimo::cli {

struct DesignOptions {
  parameters::DesignFields given;
  std::vector<std::string> set;  // --set NAME=VALUE, read by fields()
  std::optional<double> step;

  // Registers the flags; `step_help` says what --step means for the command.
  void add_to(CLI::App& command, const char* step_help);
  // The flags as the record; throws std::runtime_error on a malformed --set.
  [[nodiscard]] parameters::DesignFields flags() const;
  // flags() over design_defaults(): what `slimo design` and `slimo sweep` design.
  [[nodiscard]] parameters::DesignFields with_defaults() const;
};

// --units: "pu" or "si", refused otherwise with the two names.
[[nodiscard]] CLI::Validator units_check();
// A value of quantity q: a bare per-unit number, or one with a unit of q ("2.5A", "1.5Nm").
[[nodiscard]] CLI::Validator physical_check(plant_models::Quantity q);

// What a design flag means when neither it nor a scenario says.
[[nodiscard]] parameters::DesignFields design_defaults();

// From fields over design_defaults(). Throw DesignError or std::runtime_error with a sentence
// naming the problem.
[[nodiscard]] design::DesignRequest design_request(const parameters::DesignFields& f);
// The same for a plant already built (an identified one): f's plant and set are not read.
[[nodiscard]] design::DesignRequest design_request(const parameters::DesignFields& f,
                                                   const plant_models::PlantParameters& plant);
[[nodiscard]] design::Limits design_limits(const parameters::DesignFields& f,
                                           const design::DesignRequest& r);

}  // namespace slimo::cli
