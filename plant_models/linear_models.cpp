#include "plant_models/linear_models.hpp"

#include <algorithm>
#include <cmath>

namespace slimo::plant_models {

Eigen::Index LinearModel::index_of(const std::string& state) const {
  const auto it = std::find(states.begin(), states.end(), state);
  return it == states.end() ? -1 : static_cast<Eigen::Index>(it - states.begin());
}

namespace {

LinearModel make(std::vector<std::string> states) {
  const auto n = static_cast<Eigen::Index>(states.size());
  LinearModel m;
  m.A = Eigen::MatrixXd::Zero(n, n);
  m.b = Eigen::VectorXd::Zero(n);
  m.b_v = Eigen::VectorXd::Zero(n);
  m.c = Eigen::RowVectorXd::Zero(n);
  m.states = std::move(states);
  return m;
}

// Two-mass mechanics (6.48a-c, e) driven by the motor torque m_e = phi i; the torque input
// column is returned separately so that the voltage-driven and the current-driven models
// share it. o: index of the first mechanical state (m_t, n_M, n_L, theta_L follow).
void two_mass_mechanics(const PlantParameters& p, Load load, LinearModel& m, Eigen::Index o,
                        Eigen::VectorXd& torque_input) {
  const bool blocked = load.condition == LoadCondition::Blocked;
  const double a =
      blocked && load.damping == BlockedDamping::HoldRelativeDamping
          ? 2.0 * p.delta_0 * std::sqrt(p.k_t * p.T_M / p.T_theta)  // (6.57b), T_L -> inf
          : p.alpha_t();
  const double inv_T_L = blocked ? 0.0 : 1.0 / p.T_L;  // T_L -> infinity (6.9.2)
  const Eigen::Index mt = o, nM = o + 1, nL = o + 2, thL = o + 3;
  m.A(mt, nM) = p.k_t / p.T_theta;  // (6.48a)
  m.A(mt, nL) = -p.k_t / p.T_theta;
  m.A(mt, mt) = -a * (1.0 / p.T_M + inv_T_L);
  m.A(nM, mt) = -1.0 / p.T_M;      // (6.48b)
  m.A(nL, mt) = inv_T_L;           // (6.48c)
  m.A(thL, nL) = 1.0 / p.T_theta;  // (6.48e)
  torque_input = Eigen::VectorXd::Zero(m.order());
  torque_input(mt) = a / p.T_M;
  torque_input(nM) = 1.0 / p.T_M;
  m.b_v(mt) = a * inv_T_L;
  m.b_v(nL) = -inv_T_L;
  m.c(thL) = 1.0;
  if (blocked) {  // n_L = 0 and dn_L/dt = 0 (6.82): every term in n_L cancels
    m.A.row(nL).setZero();
    m.A.col(nL).setZero();
  }
}

}  // namespace

LinearModel electromechanical_model(const PlantParameters& p, Load load) {
  if (p.kind == PlantKind::Rigid) {
    LinearModel m = make({"i", "n", "theta"});
    m.A(0, 0) = -1.0 / p.T_a;  // (5.47)
    m.A(0, 1) = -p.phi / (p.r_a * p.T_a);
    m.A(1, 0) = p.phi / p.T_m;    // (5.48)
    m.A(2, 1) = 1.0 / p.T_theta;  // (5.49)
    m.b(0) = 1.0 / (p.r_a * p.T_a);
    m.b_v(1) = -1.0 / p.T_m;
    m.c(2) = 1.0;
    return m;
  }
  LinearModel m = make({"i", "m_t", "n_M", "n_L", "theta_L"});
  Eigen::VectorXd torque;
  two_mass_mechanics(p, load, m, 1, torque);
  m.A.col(0) += torque * p.phi;  // m_e = phi i (6.49)
  m.A(0, 0) = -1.0 / p.T_a;      // (6.50)
  m.A(0, 2) = -p.phi / (p.r_a * p.T_a);
  m.b(0) = 1.0 / (p.r_a * p.T_a);
  return m;
}

LinearModel mechanical_subsystem(const PlantParameters& p, Load load) {
  if (p.kind == PlantKind::Rigid) {
    LinearModel m = make({"n", "theta"});
    m.A(1, 0) = 1.0 / p.T_theta;  // (5.119a)
    m.b(0) = p.phi / p.T_m;       // (5.119b), k_i = 1
    m.b_v(0) = -1.0 / p.T_m;
    m.c(1) = 1.0;
    return m;
  }
  LinearModel m = make({"m_t", "n_M", "n_L", "theta_L"});
  Eigen::VectorXd torque;
  two_mass_mechanics(p, load, m, 0, torque);
  m.b = torque * p.phi;  // w_1 = k_i i with k_i = 1 (4.12)
  return m;
}

}  // namespace slimo::plant_models
