// Thesis chapter 5 (rigid DC-motor bench): every published design number, with tolerances.
// Relative tolerance 0.5 % unless noted (the thesis prints four significant digits).
#include <gtest/gtest.h>

#include "design/design_analysis.hpp"
#include "design/speed_limit_segments.hpp"
#include "tests/support/designs.hpp"
#include "tests/support/tolerance.hpp"

namespace slimo {
namespace {

using design::Method;
using design::Structure;
using testing::aligned3;
using testing::contains_poles;
using testing::DesignSpec;
using testing::make_design;
using testing::near_relative;
using C = std::complex<double>;

constexpr double kTol = 0.005;
constexpr double kRho = 160.0 / 3.0;

design::DesignResult continuous(Structure s, const std::string& poles,
                                const std::string& kw = "zi") {
  return make_design({.structure = s, .method = Method::Continuous, .poles = poles, .kw = kw});
}

TEST(Thesis_5_4_6, SpeedControlPoleAtMinus160) {
  const auto d = continuous(Structure::Speed, "-160");
  EXPECT_TRUE(near_relative(d.continuous_gains->record.K_nM, 44.48, kTol));
  EXPECT_TRUE(near_relative(d.continuous_gains->record.K_w, 44.48, kTol));  // k_wn = k_n (5.32)
  EXPECT_DOUBLE_EQ(d.continuous_gains->record.k_i, 1.0);
}

TEST(Thesis_Fig_5_8, SpeedControlGainsScaleWithThePole) {
  EXPECT_TRUE(near_relative(continuous(Structure::Speed, "-80").continuous_gains->record.K_nM,
                            22.24, kTol));
  EXPECT_TRUE(near_relative(continuous(Structure::Speed, "-40").continuous_gains->record.K_nM,
                            11.12, kTol));
}

TEST(Thesis_5_5_6, PositionWithoutIntegrator) {
  const auto d = continuous(Structure::Position, "-80+80j");
  EXPECT_TRUE(near_relative(d.continuous_gains->record.K_nM, 44.48, kTol));
  EXPECT_TRUE(near_relative(d.continuous_gains->record.K_theta, 22.48, kTol));
  EXPECT_TRUE(near_relative(d.continuous_gains->record.K_w, 22.48, kTol));  // (5.62)
}

TEST(Thesis_Fig_5_13, PositionGainsForSlowerPoles) {
  const auto b = continuous(Structure::Position, "-40+40j");
  EXPECT_TRUE(near_relative(b.continuous_gains->record.K_nM, 22.24, kTol));
  EXPECT_TRUE(near_relative(b.continuous_gains->record.K_theta, 5.618, kTol));
  const auto c = continuous(Structure::Position, "-20+20j");
  EXPECT_TRUE(near_relative(c.continuous_gains->record.K_nM, 11.12, kTol));
  EXPECT_TRUE(near_relative(c.continuous_gains->record.K_theta, 1.405, kTol));
}

TEST(Thesis_5_7_10_2, PositionWithIntegratorContinuous) {
  const auto xr = continuous(Structure::PositionIntegrator, aligned3(kRho), "xR");
  const auto& g = *xr.continuous_gains;
  EXPECT_TRUE(near_relative(g.record.K_nM, 44.48, kTol));
  EXPECT_TRUE(near_relative(g.record.K_theta, 19.98, kTol));
  EXPECT_TRUE(near_relative(g.record.K_R, 532.74, kTol));
  EXPECT_TRUE(near_relative(g.record.K_w, 19.98, kTol));  // x_R = 0 at rest (5.134)
  const auto pi = continuous(Structure::PositionIntegrator, aligned3(kRho), "pi");
  EXPECT_TRUE(near_relative(pi.continuous_gains->record.K_w, 9.99, kTol));  // (5.135)
  EXPECT_TRUE(
      contains_poles(pi.closed_loop_poles, {C(-kRho, 0), C(-kRho, kRho), C(-kRho, -kRho)}, 1e-6));
}

TEST(Thesis_Fig_5_29, HybridCoefficientsUncorrectedAndPseudoContinuous) {
  const auto uncorrected = continuous(Structure::PositionIntegrator, aligned3(kRho), "pi");
  EXPECT_TRUE(near_relative(uncorrected.gains.record.K_R, 1.332, kTol));  // curve b
  EXPECT_TRUE(near_relative(uncorrected.gains.record.K_theta, 19.98, kTol));
  EXPECT_TRUE(near_relative(uncorrected.gains.record.K_w, 9.99, kTol));
  for (const auto& [te, K_R, K_theta, K_w] :
       {std::tuple{2.5e-3, 1.332, 20.65, 10.66}, std::tuple{7.5e-3, 3.996, 21.98, 11.99}}) {
    const auto d = make_design({.method = Method::PseudoContinuous,
                                .te = te,
                                .poles = aligned3(kRho),
                                .kw = "pi"});  // curves c, e (3.21)
    EXPECT_TRUE(near_relative(d.gains.record.K_R, K_R, kTol)) << te;
    EXPECT_TRUE(near_relative(d.gains.record.K_nM, 44.48, kTol)) << te;
    EXPECT_TRUE(near_relative(d.gains.record.K_theta, K_theta, kTol)) << te;
    EXPECT_TRUE(near_relative(d.gains.record.K_w, K_w, kTol)) << te;
  }
}

TEST(Thesis_5_7_12_3, SampledDesign) {
  for (const auto& [te, K_R, K_n, K_theta, K_w] :
       {std::tuple{2.5e-3, 1.091, 39.91, 17.50, 8.774},
        std::tuple{7.5e-3, 2.208, 32.59, 13.47, 6.698}}) {
    const auto d = make_design({.te = te, .poles = aligned3(kRho), .kw = "zi"});
    EXPECT_TRUE(near_relative(d.gains.record.K_R, K_R, kTol)) << te;
    EXPECT_TRUE(near_relative(d.gains.record.K_nM, K_n, kTol)) << te;
    EXPECT_TRUE(near_relative(d.gains.record.K_theta, K_theta, kTol)) << te;
    EXPECT_TRUE(near_relative(d.gains.record.K_w, K_w, 0.01)) << te;  // 1 %
    EXPECT_TRUE(contains_poles(d.closed_loop_poles,  // imposed as -53.333333 (6 digits)
                               {C(-kRho, 0), C(-kRho, kRho), C(-kRho, -kRho)}, 1e-7));
    const auto xr = make_design({.te = te, .poles = aligned3(kRho), .kw = "xR"});
    EXPECT_TRUE(near_relative(xr.gains.record.K_w, d.gains.record.K_theta, 1e-9));  // (5.134)
  }
}

TEST(Thesis_Fig_5_30, UncorrectedRealPoleIsFasterAtSmallSamplingPeriods) {
  // Continuous coefficients in the sampled loop at T_E = 2.5 ms: the real pole moves left of
  // -rho (fig. 5.30 a), the pseudo-continuous correction moves it less (b).
  const auto a = continuous(Structure::PositionIntegrator, aligned3(kRho), "pi");
  const auto b =
      make_design({.method = Method::PseudoContinuous, .poles = aligned3(kRho), .kw = "pi"});
  const auto real_pole = [](const design::Roots& poles) {
    for (const auto& p : poles) {
      if (p.imag() == 0.0) {
        return p.real();
      }
    }
    return 0.0;
  };
  EXPECT_LT(real_pole(a.sampled_closed_loop_poles), -kRho);
  EXPECT_LT(real_pole(a.sampled_closed_loop_poles), real_pole(b.sampled_closed_loop_poles));
}

TEST(Thesis_Fig_5_22, IdealBrakingCharacteristicAndShiftedCorners) {
  const double T_m = 0.278, T_theta = 6.316e-3;
  const std::vector<std::tuple<double, double, double>> table = {
      {1.0, 22.01, 24.2}, {0.9, 17.83, 19.6}, {0.8, 14.08, 15.5},  {0.7, 10.78, 11.9},
      {0.6, 7.923, 8.7},  {0.5, 5.502, 6.1},  {0.4, 3.521, 3.9},   {0.3, 1.981, 2.2},
      {0.2, 0.880, 1.0},  {0.1, 0.220, 0.24}, {0.05, 0.055, 0.061}};
  for (const auto& [n, ideal, shifted] : table) {
    const double e = design::ideal_braking_error(n, T_m, T_theta, 1.0, 1.0);  // (5.93)
    EXPECT_TRUE(near_relative(e, ideal, kTol)) << n;
    EXPECT_TRUE(
        near_relative(design::ideal_braking_error(n, T_m, T_theta, 1.0, 0.9), shifted, 0.05))
        << n;  // shifted column within 5 %
  }
  // Generated segments for n_max = 0.8, k_n = 40, m_r,max = 1: corners of the 2/3/6 columns.
  const std::vector<std::pair<int, std::vector<double>>> columns = {
      {2, {15.5}}, {3, {3.9, 15.5}}, {6, {0.061, 0.24, 1.0, 3.9, 15.5}}};
  for (const auto& [count, corners] : columns) {
    design::SegmentRequest r;
    r.k_mn = 40.0;
    r.n_max = 0.8;
    r.count = count;
    const auto segments = design::speed_limit_segments(r);
    ASSERT_EQ(segments.size(), static_cast<std::size_t>(count));
    EXPECT_TRUE(near_relative(segments.front().c, 0.025, 1e-12));  // k_i/k_n at e = 0
    for (std::size_t j = 0; j < corners.size(); ++j) {
      EXPECT_TRUE(near_relative(segments[j + 1].e_start, corners[j], 0.05)) << count << " " << j;
    }
    EXPECT_EQ(segments.back().p, 0.0);
    EXPECT_EQ(segments.back().c, 0.8);
  }
}

TEST(Thesis_5_6_10, PolesOnTheSixSpeedSegments) {
  // Six segments of fig. 5.22 (table corners) with the design of 5.5.6 (k_n = 44.48).
  const auto d = continuous(Structure::Position, "-80+80j");
  const std::vector<std::pair<double, double>> corners = {{0, 0.025}, {0.061, 0.05}, {0.24, 0.1},
                                                          {1.0, 0.2}, {3.9, 0.4},    {15.5, 0.8}};
  design::Limits limits;
  limits.speed_limit = design::SpeedLimitMode::Segments;
  for (std::size_t j = 0; j + 1 < corners.size(); ++j) {
    const double p =
        (corners[j + 1].second - corners[j].second) / (corners[j + 1].first - corners[j].first);
    limits.segments.push_back({corners[j].first, corners[j].second - p * corners[j].first, p});
  }
  limits.segments.push_back({15.5, 0.8, 0.0});
  const auto a = design::analyse(d, limits, std::nullopt);
  std::vector<design::Roots> poles;
  for (const auto& l : a.limit_poles_continuous) {
    if (l.limiter == "speed") {
      poles.push_back(l.s);
    }
  }
  ASSERT_EQ(poles.size(), 6u);
  EXPECT_TRUE(contains_poles(poles[0], {C(-80, 63.09), C(-80, -63.09)}, kTol));
  EXPECT_TRUE(contains_poles(poles[1], {C(-80, 25.99), C(-80, -25.99)}, kTol));
  EXPECT_TRUE(contains_poles(poles[3], {C(-11.8, 0), C(-148.2, 0)}, kTol));
  EXPECT_TRUE(contains_poles(poles[4], {C(-5.7, 0), C(-154.3, 0)}, 0.01));
  EXPECT_TRUE(contains_poles(poles[5], {C(0, 0), C(-160, 0)}, kTol, 1e-5));  // 0 is double
  for (const auto& segment_poles : poles) {  // the sum of the poles stays -160 (5.81c)
    std::complex<double> sum = 0;
    for (const auto& p : segment_poles) {
      sum += p;
    }
    EXPECT_NEAR(sum.real(), -160.0, 1e-6);
  }
}

TEST(Thesis_5_4_8, TimeOutOfSlidingModeEstimates) {
  design::Limits limits;
  // (5.37): n_c = 0.02 for p_2 = -160 / -80 / -40 -> 0.72 / 0.36 / 0.18 ms.
  for (const auto& [pole, t_hg] :
       {std::pair{"-160", 0.72e-3}, std::pair{"-80", 0.36e-3}, std::pair{"-40", 0.18e-3}}) {
    const auto a = design::analyse(continuous(Structure::Speed, pole), limits, 0.02);
    EXPECT_TRUE(near_relative(*a.t_hg_step_s, t_hg, 0.02)) << pole;
  }
  // (5.63): theta_c = 0.04 for -80+-j80 / -40+-j40 / -20+-j20 -> 0.73 / 0.18 / 0.046 ms.
  for (const auto& [poles, t_hg] : {std::pair{"-80+80j", 0.73e-3}, std::pair{"-40+40j", 0.18e-3},
                                    std::pair{"-20+20j", 0.046e-3}}) {
    const auto a = design::analyse(continuous(Structure::Position, poles), limits, 0.04);
    EXPECT_TRUE(near_relative(*a.t_hg_step_s, t_hg, 0.02)) << poles;
  }
  // (5.46): entering current limitation at i_max = 1 -> 0.81 ms.
  const auto a = design::analyse(continuous(Structure::Speed, "-160"), limits, 0.1);
  EXPECT_TRUE(near_relative(a.t_hg_max_s, 0.81e-3, 0.01));
  EXPECT_DOUBLE_EQ(*a.t_hg_step_s, a.t_hg_max_s);
}

TEST(Thesis_5_3, MaximumSwitchingFrequencyAboutThreeKilohertz) {
  const auto a =
      design::analyse(continuous(Structure::Speed, "-160"), design::Limits{}, std::nullopt);
  EXPECT_TRUE(near_relative(a.f_c_max_hz, 3000.0, 0.05));  // (1.77) with Delta_sh = 0.1
}

TEST(Thesis_5_4_6, QuantizationMaximaAtTwoMilliseconds) {
  // n_1q = T_theta/(N_cap T_E) = 2.19e-3 at T_E = 2 ms: k_n,max = 45.66, k_theta,max = 144.
  const auto d = make_design({.structure = Structure::Position,
                              .method = Method::Continuous,
                              .te = 2e-3,
                              .poles = "-80+80j"});
  const auto a = design::analyse(d, design::Limits{}, std::nullopt);
  ASSERT_EQ(a.quantization_maxima.size(), 2u);
  EXPECT_TRUE(near_relative(a.quantization_maxima[0].second, 45.66, kTol));
  EXPECT_TRUE(near_relative(a.quantization_maxima[1].second, 144.0, kTol));
}

TEST(Thesis_4_6_7, CorrectedIntegratorPoleAtTheOrigin) {
  const auto d = make_design({.poles = aligned3(kRho)});
  const auto a = design::analyse(d, design::Limits{}, std::nullopt);
  EXPECT_EQ(a.integrator_correction_z, 0.0);  // z_0 = 1 - k_ci K_R, k_ci = 1/K_R (4.55)
  // In current limitation the mechanical double integrator remains: z = 1, 1 (s = 0, 0).
  EXPECT_TRUE(contains_poles(a.limit_poles[0].z, {C(1, 0), C(1, 0)}, 1e-9));
}

}  // namespace
}  // namespace slimo
