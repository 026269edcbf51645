// The control structures of the thesis and the models their coefficients are designed on.
//
// A structure is a chain of limiters (fig. 1.4, 5.24): from the top,
//   w_top = K_w theta_c + K_R x_R
//   position stage:  e_n = w_top - K_theta theta            -> speed limiter L_n
//   speed stage:     e_m = w_n - K_n n  (two-mass: K_nM n_Mm + K_nL n_Lm)
//   torque stage:    e_1 = e_m - K_mt m_t  (two-mass complete) -> current limiter L_1 -> w_1
// The gains are designed on the mechanical subsystem driven by w_1 (4.11-4.12), where the
// speeds measured by difference are modelled by their pseudo-continuous lag (3.8, 6.89-6.90)
// when the speed model is `difference`.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

#include "firmware/enum_names.hpp"
#include "firmware/structures.hpp"
#include "plant_models/linear_models.hpp"
#include "plant_models/plant_parameters.hpp"

namespace slimo::design {

// The structures and their gains are the firmware's table (firmware/structures.hpp).
using Structure = firmware::StructureId;

enum class SpeedModel {
  Ideal,       // instantaneous speed (observer, chapter 5 designs)
  Difference,  // speed by difference over one period, pseudo-continuous lag (3.8)
};

}  // namespace slimo::design

template <>
struct slimo::EnumNames<slimo::design::SpeedModel> {
  static constexpr std::array entries{EnumName{design::SpeedModel::Ideal, "ideal"},
                                      EnumName{design::SpeedModel::Difference, "difference"}};
};

namespace slimo::design {

// One fed-back quantity: the gain of the record and the state it multiplies in the design
// model; a state-feedback structure feeds each plant state back with a gain of its own.
struct Feedback {
  std::optional<firmware::Gain> gain;  // nothing: the state's own gain K_<state> (chapter 1)
  std::string state;  // state name in the design model ("n", "n_Mm", "theta_L", "x_R", ...)
};

// The stage of the limiter chain a fed-back quantity belongs to.
enum class Stage { Position, Speed, Torque, Integrator };

struct StructureInfo {
  Structure structure;
  std::string_view name;
  plant_models::PlantKind plant;
  bool integrator;
  bool speed_control;  // the reference is a speed (structure `speed`)
};

[[nodiscard]] const std::vector<StructureInfo>& structures();
[[nodiscard]] const StructureInfo& info(Structure s);
// The names of the structure's gains in chain order (its row of the table; empty for the
// state-feedback structures, whose gains the plant's states name).
[[nodiscard]] std::vector<std::string_view> gain_names(Structure s);
[[nodiscard]] Stage stage_of(const Feedback& f);

// A model on which gains are placed, with the fed-back quantities in chain order
// (bottom of the chain first: torque, speeds, position, integrator).
struct DesignModel {
  plant_models::LinearModel model;  // continuous; x_R (if any) is the last state
  std::vector<Feedback> feedback;
  bool integrator = false;
};

// The reduced model S'_b for the sampled design (4.3-4.4.3, 5.7.8, 6.10.2), without the
// integrator (the digital integrator is appended after discretization, 4.39).
[[nodiscard]] DesignModel sampled_design_model(Structure s, const plant_models::PlantParameters& p,
                                               SpeedModel speed, double T_E,
                                               plant_models::Load load = {});

// The whole electromechanical model with the continuous integrator dx_R/dt = (w - y)/T_i,
// T_i = 1 (1.6, 1.10), for the continuous sliding-mode design of chapter 1. The current i is
// state 0 with coefficient k_i = 1 (1.38).
[[nodiscard]] DesignModel continuous_design_model(Structure s,
                                                  const plant_models::PlantParameters& p,
                                                  SpeedModel speed, double T_E,
                                                  plant_models::Load load = {});

// The equivalent rigid plant of a two-mass plant (1/k_t -> 0, T_m = T_M + T_L, 6.14.2).
[[nodiscard]] plant_models::PlantParameters rigid_equivalent(
    const plant_models::PlantParameters& p);

}  // namespace slimo::design
