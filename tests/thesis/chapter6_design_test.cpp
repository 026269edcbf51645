// Thesis chapter 6 (two-mass elastic axis): the published designs and analyses, T_E = 2.5 ms.
// Coefficients and pole positions within 1 % (the thesis rounds poles to integers), blocked-load
// poles within 2 %.
#include <cmath>

#include <gtest/gtest.h>

#include "design/design_analysis.hpp"
#include "design/design_error.hpp"
#include "plant_models/plant_parameters.hpp"
#include "tests/support/designs.hpp"
#include "tests/support/tolerance.hpp"

namespace slimo {
namespace {

using design::Method;
using design::Structure;
using testing::aligned3;
using testing::aligned4;
using testing::aligned5;
using testing::contains_poles;
using testing::make_design;
using testing::near_relative;
using C = std::complex<double>;

constexpr double kTol = 0.01;

design::DesignResult two_mass(Structure s, const std::string& poles, const std::string& kw = "zi") {
  return make_design({.plant = "two-mass", .structure = s, .poles = poles, .kw = kw});
}

design::DesignAnalysis analyse_fixed_limit(const design::DesignResult& d) {
  design::Limits limits;
  limits.speed_limit = design::SpeedLimitMode::Fixed;
  return design::analyse(d, limits, std::nullopt);
}

const design::Roots& speed_limit_poles(const design::DesignAnalysis& a) {
  for (const auto& l : a.limit_poles) {
    if (l.limiter == "speed") {
      return l.s;
    }
  }
  throw std::logic_error("no speed limiter");
}

TEST(Thesis_6_6, EigenfrequenciesAndDamping) {
  const auto p = *plant_models::preset("two-mass");
  const auto f = plant_models::two_mass_eigenfrequencies(p);
  EXPECT_TRUE(near_relative(f.omega_0, 378.7, 0.005));
  EXPECT_TRUE(near_relative(f.omega_0M, 78.7, 0.005));
  EXPECT_TRUE(near_relative(f.omega_0L, 370.4, 0.005));
  EXPECT_TRUE(near_relative(f.delta_0M, 0.0832, 0.005));
  EXPECT_TRUE(near_relative(f.delta_0L, 0.3914, 0.005));
  EXPECT_TRUE(near_relative(f.omega, 347.1, 0.005));
  EXPECT_TRUE(near_relative(f.omega_M, 78.43, 0.005));
  EXPECT_TRUE(near_relative(f.omega_L, 340.8, 0.005));
  EXPECT_TRUE(near_relative(p.alpha_t(), 8.70 * p.delta_0, 0.005));  // (6.57b)
}

TEST(Thesis_6_10_5, CompleteStructureRho148) {
  const auto d = two_mass(Structure::TwoMassComplete, aligned5(148));
  EXPECT_TRUE(near_relative(d.gains.record.K_mt, -6.634, kTol));
  EXPECT_TRUE(near_relative(d.gains.record.K_nM, 33.17, kTol));
  EXPECT_TRUE(near_relative(d.gains.record.K_nL, -8.590, kTol));
  EXPECT_TRUE(near_relative(d.gains.record.K_theta, 12.74, kTol));
  EXPECT_TRUE(near_relative(d.gains.record.K_R, 1.004, kTol));
  // The two poles that cannot be imposed: -120 and the speed lag -2/T_E (uncontrollable).
  ASSERT_EQ(d.resulting_poles.size(), 2u);
  EXPECT_TRUE(contains_poles(d.resulting_poles, {C(-120, 0), C(-800, 0)}, kTol));
  EXPECT_TRUE(near_relative(d.gains.record.K_w, 3.885, kTol));  // cancels the -120 pole
  EXPECT_TRUE(
      near_relative(two_mass(Structure::TwoMassComplete, aligned5(148), "zi:-148").gains.record.K_w,
                    3.246, kTol));
  const auto a = analyse_fixed_limit(d);
  EXPECT_TRUE(contains_poles(speed_limit_poles(a),
                             {C(-304, 104), C(-304, -104), C(-125, 252), C(-125, -252), C(-800, 0)},
                             kTol));
  EXPECT_TRUE(near_relative(a.command_noise_bound, 0.053, 0.02));  // (6.102): 5.3 %
}

TEST(Thesis_6_10_5, CompleteStructureIsStableUpToRhoAbout170) {
  EXPECT_NO_THROW(two_mass(Structure::TwoMassComplete, aligned5(165)));
  EXPECT_THROW(two_mass(Structure::TwoMassComplete, aligned5(175)), design::DesignError);
}

TEST(Thesis_6_12_2, PartialStructureRho148) {
  const auto d = two_mass(Structure::TwoMassPartial, aligned4(148), "zi:-148");
  EXPECT_TRUE(near_relative(d.gains.record.K_nM, 36.36, kTol));  // computed 36.459 (note 8.1)
  EXPECT_TRUE(near_relative(d.gains.record.K_nL, 7.569, kTol));
  EXPECT_TRUE(near_relative(d.gains.record.K_theta, 33.33, kTol));
  EXPECT_TRUE(near_relative(d.gains.record.K_R, 4.070, kTol));
  EXPECT_TRUE(near_relative(d.gains.record.K_w, 13.16, kTol));
  EXPECT_EQ(d.gains.find("K_mt"), nullptr);  // not a gain of the partial structure
  ASSERT_EQ(d.resulting_poles.size(), 3u);
  EXPECT_TRUE(contains_poles(d.resulting_poles, {C(-147, 233), C(-147, -233), C(-800, 0)}, kTol));
  const auto a = analyse_fixed_limit(d);
  EXPECT_TRUE(contains_poles(speed_limit_poles(a),
                             {C(-315, 135), C(-315, -135), C(-126, 341), C(-126, -341), C(-800, 0)},
                             kTol));
  EXPECT_TRUE(near_relative(a.command_noise_bound, 0.103, 0.02));  // 10.3 %
}

struct LoadSideColumn {
  double rho;
  bool rigid;
  double K_nL, K_thetaL, K_R, K_w;
  C p1, p23, p45;
  double p6;
};

TEST(Thesis_6_14_2, LoadSideTable) {
  const std::vector<LoadSideColumn> table = {
      {40, false, 26.85, 8.991, 0.4334, 4.554, {-40, 0}, {-40, 40}, {-82, 314}, -859},
      {40, true, 26.33, 8.563, 0.4028, 4.231, {-39, 0}, {-39, 39}, {-83, 315}, -857},
      {56, false, 34.80, 16.47, 1.108, 8.483, {-56, 0}, {-56, 56}, {-55, 306}, -878},
      {56, true, 33.46, 14.83, 0.9447, 7.228, {-54, 0}, {-53, 52}, {-60, 308}, -875},
      {75, false, 42.88, 27.86, 2.536, 14.83, {-75, 0}, {-75, 75}, {-24, 301}, -898},
      {75, true, 39.91, 22.61, 1.835, 10.73, {-70, 0}, {-66, 65}, {-36, 303}, -891},
  };
  for (const auto& col : table) {
    SCOPED_TRACE(::testing::Message() << "rho " << col.rho << (col.rigid ? " rigid" : " elastic"));
    const auto d = make_design({.plant = "two-mass",
                                .structure = Structure::TwoMassLoad,
                                .poles = aligned3(col.rho),
                                .kw = "zi:" + std::to_string(-col.rho),
                                .rigid_design_model = col.rigid});
    EXPECT_TRUE(near_relative(d.gains.record.K_nL, col.K_nL, kTol));
    EXPECT_TRUE(near_relative(d.gains.record.K_theta, col.K_thetaL, kTol));
    EXPECT_TRUE(near_relative(d.gains.record.K_R, col.K_R, kTol));
    EXPECT_TRUE(near_relative(d.gains.record.K_w, col.K_w, kTol));
    EXPECT_TRUE(contains_poles(
        d.closed_loop_poles,
        {col.p1, col.p23, std::conj(col.p23), col.p45, std::conj(col.p45), C(col.p6, 0)}, kTol));
  }
  // Speed-limitation poles of the elastic designs.
  const std::vector<std::tuple<double, double, C, double>> limitation = {
      {40, -117, {-83, 326}, -859}, {56, -152, {-62, 327}, -878}, {75, -184, {-43, 331}, -898}};
  for (const auto& [rho, p1, p23, p4] : limitation) {
    const auto d = two_mass(Structure::TwoMassLoad, aligned3(rho), "zi:" + std::to_string(-rho));
    EXPECT_TRUE(contains_poles(speed_limit_poles(analyse_fixed_limit(d)),
                               {C(p1, 0), p23, std::conj(p23), C(p4, 0)}, kTol))
        << rho;
  }
}

TEST(Thesis_6_10_6, BlockedLoadPolesOfTheThreeStructures) {
  constexpr double kBlocked = 0.02;
  const auto complete = analyse_fixed_limit(two_mass(Structure::TwoMassComplete, aligned5(148)));
  EXPECT_TRUE(contains_poles(complete.blocked_load_poles,
                             {C(256, 0), C(-114, 0), C(-608, 0), C(-800, 0)}, kBlocked));
  const auto partial =
      analyse_fixed_limit(two_mass(Structure::TwoMassPartial, aligned4(148), "zi:-148"));
  EXPECT_TRUE(contains_poles(partial.blocked_load_poles,
                             {C(-35, 0), C(-299, 178), C(-299, -178), C(-800, 0)}, kBlocked));
  const auto load = analyse_fixed_limit(two_mass(Structure::TwoMassLoad, aligned3(56)));
  EXPECT_TRUE(
      contains_poles(load.blocked_load_poles, {C(-32, 72), C(-32, -72), C(-800, 0)}, kBlocked));
  for (const auto* a : {&complete, &partial, &load}) {
    int at_origin = 0;
    for (const auto& p : a->blocked_load_poles) {
      at_origin += std::abs(p) < 0.5 ? 1 : 0;  // n_L, theta_L, x_R
    }
    EXPECT_EQ(at_origin, 3);
  }
  // Only the complete structure is unstable with the load blocked.
  const auto max_real = [](const design::Roots& r) {
    double m = -INFINITY;
    for (const auto& p : r) {
      m = std::max(m, p.real());
    }
    return m;
  };
  EXPECT_GT(max_real(complete.blocked_load_poles), 200.0);
  EXPECT_LT(max_real(partial.blocked_load_poles), 1e-6);
  EXPECT_LT(max_real(load.blocked_load_poles), 1e-6);
}

design::DesignResult undamped_continuous(double rho) {
  return make_design({.plant = "two-mass",
                      .structure = Structure::TwoMassComplete,
                      .method = Method::Continuous,
                      .poles = aligned5(rho),
                      .kw = "pi",
                      .delta_0 = 0.0});
}

TEST(Thesis_6_8_4, UndampedContinuousCoefficients) {
  const auto p = *plant_models::preset("two-mass");
  const double rho = 148, T_M = p.T_M, T_L = p.T_L, T_th = p.T_theta, k_t = p.k_t;
  const auto result = undamped_continuous(rho);  // held: g refers into it
  const auto& g = *result.continuous_gains;
  EXPECT_TRUE(near_relative(g.record.K_mt,
                            45 * T_M * T_th / (4 * k_t) * rho * rho - (1 + T_M / T_L), 1e-9));
  EXPECT_TRUE(near_relative(g.record.K_nM, 5 * rho * T_M, 1e-9));  // (6.76c)
  EXPECT_TRUE(near_relative(
      g.record.K_nL, 55 * std::pow(rho, 3) * T_M * T_L * T_th / (4 * k_t) - 5 * rho * T_M, 1e-9));
  EXPECT_TRUE(
      near_relative(g.record.K_theta, 9 * std::pow(rho, 4) * T_M * T_L * T_th * T_th / k_t, 1e-9));
  EXPECT_TRUE(near_relative(g.record.K_R,
                            5 * std::pow(rho, 5) * T_M * T_L * T_th * T_th / (2 * k_t), 1e-9));
}

TEST(Thesis_6_8_5, SpeedLimitationPoleRatios) {
  for (const double rho : {100.0, 148.0}) {
    const auto a = analyse_fixed_limit(undamped_continuous(rho));
    for (const auto& l : a.limit_poles_continuous) {
      if (l.limiter == "speed") {
        EXPECT_TRUE(contains_poles(
            l.s, {C(-2.723 * rho, 0), C(-1.139 * rho, 1.938 * rho), C(-1.139 * rho, -1.938 * rho)},
            0.005))
            << rho;  // (6.77)
      }
    }
  }
}

TEST(Thesis_6_9_3_2, UndampedBlockedLoadBounds) {
  // p_56 = -5 rho/2 +- sqrt(k_t/(T_L T_theta) - 5 rho^2): complex for rho > 166, one pole
  // unstable for rho < 110.
  const auto non_zero = [](double rho) {
    design::Roots out;
    for (const auto& p :
         analyse_fixed_limit(undamped_continuous(rho)).blocked_load_poles_continuous) {
      if (std::abs(p) > 0.5) {  // the four poles at the origin (6.85) scatter numerically
        out.push_back(p);
      }
    }
    return out;
  };
  for (const double rho : {160.0, 170.0}) {
    const auto poles = non_zero(rho);
    ASSERT_EQ(poles.size(), 2u);
    EXPECT_EQ(poles[0].imag() != 0.0, rho > 166) << rho;
  }
  for (const double rho : {105.0, 115.0}) {
    const auto poles = non_zero(rho);
    ASSERT_EQ(poles.size(), 2u);
    EXPECT_EQ(std::max(poles[0].real(), poles[1].real()) > 0.0, rho < 110) << rho;
  }
}

TEST(Thesis_6_10_3, QuantizationMaxima) {
  // (6.96): 45.66 is the chapter-5 value of n_1q at T_E = 2 ms; 144 and 6.93 do not depend on T_E.
  const auto d = make_design({.plant = "two-mass",
                              .structure = Structure::TwoMassComplete,
                              .te = 2e-3,
                              .poles = aligned5(100)});
  const auto a = design::analyse(d, design::Limits{}, std::nullopt);
  for (const auto& [name, value] : a.quantization_maxima) {
    const double expected = name == "K_mt" ? 6.93 : name == "K_thetaL" ? 144.0 : 45.66;
    EXPECT_TRUE(near_relative(value, expected, 0.005)) << name;
  }
  EXPECT_EQ(a.quantization_maxima.size(), 4u);
}

}  // namespace
}  // namespace slimo
