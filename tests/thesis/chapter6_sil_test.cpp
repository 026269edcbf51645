// Thesis chapter 6 reproduced in the SIL: the two-mass axis under the three hybrid
// structures (figs 6.9, 6.19, 6.28), dry friction on the load (6.9, 6.10.6) and load-torque
// steps, run through build/bin/slimo sil --json. Tolerances: +-15 % on times and deviations,
// +-2 percentage points on overshoot.
//
// The step responses of the figures are the thesis' simulations, which have no encoder
// quantization: they run with a fine encoder (N_cap = 10^6); at the bench's 1440 counts the
// complete structure's command noise (u_q,max = 5.3 %, 6.102) dominates a 0.04 step.
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/run_slimo.hpp"
#include "tests/support/tolerance.hpp"

namespace slimo {
namespace {

using testing::near_relative;

constexpr double kTime = 0.15;
constexpr double kPoints = 2.0;
constexpr double kCount = 1.0 / 1440.0;  // one encoder count of the bench (5.3)

const std::string kComplete = "--structure two-mass-complete";             // rho = 148 (6.10.5)
const std::string kPartial = "--structure two-mass-partial --kw zi:-148";  // k_w = 13.16 (6.12)
std::string load_side(int rho) {
  const std::string r = std::to_string(rho);
  return "--structure two-mass-load --poles=-" + r + ",-" + r + "+" + r + "j";  // 6.14
}

nlohmann::json sil(const std::string& args) {
  const auto r = testing::run_slimo("sil --json --plant two-mass --speed difference " + args);
  EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
  return r.status == 0 ? r.json() : nlohmann::json::object();
}

nlohmann::json figure_step(const std::string& structure) {
  return sil(structure + " --step 0.04 --duration 0.5 --set N_cap=1e6");
}

TEST(Thesis_Fig_6_9a, CompleteStructureStepWithoutOvershoot) {
  const auto j = figure_step(kComplete);
  EXPECT_TRUE(near_relative(j.value("rise_time_s", -1.0), 33e-3, kTime)) << j;
  EXPECT_NEAR(j.value("overshoot_pct", -1.0), 0.0, kPoints);
}

TEST(Thesis_Fig_6_19a, PartialStructureStep) {
  const auto j = figure_step(kPartial);
  EXPECT_TRUE(near_relative(j.value("rise_time_s", -1.0), 20e-3, kTime)) << j;
  EXPECT_NEAR(j.value("overshoot_pct", -1.0), 10.0, kPoints);
}

TEST(Thesis_Fig_6_28a, LoadSideStructureSteps) {
  const std::vector<std::tuple<int, double, double>> cases = {
      {40, 57e-3, 4.2}, {56, 38e-3, 4.8}, {75, 33e-3, 12.0}};
  for (const auto& [rho, t_m, overshoot] : cases) {
    const auto j = figure_step(load_side(rho));
    EXPECT_TRUE(near_relative(j.value("rise_time_s", -1.0), t_m, kTime)) << rho << " " << j;
    EXPECT_NEAR(j.value("overshoot_pct", -1.0), overshoot, kPoints) << rho;
  }
}

// Dry friction on the load, pure friction like the bench's disc brake (6.10.6), at the
// bench's encoder. The set point is a whole number of counts (72): with an integrator, a
// load held between two counts sees a constant error and x_R ramps until it breaks loose.
nlohmann::json with_friction(const std::string& structure) {
  return sil(structure + " --step 0.05 --duration 2 --friction 0.1");
}

TEST(Thesis_6_10_6, CompleteStructureCannotHoldABlockedLoad) {
  // Blocked-load poles with an unstable one (+256, 6.10.6): "la charge est condamnée à
  // bouger, à osciller autour de sa consigne" -- a sustained stick-slip limit cycle.
  const auto complete = with_friction(kComplete);
  EXPECT_GE(complete.value("load_stick_slip_transitions", 0), 50);
  EXPECT_GT(complete.value("final_error_rms", 0.0), 10 * kCount);
  for (const std::string& structure : {kPartial, load_side(56)}) {
    const auto j = with_friction(structure);  // stable blocked-load poles (6.12.2, 6.14)
    EXPECT_LT(j.value("final_error_rms", 1.0), 2 * kCount) << structure;
    EXPECT_LT(3 * j.value("load_stick_slip_transitions", 1000),
              complete.value("load_stick_slip_transitions", 0))
        << structure;
  }
}

TEST(Thesis_6_14, LoadSideStructureStaysBlockedAtTheSetPoint) {
  const auto j = with_friction(load_side(56));
  EXPECT_LE(j.value("load_stick_slip_transitions", 1000), 8);
  EXPECT_LE(std::abs(j.value("final_error", 1.0)), 2 * kCount);
  EXPECT_LT(j.value("in_position_time_s", 2.0), 1.0);  // within one count for good
}

// Load-torque steps without disturbance feed-forward (figs 6.9b, 6.19b, 6.28b): the largest
// deviation of theta_L relative to the torque step, in the linear range (m_r = 0.02).
double torque_step_deviation_pct(const std::string& structure) {
  const auto j =
      sil(structure + " --step 0.04 --duration 0.7 --set N_cap=1e6 --torque-step 0.3:0.02");
  return j.value("torque_step_peak_deviation", -1.0) / 0.02 * 100.0;
}

TEST(Thesis_Figs_6_9b_6_19b_6_28b, LoadTorqueStepDeviation) {
  const double complete = torque_step_deviation_pct(kComplete);
  const double partial = torque_step_deviation_pct(kPartial);
  const double load = torque_step_deviation_pct(load_side(56));
  EXPECT_TRUE(near_relative(complete, 55.0, kTime)) << complete;  // fig. 6.9b
  EXPECT_TRUE(near_relative(partial, 12.0, kTime)) << partial;    // fig. 6.19b
  EXPECT_TRUE(near_relative(load, 11.0, kTime)) << load;          // fig. 6.28b
  EXPECT_GT(complete, 3.0 * partial);                             // "cinq fois inférieure" (6.15)
  EXPECT_TRUE(near_relative(load, partial, 0.2));                 // "pas très différente" (6.15)
}

}  // namespace
}  // namespace slimo
