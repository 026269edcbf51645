// The two-mass elastic machine-tool axis as a piecewise-affine plant (thesis 6.3.2,
// eq. 6.48-6.50), states i, m_t, n_M, n_L, theta_M, theta_L:
//
//   di/dt     = -i/T_a - phi n_M/(r_a T_a) + u/(r_a T_a)                  (6.50)
//   dn_M/dt   = (phi i - m_t - k_vM n_M - m_cM sign(n_M)) / T_M            (6.48b, 6.49)
//   dn_L/dt   = (m_t - m_r - k_vL n_L - m_cL sign(n_L)) / T_L              (6.48c)
//   dtheta/dt = n / T_theta                                               (6.48d, e)
//   dm_t/dt   = k_t/T_theta (n_M - n_L) + alpha_t (dn_M/dt - dn_L/dt)     (6.48a from 6.48f)
//
// m_t = k_t (theta_M - theta_L) + alpha_t (n_M - n_L) (6.48f) is carried as a state and its
// derivative is written from the speeds' own equations, so that it stays (6.48f) in every
// structure: free, load blocked by stiction (n_L = 0, giving 6.83a-d), or motor held.
// alpha_t is the physical damping of the screw, from delta_0 by (6.57b).
#pragma once

#include "plant_models/switched_plant.hpp"

namespace slimo::plant_models {

class TwoMassPlant final : public SwitchedPlant {
 public:
  static constexpr int kMt = 1, kNM = 2, kNL = 3, kThetaM = 4, kThetaL = 5;

  TwoMassPlant(const PlantParameters& p, const Friction& load_friction,
               const Friction& motor_friction);

  [[nodiscard]] AffineDynamics dynamics(double u, double m_r) const override;
  [[nodiscard]] SensedMotion motion() const override;
  [[nodiscard]] double transmitted_torque() const override { return x_(kMt); }

 private:
  static constexpr int kLoad = 0, kMotor = 1;  // bodies with friction
  [[nodiscard]] DrivingTorque driving_torque(int k, double m_r) const override;
  double alpha_t_ = 0.0;
};

}  // namespace slimo::plant_models
