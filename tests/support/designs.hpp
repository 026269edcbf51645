// Shorthands for building designs in tests.
#pragma once

#include <string>

#include "cli/design_text.hpp"
#include "design/controller_design.hpp"
#include "design/design_analysis.hpp"
#include "plant_models/plant_parameters.hpp"

namespace slimo::testing {

struct DesignSpec {
  std::string plant = "rigid";
  design::Structure structure = design::Structure::PositionIntegrator;
  design::Method method = design::Method::Sampled;
  double te = 2.5e-3;
  std::string poles;
  std::string kw = "zi";
  bool rigid_design_model = false;
  double delta_0 = -1.0;  // overrides the preset when >= 0
};

inline design::DesignResult make_design(const DesignSpec& s) {
  design::DesignRequest r;
  r.plant = *plant_models::preset(s.plant);
  if (s.delta_0 >= 0.0) {
    r.plant.delta_0 = s.delta_0;
  }
  r.structure = s.structure;
  r.method = s.method;
  r.T_E = s.te;
  r.poles = cli::parse_pole_list(s.poles);
  r.kw = cli::parse_reference_gain(s.kw);
  r.rigid_design_model = s.rigid_design_model;
  return design::design_controller(r);
}

// "-r,-r+rj" etc. for the thesis' aligned pole patterns.
inline std::string aligned3(double rho) {  // -rho, -rho +- j rho (fig. 5.25, 6.105)
  return std::to_string(-rho) + "," + std::to_string(-rho) + "+" + std::to_string(rho) + "j";
}
inline std::string aligned5(double rho) {  // -rho, -rho +- j rho/2, -rho +- j rho (fig. 6.5)
  return std::to_string(-rho) + "," + std::to_string(-rho) + "+" + std::to_string(rho / 2) + "j," +
         std::to_string(-rho) + "+" + std::to_string(rho) + "j";
}
inline std::string aligned4(double rho) {  // fig. 6.5 without the real pole (6.12.2)
  return std::to_string(-rho) + "+" + std::to_string(rho / 2) + "j," + std::to_string(-rho) + "+" +
         std::to_string(rho) + "j";
}

}  // namespace slimo::testing
