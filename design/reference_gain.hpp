// The direct intervention of the set point, k_w (thesis 1.4.5, 1.4.6, 4.6.4, 5.7.9).
#pragma once

#include <string>

#include <Eigen/Dense>

namespace slimo::design {

// What --kw asks for (cli/design_text.hpp reads the text).
struct ReferenceGainChoice {
  enum class Kind {
    IntegratorAtRest,  // "xR": x_R = 0 at rest (1.57, 5.134)
    CancelSampled,     // "zi" / "zi:P": K_w = K_R / (1 - z_i) (4.46, 5.136)
    CancelContinuous,  // "pi" / "pi:P": k_w = -k_R / (P T_i) (1.58, 5.135)
    Value,             // an explicit number
  };
  Kind kind = Kind::CancelSampled;
  bool pole_given = false;  // zi:P / pi:P
  double value = 0.0;       // P [rad/s] or the explicit K_w
};

[[nodiscard]] std::string describe(const ReferenceGainChoice& c);

// Continuous sliding-mode controller, no integrator: k_w for zero static error (1.47-1.52).
// A, b, c: the model the switching law k (k(0) = 1) was designed on.
[[nodiscard]] double static_reference_gain(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                           const Eigen::RowVectorXd& c,
                                           const Eigen::RowVectorXd& k);

// Continuous controller with integrator (last state x_R, T_i = 1): k_w such that x_R = 0 at
// rest (1.53-1.57). A_s, b_s, c_s: the plant part; k_s: its coefficients.
[[nodiscard]] double integrator_at_rest_reference_gain(const Eigen::MatrixXd& A_s,
                                                       const Eigen::VectorXd& b_s,
                                                       const Eigen::RowVectorXd& c_s,
                                                       const Eigen::RowVectorXd& k_s);

// Sampled state feedback without integrator: K_w = 1 / (c (1 - F_G)^-1 h) for y = w at rest.
[[nodiscard]] double sampled_static_reference_gain(const Eigen::MatrixXd& F_G,
                                                   const Eigen::VectorXd& h,
                                                   const Eigen::RowVectorXd& c);

// Sampled with integrator: K_w such that x_R = 0 at rest, from x_s = F_s x_s + h_s u,
// c_s x_s = w, u = -K_s x_s + K_w w (the sampled form of 1.53-1.57).
[[nodiscard]] double sampled_integrator_at_rest_reference_gain(const Eigen::MatrixXd& F_s,
                                                               const Eigen::VectorXd& h_s,
                                                               const Eigen::RowVectorXd& c_s,
                                                               const Eigen::RowVectorXd& K_s);

}  // namespace slimo::design
