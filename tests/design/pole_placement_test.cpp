#include "design/pole_placement.hpp"

#include <random>

#include <gtest/gtest.h>

#include "design/design_error.hpp"
#include "tests/support/tolerance.hpp"

namespace slimo::design {
namespace {

using slimo::testing::contains_poles;

struct Random {
  std::mt19937 rng{20261214};
  Eigen::MatrixXd matrix(Eigen::Index n) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Eigen::MatrixXd m(n, n);
    for (Eigen::Index i = 0; i < m.size(); ++i) {
      m.data()[i] = u(rng);
    }
    return m;
  }
  Roots stable_poles(Eigen::Index n) {
    std::uniform_real_distribution<double> re(-3.0, -0.5), im(0.3, 2.0);
    Roots r;
    while (static_cast<Eigen::Index>(r.size()) + 2 <= n) {
      const Complex p(re(rng), im(rng));
      r.push_back(p);
      r.push_back(std::conj(p));
    }
    if (static_cast<Eigen::Index>(r.size()) < n) {
      r.emplace_back(re(rng), 0.0);
    }
    return r;
  }
};

TEST(StateFeedbackPlacement, GlobalPlacementImposesEveryPole) {
  Random random;
  for (Eigen::Index n = 2; n <= 6; ++n) {
    const Eigen::MatrixXd A = random.matrix(n);
    const Eigen::VectorXd b = random.matrix(n).col(0);
    const Roots poles = random.stable_poles(n);
    const auto r = place_state_feedback(A, b, poles);
    EXPECT_TRUE(contains_poles(r.closed_loop_poles, poles, 1e-8)) << n;
    EXPECT_TRUE(r.resulting_poles.empty());
  }
}

TEST(StateFeedbackPlacement, PartialPlacementMatchesTheDivisionMethod) {
  // With coefficients imposed (1.59-1.75): the chosen poles are imposed, the r others are the
  // roots of R (1.64) and agree with the eigenvalues of the closed loop.
  Random random;
  for (Eigen::Index n = 3; n <= 6; ++n) {
    const Eigen::MatrixXd A = random.matrix(n);
    const Eigen::VectorXd b = random.matrix(n).col(0);
    const std::vector<ImposedGain> imposed = {{1, 0.0}, {n - 1, 0.3}};
    const Roots poles = random.stable_poles(n - 2);
    const auto r = place_state_feedback(A, b, poles, imposed);
    EXPECT_EQ(r.k(1), 0.0);
    EXPECT_EQ(r.k(n - 1), 0.3);
    EXPECT_TRUE(contains_poles(r.closed_loop_poles, poles, 1e-7)) << n;
    EXPECT_TRUE(contains_poles(r.closed_loop_poles, r.resulting_poles, 1e-7)) << n;
    ASSERT_EQ(r.resulting_poles.size(), 2u);
    // Same gains by the rank-one characteristic polynomial: P(k) = p0 + adj_b k.
    const auto acp = affine_characteristic_polynomial(A, b);
    const Eigen::VectorXd P = acp.p0 + acp.adj_b * r.k.transpose();
    Eigen::VectorXd expected_P = polynomial_from_roots([&] {
      Roots all = poles;
      all.insert(all.end(), r.resulting_poles.begin(), r.resulting_poles.end());
      return all;
    }());
    EXPECT_LT((P - expected_P).norm(), 1e-8 * expected_P.norm()) << n;
  }
}

TEST(StateFeedbackPlacement, UncontrollableModeStaysAndTheRestIsPlaced) {
  // Two identical first-order lags driven by one input: one mode is uncontrollable (the
  // situation of the two speed lags of 6.10), so E does not exist; the division method places
  // the controllable poles and reports the fixed one.
  Eigen::MatrixXd A(3, 3);
  A << 0, 0, 0, 1, -2, 0, 1, 0, -2;
  Eigen::VectorXd b(3);
  b << 1, 0, 0;
  ASSERT_FALSE(is_controllable(A, b));
  EXPECT_TRUE(contains_poles(uncontrollable_modes(A, b), {Complex(-2, 0)}, 1e-9));
  EXPECT_THROW((void)canonical_transformation(A, b, 3), DesignError);
  const auto r = place_state_feedback(A, b, {Complex(-1, 1), Complex(-1, -1)}, {{1, 0.0}});
  EXPECT_TRUE(
      contains_poles(r.closed_loop_poles, {Complex(-1, 1), Complex(-1, -1), Complex(-2, 0)}, 1e-9));
  // Asking for the fixed mode to move is impossible: a clear error.
  EXPECT_THROW((void)place_state_feedback(A, b, {Complex(-1, 0), Complex(-3, 0), Complex(-4, 0)}),
               DesignError);
}

TEST(StateFeedbackPlacement, WrongPoleCountIsAnError) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2, 2);
  A(1, 0) = 1;
  Eigen::VectorXd b(2);
  b << 1, 0;
  try {
    (void)place_state_feedback(A, b, {Complex(-1, 0)});
    FAIL();
  } catch (const DesignError& e) {
    EXPECT_NE(std::string(e.what()).find("exactly 2 poles"), std::string::npos);
  }
}

TEST(SwitchingLawPlacement, OriginPoleImpliedAndFirstCoefficientOne) {
  // Rigid position plant (5.52): the switching law has poles 0, -80 +- j80 (5.58).
  Eigen::MatrixXd A(3, 3);
  const double T_a = 26.54e-3, r_a = 0.0307, T_m = 0.278, T_th = 6.316e-3;
  A << -1 / T_a, -1 / (r_a * T_a), 0, 1 / T_m, 0, 0, 0, 1 / T_th, 0;
  Eigen::VectorXd b(3);
  b << 1 / (r_a * T_a), 0, 0;
  const auto r = place_switching_law(A, b, {Complex(-80, 80), Complex(-80, -80)});
  EXPECT_DOUBLE_EQ(r.k(0), 1.0);  // (1.38)
  EXPECT_TRUE(contains_poles(r.closed_loop_poles,
                             {Complex(0, 0), Complex(-80, 80), Complex(-80, -80)}, 1e-9, 1e-7));
  EXPECT_NEAR(r.k(1), T_m * 160, 1e-9);           // (5.60b)
  EXPECT_NEAR(r.k(2), T_m * T_th * 12800, 1e-9);  // (5.60c)
}

TEST(SwitchingLawPlacement, PartialWithImposedZeroAndDivisionFallbackAgree) {
  Random random;
  for (Eigen::Index n = 3; n <= 5; ++n) {
    Eigen::MatrixXd A = random.matrix(n);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
    b(0) = 1.5;  // only x_1 is driven (4.2.3)
    const Roots poles = random.stable_poles(n - 2);
    const auto r = place_switching_law(A, b, poles, {{n - 1, 0.0}});
    EXPECT_DOUBLE_EQ(r.k(0), 1.0);
    EXPECT_EQ(r.k(n - 1), 0.0);
    EXPECT_TRUE(contains_poles(r.closed_loop_poles, poles, 1e-7)) << n;
    EXPECT_TRUE(contains_poles(r.closed_loop_poles, {Complex(0, 0)}, 0.0, 1e-6)) << n;
    EXPECT_TRUE(contains_poles(r.closed_loop_poles, r.resulting_poles, 1e-7)) << n;
  }
}

TEST(SwitchingLawPlacement, FirstCoefficientCannotBeImposed) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(2, 2);
  Eigen::VectorXd b(2);
  b << 1, 1;
  EXPECT_THROW((void)place_switching_law(A, b, {}, {{0, 0.0}}), DesignError);
}

}  // namespace
}  // namespace slimo::design
