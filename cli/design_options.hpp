// The design flags shared by `slimo design` and `slimo sil` (the SIL designs the controller
// itself with the same meaning of every flag).
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "cli/plant_options.hpp"
#include "design/controller_design.hpp"
#include "design/design_analysis.hpp"

namespace slimo::cli {

struct DesignOptions {
  PlantOptions plant;
  std::string structure;
  double te = 2.5e-3;
  std::string poles;
  std::string kw = "zi";
  std::string method = "sampled";
  std::string speed_model;
  std::string design_model = "elastic";
  double i_max = 1.0;
  double n_max = 0.6;
  std::string speed_limit;  // default: segments:6 for the thesis bench, else fixed
  double m_r_max = 1.0;
  std::optional<double> step;

  // Registers the flags; `step_help` says what --step means for the command.
  void add_to(CLI::App& command, const char* step_help);
  // Throw DesignError or std::runtime_error with a sentence naming the problem.
  [[nodiscard]] design::DesignRequest request() const;
  [[nodiscard]] design::Limits limits(const design::DesignRequest& r) const;
};

}  // namespace slimo::cli
