// Thesis 6.11 and 6.13: the sensitivity of the complete (6.10.5, rho = 148) and partial
// (6.12.2) hybrid position loops of the two-mass axis, T_E = 2.5 ms, speeds by difference in
// their pseudo-continuous model (6.11.2). The loci of figs 6.10-6.12 and 6.20-6.22 are not in
// the text; what the text states about them is checked: pole positions within 2 %, the
// thesis' rounded readings ("nearly 30 %", "by half") within the band stated at each test.
#include <gtest/gtest.h>

#include "design/sensitivity_sweep.hpp"
#include "tests/support/designs.hpp"
#include "tests/support/tolerance.hpp"

namespace slimo {
namespace {

using design::Roots;
using design::Structure;
using testing::contains_poles;
using C = std::complex<double>;

constexpr double kTol = 0.02;
constexpr double kRho = 148.0;

design::DesignResult complete() {
  return testing::make_design({.plant = "two-mass",
                               .structure = Structure::TwoMassComplete,
                               .poles = testing::aligned5(kRho)});
}

design::DesignResult partial() {
  return testing::make_design({.plant = "two-mass",
                               .structure = Structure::TwoMassPartial,
                               .poles = testing::aligned4(kRho),
                               .kw = "zi:-148"});
}

// The poles at every point of NAME = LO ... HI (STEP), in order.
std::vector<Roots> locus(const design::DesignResult& d, design::SweepGrid grid) {
  const auto sweep = design::make_sensitivity_sweep(d, std::move(grid));
  std::vector<Roots> out;
  design::run_sweep(sweep, {0, sweep.grid.size()}, 0,
                    [&](std::size_t, const Roots& poles) { out.push_back(poles); });
  return out;
}

std::vector<Roots> parameter_locus(const design::DesignResult& d, const std::string& name,
                                   double lo, double hi, double step) {
  return locus(d, {design::make_grid_axis("--vary", name, lo, hi, step), std::nullopt});
}

Roots at_parameter(const design::DesignResult& d, const std::string& name, double value) {
  return parameter_locus(d, name, value, value, 1.0).front();
}

Roots at_scale(const design::DesignResult& d, const std::string& gain, double factor) {
  return locus(d, {std::nullopt, design::make_grid_axis("--scale-gain", gain, factor, factor, 1.0)})
      .front();
}

double slowest(const Roots& poles) {
  return design::largest_real_part(poles);
}

// Figs 6.10-6.12, 6.20-6.22: delta_0 = 0 ... 1 (0.025), k_t = 5 ... 20 (0.5),
// T_L = 6 ... 24 ms (0.1 ms) with T_M = 278 ms - T_L.
struct Figure {
  const char* name;
  double lo, hi, step;
};
constexpr Figure kFigures[] = {
    {"delta_0", 0.0, 1.0, 0.025}, {"k_t", 5.0, 20.0, 0.5}, {"T_L", 0.006, 0.024, 0.0001}};

TEST(Thesis_6_11_2, SeventhPoleStaysAtMinus2OverTE) {
  // "pour les trois cas, le septième pôle se trouve en p7 = -800 = -2/T_E" (6.11.2, 6.13.2).
  for (const auto& d : {complete(), partial()}) {
    for (const auto& f : kFigures) {
      for (const auto& poles : parameter_locus(d, f.name, f.lo, f.hi, f.step)) {
        ASSERT_TRUE(contains_poles(poles, {C(-800, 0)}, kTol)) << f.name;
      }
    }
  }
}

TEST(Thesis_6_11_2, Fig6_12_CompleteStructureUnstableForTL24ms) {
  const auto d = complete();
  // Nominal T_L = 12 ms: the design of 6.10.5 (five aligned poles, p6 = -120, p7 = -800).
  const Roots nominal = at_parameter(d, "T_L", 0.012);
  EXPECT_TRUE(contains_poles(
      nominal,
      {C(-148, 0), C(-148, 74), C(-148, -74), C(-148, 148), C(-148, -148), C(-120, 0), C(-800, 0)},
      kTol));
  EXPECT_LT(slowest(nominal), 0.0);
  // "le système réglé devient même instable pour T_L = 24 ms" (6.11.4).
  EXPECT_GT(slowest(at_parameter(d, "T_L", 0.024)), 0.0);
}

TEST(Thesis_6_11_4, CompleteStructureLosesNearly30PercentDampingFor0_1msOnTL) {
  // "une variation de -0.1 ms [...] sur T_L provoque une diminution de l'amortissement absolu
  // de près de 30 % (de -148 à -105)". slimo finds -105.9 at T_L = 12.1 ms and -98.5 at 11.9 ms
  // (the slowest pole): -105 within 2 % on the +0.1 ms side, and both sides lose 25-35 % of
  // rho = 148.
  const auto d = complete();
  EXPECT_TRUE(testing::near_relative(slowest(at_parameter(d, "T_L", 0.0121)), -105.0, kTol));
  for (const double t_l : {0.0119, 0.0121}) {
    const double loss = 1.0 + slowest(at_parameter(d, "T_L", t_l)) / kRho;
    EXPECT_GT(loss, 0.25) << t_l;
    EXPECT_LT(loss, 0.35) << t_l;
  }
}

TEST(Thesis_6_11_4, Fig6_10_CompleteStructureStableForEveryDamping) {
  // "Dans tous les cas, la stabilité est garantie" (delta_0 = 0 ... 1).
  for (const auto& poles : parameter_locus(complete(), "delta_0", 0.0, 1.0, 0.025)) {
    EXPECT_LT(slowest(poles), 0.0);
  }
  // "Im{p1,2} ~ 2 Re{p1,2}" for delta_0 = 1: a pair -63.4 +- j112.4 (ratio 1.77; the thesis
  // reads the ratio off its figure, checked within 2 +- 25 %). At delta_0 = 0 slimo finds the
  // pairs -81.5 +- j70.7 and -47.7 +- j287: that end of the statement is not reproduced.
  bool found = false;
  for (const auto& p : at_parameter(complete(), "delta_0", 1.0)) {
    const double ratio = std::abs(p.imag() / p.real());
    found = found || (p.imag() > 0 && ratio > 1.5 && ratio < 2.5);
  }
  EXPECT_TRUE(found);
}

TEST(Thesis_6_11_4, Fig6_11_StiffnessChangesTheOscillations) {
  const auto d = complete();
  // More elastic (k_t = 5): dominant oscillations with the absolute damping degraded.
  const Roots soft = at_parameter(d, "k_t", 5.0);
  const auto dominant =
      *std::max_element(soft.begin(), soft.end(), [](C a, C b) { return a.real() < b.real(); });
  EXPECT_GT(dominant.real(), -kRho / 2);
  EXPECT_GT(std::abs(dominant.imag()), 2 * std::abs(dominant.real()));
  // Stiffer (k_t = 20): fast oscillations (|Im| > 300 rad/s) with a good relative damping.
  bool fast_damped = false;
  for (const auto& p : at_parameter(d, "k_t", 20.0)) {
    fast_damped = fast_damped || (std::abs(p.imag()) > 300 && -p.real() / std::abs(p) > 0.5);
  }
  EXPECT_TRUE(fast_damped);
}

TEST(Thesis_6_11_4, FivePercentOnACoefficientHalvesTheAbsoluteDamping) {
  // "L'amortissement absolu diminue de moitié pour une variation de +-5 % des coefficients
  // (k_mt, k_nMm, k_nLm, k_thetaL et k_i)": slimo finds a loss of 43-60 % of rho; "de moitié"
  // is checked as 50 +- 15 %.
  const auto d = complete();
  for (const char* gain : {"K_mt", "K_nM", "K_nL", "K_thetaL", "k_i"}) {
    for (const double f : {0.95, 1.05}) {
      const double loss = 1.0 + slowest(at_scale(d, gain, f)) / kRho;
      EXPECT_GT(loss, 0.35) << gain << " x " << f;
      EXPECT_LT(loss, 0.65) << gain << " x " << f;
    }
  }
}

TEST(Thesis_6_13_2, Fig6_20_22_PartialStructureStaysStable) {
  const auto d = partial();
  // 6.12.2: p1,2 = -148 +- j74, p3,4 = -148 +- j148, p5,6 = -147 +- j233, p7 = -800.
  EXPECT_TRUE(contains_poles(at_parameter(d, "T_L", 0.012),
                             {C(-148, 74), C(-148, 148), C(-147, 233), C(-800, 0)}, kTol));
  for (const auto& f : kFigures) {
    // delta_0 from 0.025: for the undamped screw (delta_0 = 0) slimo finds a weakly unstable
    // pair +5.8 +- j333, on which the thesis says nothing.
    const double lo = f.lo == 0.0 ? f.step : f.lo;
    for (const auto& poles : parameter_locus(d, f.name, lo, f.hi, f.step)) {
      ASSERT_LT(slowest(poles), 0.0) << f.name;
    }
  }
}

TEST(Thesis_6_13_4, PartialStructureFarLessSensitiveToTL) {
  // "La différence est frappante pour la sensibilité à la variation de T_L (fig. 6.12 et
  // 6.22)": at T_L = 12 +- 0.1 ms the partial loop keeps its slowest pole within 5 % of
  // rho (slimo: -144.0, -144.1) where the complete one loses more than 25 %.
  for (const double t_l : {0.0119, 0.0121}) {
    EXPECT_LT(slowest(at_parameter(partial(), "T_L", t_l)), -0.95 * kRho) << t_l;
    EXPECT_GT(slowest(at_parameter(complete(), "T_L", t_l)), -0.75 * kRho) << t_l;
  }
}

TEST(Thesis_6_13_4, PartialStructureLessSensitiveToCoefficients) {
  // "ces sensibilités sont moindres dans le cas sans contre-réaction de m_t": for +-5 % on
  // every coefficient both loops have, the partial loop's slowest pole stays further left.
  for (const char* gain : {"K_nM", "K_nL", "K_thetaL", "K_R", "k_i"}) {
    for (const double f : {0.95, 1.05}) {
      EXPECT_LT(slowest(at_scale(partial(), gain, f)), slowest(at_scale(complete(), gain, f)))
          << gain << " x " << f;
    }
  }
}

}  // namespace
}  // namespace slimo
