// From a plant, a structure, a method and a choice of poles to the gains the digital
// controller runs (thesis 1.4, 3.2.4, 4.4, 5.7.8-5.7.12, 6.10-6.14).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "design/controller_structure.hpp"
#include "design/polynomial.hpp"
#include "design/reference_gain.hpp"
#include "plant_models/plant_parameters.hpp"

namespace slimo::design {

enum class Method {
  Sampled,           // pole placement in z of the reduced subsystem (4.4.3, 5.7.12.3, 6.10)
  Continuous,        // chapter-1 sliding-mode design, gains used uncorrected (5.7.11.4 b, d)
  PseudoContinuous,  // chapter-1 design corrected by (3.21) (5.7.11.2)
};

}  // namespace slimo::design

template <>
struct slimo::EnumNames<slimo::design::Method> {
  static constexpr std::array entries{
      EnumName{design::Method::Sampled, "sampled"},
      EnumName{design::Method::Continuous, "continuous"},
      EnumName{design::Method::PseudoContinuous, "pseudo-continuous"}};
};

namespace slimo::design {

// How a design's poles were chosen: given, or by the default rule (design/default_poles.hpp).
struct PoleChoice {
  std::string rule = "given";  // given, thesis, ceiling, quantization, smallest-share
  double scale = 1.0;          // the thesis' poles for the structure times this
  std::string reason = "given (--poles, [design] poles)";  // one sentence for the report
};

struct DesignRequest {
  plant_models::PlantParameters plant;
  Structure structure = Structure::PositionIntegrator;
  Method method = Method::Sampled;
  double T_E = 2.5e-3;
  Roots poles;  // continuous-time, rad/s, conjugates included
  ReferenceGainChoice kw;
  std::optional<SpeedModel> speed_model;  // default: difference for two-mass, ideal for rigid
  bool rigid_design_model = false;        // two-mass-load: design on the rigid equivalent
  PoleChoice pole_choice;
};

// A gain as shown: its name in the structure (K_n, K_thetaL, k_theta, K_x1) and its value.
using NamedGain = std::pair<std::string, double>;

// The gains of a design: the firmware's record (firmware/gains.hpp) over double, the gains
// outside the structure's row of the structure table at 0. A state-feedback structure adds
// one gain per plant state (chapter 1). The continuous coefficients of the chapter-1 methods
// are the same record, shown as k_n, k_theta, kR_over_Ti, k_w (continuous_gain_name).
struct Gains {
  Structure structure = Structure::PositionIntegrator;
  bool continuous = false;
  firmware::GainRecord<double> record{};
  std::vector<std::pair<std::string, double>> states;  // state-feedback: K_<state>, plant order

  [[nodiscard]] double of(const Feedback& f) const;  // the gain that multiplies f.state
  void set(const Feedback& f, double value);
  // Every gain under its shown name, in chain order (k_i first, K_w last).
  [[nodiscard]] std::vector<NamedGain> named() const;
  // The gain a user names ("K_n"); null when the structure shows none by that name.
  [[nodiscard]] double* find(std::string_view name);
  [[nodiscard]] const double* find(std::string_view name) const;
  [[nodiscard]] std::string names() const;  // "k_i, K_n, K_theta, K_R, K_w", for errors

 private:
  // Calls visit(shown name, value) for each gain in chain order; stops when it returns true.
  template <typename Self, typename Visit>
  static void each(Self& self, Visit&& visit);
};

// The sampled loop the firmware runs, in the reduced model (4.40-4.45):
//   x[k+1] = F x[k] + h w_1[k] + h_v m_r[k] + h_w theta_c[k],  w_1 = -k x + K_w theta_c.
struct SampledLoop {
  Eigen::MatrixXd F;
  Eigen::VectorXd h, h_v, h_w;
  Eigen::RowVectorXd c;  // controlled position (or speed)
  Eigen::RowVectorXd k;  // state-feedback row built from the gains (K_R enters as -K_R)
  std::vector<std::string> states;
  std::vector<Feedback> feedback;
  double T_E = 0.0;
  [[nodiscard]] Eigen::MatrixXd closed_loop() const { return F - h * k; }  // F_G (4.45a)
};

struct DesignResult {
  DesignRequest request;
  SpeedModel speed_model = SpeedModel::Ideal;
  Gains gains;                            // what the digital controller runs
  std::optional<Gains> continuous_gains;  // k_n, k_theta, kR_over_Ti, k_w (chapter-1 methods)
  Roots closed_loop_poles;          // of the design (sampled: ln z / T_E; continuous: A* without 0)
  Roots resulting_poles;            // the poles that were not imposed
  Roots sampled_closed_loop_poles;  // of the loop that runs, s = ln z / T_E
  SampledLoop loop;
  double K_w_pole = 0.0;  // the pole cancelled by K_w (rad/s); 0 when K_w cancels none
};

// Throws DesignError with a sentence naming the problem.
[[nodiscard]] DesignResult design_controller(const DesignRequest& request);

// The sampled loop for explicit gains (used for analysis, the SIL and the sweeps).
[[nodiscard]] SampledLoop sampled_loop(Structure s, const plant_models::PlantParameters& plant,
                                       SpeedModel speed, double T_E, const Gains& gains,
                                       plant_models::Load load = {});

// Name of a digital gain's continuous counterpart: K_n -> k_n, K_R -> kR_over_Ti.
[[nodiscard]] std::string continuous_gain_name(std::string_view gain);

// s = ln(z)/T_E; z = 0 maps to -infinity.
[[nodiscard]] Complex to_continuous(const Complex& z, double T_E);
[[nodiscard]] Roots to_continuous(const Roots& z, double T_E);

}  // namespace slimo::design
