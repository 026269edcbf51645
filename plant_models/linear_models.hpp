// Continuous linear state-space models of the plants, in per-unit (thesis 5.2, 6.3.2).
//
//   dx/dt = A x + b u + b_v m_r,   y = c x
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "plant_models/plant_parameters.hpp"

namespace slimo::plant_models {

struct LinearModel {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;     // control input
  Eigen::VectorXd b_v;   // resistant torque m_r
  Eigen::RowVectorXd c;  // output (the controlled position)
  std::vector<std::string> states;

  [[nodiscard]] Eigen::Index order() const { return A.rows(); }
  [[nodiscard]] Eigen::Index index_of(const std::string& state) const;  // -1 when absent
};

// A two-mass load blocked by stiction (thesis 6.9.2): n_L = 0, obtained as the thesis does by
// the limit T_L -> infinity with every term in n_L cancelled. The damping of the screw in that
// limit: the thesis' program keeps the relative damping delta_0 and re-evaluates (6.57b) with
// T_L -> infinity, alpha_t' = 2 delta_0 sqrt(k_t T_M / T_theta) (this reproduces its published
// blocked-load poles); the physical alternative keeps alpha_t.
enum class LoadCondition { Free, Blocked };
enum class BlockedDamping { HoldRelativeDamping, HoldPhysicalDamping };
struct Load {
  LoadCondition condition = LoadCondition::Free;
  BlockedDamping damping = BlockedDamping::HoldRelativeDamping;
};

// The whole plant driven by the bridge voltage u (5.52 rigid: i, n, theta;
// 6.48-6.50 two-mass: i, m_t, n_M, n_L, theta_L).
[[nodiscard]] LinearModel electromechanical_model(const PlantParameters& p, Load load = {});

// The mechanical subsystem S'_b driven by the current reference w_1 = k_i i of the sliding
// current loop (4.11-4.12 with k_i = 1): rigid n, theta (5.119); two-mass m_t, n_M, n_L,
// theta_L. The thesis' reduced model for the hybrid (sampled) design.
[[nodiscard]] LinearModel mechanical_subsystem(const PlantParameters& p, Load load = {});

}  // namespace slimo::plant_models
