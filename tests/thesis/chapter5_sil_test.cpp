// Thesis chapter 5 reproduced in the SIL: step responses of the continuous and hybrid
// regulators (figs 5.5-5.35), run through build/bin/slimo sil --json. Tolerances: +-10 % on
// times, +-0.5 percentage point on overshoot.
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/run_slimo.hpp"
#include "tests/support/tolerance.hpp"

namespace slimo {
namespace {

using testing::near_relative;

constexpr double kTime = 0.10;
constexpr double kPoints = 0.5;

nlohmann::json sil(const std::string& args) {
  const auto r = testing::run_slimo("sil --json " + args);
  EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
  return r.status == 0 ? r.json() : nlohmann::json::object();
}

double get(const nlohmann::json& j, const char* key) {
  return j.value(key, -1.0);
}
int reversals(const nlohmann::json& j) {
  return j.value("current_limit_reversals", -1);
}

TEST(Thesis_Fig_5_8_5_9, SpeedControlRiseTimeAndTimeOutOfSliding) {
  const std::vector<std::tuple<std::string, double, double>> cases = {
      {"-160", 15e-3, 0.69e-3}, {"-80", 29e-3, 0.35e-3}, {"-40", 57e-3, 0.18e-3}};
  for (const std::string mode : {"continuous-ideal", "continuous-real"}) {
    for (const auto& [pole, t_m, t_hg] : cases) {
      const auto j =
          sil("--structure speed --poles=" + pole + " --step 0.02 --duration 0.25 --mode " + mode);
      EXPECT_TRUE(near_relative(get(j, "rise_time_s"), t_m, kTime)) << mode << " " << pole;
      EXPECT_TRUE(near_relative(get(j, "t_hg_s"), t_hg, kTime)) << mode << " " << pole;
    }
  }
}

TEST(Thesis_Fig_5_10, SpeedStepIntoCurrentLimitation) {
  const auto j =
      sil("--structure speed --poles=-160 --step 0.1 --duration 0.25 --mode continuous-ideal");
  EXPECT_LT(get(j, "overshoot_pct"), kPoints);
  EXPECT_TRUE(near_relative(get(j, "t_hg_s"), 0.82e-3, kTime));
}

TEST(Thesis_Fig_5_12_5_14, PositionWithoutIntegrator) {
  const std::vector<std::tuple<std::string, double, double>> cases = {
      {"-80+80j", 29e-3, 0.70e-3}, {"-40+40j", 58e-3, 0.18e-3}, {"-20+20j", 116e-3, 0.04e-3}};
  for (const auto& [poles, t_m, t_hg] : cases) {
    const auto j = sil("--structure position --poles=" + poles +
                       " --step 0.04 --duration 0.6 --mode continuous-ideal");
    EXPECT_TRUE(near_relative(get(j, "rise_time_s"), t_m, kTime)) << poles;
    EXPECT_TRUE(near_relative(get(j, "t_hg_s"), t_hg, 0.15)) << poles;  // 0.04 ms: 2 digits
    EXPECT_NEAR(get(j, "overshoot_pct"), 4.3, kPoints) << poles;
  }
}

TEST(Thesis_Fig_5_15_5_16, PositionStepIntoCurrentAndSpeedLimitation) {
  const auto current =
      sil("--structure position --poles=-80+80j --step 0.2 --duration 0.6 "
          "--mode continuous-ideal --speed-limit none");
  EXPECT_NEAR(get(current, "overshoot_pct"), 3.8, kPoints);
  const auto speed =
      sil("--structure position --poles=-80+80j --step 0.2 --duration 0.6 "
          "--mode continuous-ideal --speed-limit fixed --n-max 0.03");
  EXPECT_NEAR(get(speed, "overshoot_pct"), 2.0, kPoints);
}

TEST(Thesis_Fig_5_17, InstabilitiesDueToAFixedSpeedLimit) {
  const std::vector<std::tuple<std::string, double, bool>> cases = {
      {"0.05", 0.07, false}, {"0.10", 0.5, false}, {"0.50", 45.0, true}};
  for (const auto& [n_max, overshoot, unstable] : cases) {
    const auto j =
        sil("--structure position --poles=-80+80j --step 10 --mode continuous-ideal "
            "--speed-limit fixed --n-max " +
            n_max);
    const double tolerance = overshoot > 10 ? 0.1 * overshoot : kPoints;  // 45 % read +-10 %
    EXPECT_NEAR(get(j, "overshoot_pct"), overshoot, tolerance) << n_max;
    EXPECT_EQ(reversals(j) >= 2, unstable) << n_max;
  }
}

TEST(Thesis_Fig_5_23, VariableSpeedSegmentsCureTheInstability) {
  for (const std::string count : {"2", "3", "6"}) {
    const auto j =
        sil("--structure position --poles=-80+80j --step 40 --mode continuous-ideal "
            "--n-max 0.8 --speed-limit segments:" +
            count);
    EXPECT_LE(reversals(j), 1) << count;
    EXPECT_LT(get(j, "overshoot_pct"), 0.5) << count;
  }
}

TEST(Thesis_Fig_5_26, ContinuousRegulatorWithIntegrator) {
  const auto a =
      sil("--step 0.04 --duration 0.4 --mode continuous-ideal --speed-limit none --kw pi");
  EXPECT_NEAR(get(a, "overshoot_pct"), 4.4, kPoints);
  EXPECT_TRUE(near_relative(get(a, "rise_time_s"), 43.8e-3, kTime));
  EXPECT_TRUE(near_relative(get(a, "t_hg_s"), 0.33e-3, kTime));
  const auto b =
      sil("--step 0.04 --duration 0.4 --mode continuous-ideal --speed-limit none --kw xR");
  EXPECT_NEAR(get(b, "overshoot_pct"), 33.0, 1.0);  // read on the figure as "about 33 %"
  EXPECT_TRUE(near_relative(get(b, "rise_time_s"), 22.6e-3, kTime));
  EXPECT_TRUE(near_relative(get(b, "t_hg_s"), 0.65e-3, kTime));
}

// The trace of a run as (t, theta) pairs.
std::vector<std::pair<double, double>> theta_trace(const std::string& args,
                                                   const std::string& file) {
  const auto path = std::string(SLIMO_TEST_OUTPUT_DIR) + "/" + file;
  const auto r = testing::run_slimo("sil " + args + " --trace " + path);
  EXPECT_EQ(r.status, 0) << r.err;
  std::vector<std::pair<double, double>> out;
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);  // header
  while (std::getline(f, line)) {
    std::stringstream row(line);
    std::string t, i, n, theta;
    std::getline(row, t, ',');
    std::getline(row, i, ',');
    std::getline(row, n, ',');
    std::getline(row, theta, ',');
    out.emplace_back(std::stod(t), std::stod(theta));
  }
  return out;
}

double at(const std::vector<std::pair<double, double>>& trace, double t) {
  for (std::size_t k = 1; k < trace.size(); ++k) {
    if (trace[k].first >= t) {
      const auto [t0, y0] = trace[k - 1];
      const auto [t1, y1] = trace[k];
      return t1 == t0 ? y1 : y0 + (y1 - y0) * (t - t0) / (t1 - t0);
    }
  }
  return trace.back().second;
}

double worst_difference(const std::vector<std::pair<double, double>>& a,
                        const std::vector<std::pair<double, double>>& b, double until) {
  double worst = 0.0;
  for (double t = 0.0; t <= until; t += 0.5e-3) {
    worst = std::max(worst, std::abs(at(a, t) - at(b, t)));
  }
  return worst;
}

TEST(Thesis_Fig_5_29, HybridAgreesWithTheContinuousRegulator) {
  // The continuous regulator (curve a) against the hybrid one at T_E = 2.5 ms with the
  // continuous coefficients uncorrected (b) and corrected by (3.21) (c). Their figures agree,
  // and, as the thesis observes (5.7.11.4), b stays closer to a than c does. b runs ahead of
  // a by about 3 % of the step during the rise: sampled with these coefficients, the real
  // pole is faster than -rho (fig. 5.30 a, 5.7.12.2: "pour les petites valeurs de la période
  // d'échantillonnage (1..3 ms), le pôle réel est plus rapide"). That this is the sampling
  // and not the simulation shows against the linear sampled loop of the reduced plant with
  // the same coefficients (the comparison of fig. 5.31): b is within 2 % of the step of it.
  const std::string common = "--step 0.04 --duration 0.3 --speed-limit none --set N_cap=1e7 ";
  const std::string design = common + "--kw pi ";
  const auto a = sil(design + "--mode continuous-ideal");
  const auto b = sil(design + "--mode hybrid-ideal --method continuous");
  EXPECT_NEAR(get(b, "overshoot_pct"), get(a, "overshoot_pct"), 1.0);
  EXPECT_TRUE(near_relative(get(b, "rise_time_s"), get(a, "rise_time_s"), kTime));
  const auto continuous = theta_trace(design + "--mode continuous-ideal", "fig529a.csv");
  const auto uncorrected =
      theta_trace(design + "--mode hybrid-ideal --method continuous", "fig529b.csv");
  const auto corrected =
      theta_trace(design + "--mode hybrid-ideal --method pseudo-continuous", "fig529c.csv");
  const double db = worst_difference(continuous, uncorrected, 0.3);
  EXPECT_LT(db, 0.05 * 0.04);
  EXPECT_LT(db, worst_difference(continuous, corrected, 0.3));
  // The uncorrected coefficients of curve b (5.7.10.2) in the linear sampled loop: the
  // hybrid loop with an instantaneous current (T_a -> 0), as in fig. 5.31.
  const std::string gains = common + "--gains K_n=44.48,K_theta=19.98,K_R=1.332,K_w=9.99 ";
  const auto linear = theta_trace(gains + "--mode hybrid-ideal --set T_a=1e-7", "fig529l.csv");
  EXPECT_LT(worst_difference(uncorrected, linear, 0.3), 0.02 * 0.04);
  EXPECT_GT(worst_difference(continuous, linear, 0.3), 0.02 * 0.04);  // the sampling's share
  // With a shorter sampling period the hybrid regulator comes within 2 % of the continuous one.
  const auto fast =
      theta_trace(design + "--mode hybrid-ideal --method continuous --te 0.0005", "fig529d.csv");
  EXPECT_LT(worst_difference(continuous, fast, 0.3), 0.02 * 0.04);
}

TEST(Thesis_Fig_5_31, HybridSlidingModeAgreesWithTheSampledStateFeedback) {
  // Sampled design of 5.7.12.3 run in the hybrid sliding mode against the linear sampled loop
  // of the reduced plant (5.131): within 2 % of the step. The linear loop is the hybrid one
  // with an instantaneous current (T_a -> 0) and no quantization.
  const std::string common =
      "--step 0.04 --duration 0.3 --speed-limit none --kw zi --set N_cap=1e7 ";
  const auto hybrid = theta_trace(common + "--mode hybrid-real", "fig531a.csv");
  const auto linear = theta_trace(common + "--mode hybrid-ideal --set T_a=1e-7", "fig531b.csv");
  EXPECT_LT(worst_difference(hybrid, linear, 0.3), 0.02 * 0.04);
}

TEST(Thesis_Fig_5_33_5_35, BenchCasesWithFixedAndVariableSpeedLimits) {
  const auto fixed = sil("--kw 8.7 --speed-limit fixed");
  EXPECT_GE(reversals(fixed), 2);
  EXPECT_GT(get(fixed, "overshoot_pct"), 5.0);
  for (const std::string segments : {"segments:6", "segments:2"}) {
    const auto j = sil("--kw 8.7 --speed-limit " + segments);
    EXPECT_LE(reversals(j), 1) << segments;
    EXPECT_LT(get(j, "overshoot_pct"), 0.5) << segments;
  }
}

TEST(Thesis_5_3, MaximumSwitchingFrequencyNearThreeKilohertz) {
  const auto j =
      sil("--structure speed --poles=-160 --step 0.02 --duration 0.1 --mode continuous-real");
  EXPECT_TRUE(near_relative(get(j, "max_switching_hz"), 3068.0, kTime));  // (1.77)
}

}  // namespace
}  // namespace slimo
