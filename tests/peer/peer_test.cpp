// slimo's pole placement and ZOH discretization against an independent peer (scipy).
#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "design/pole_placement.hpp"
#include "design/zero_order_hold.hpp"

namespace slimo::design {
namespace {

nlohmann::json peer_cases() {
  const char* path = std::getenv("SLIMO_PEER_JSON");
  if (path == nullptr) {
    ADD_FAILURE() << "SLIMO_PEER_JSON is not set: run through ctest (the scipy fixture)";
    return nlohmann::json::array();
  }
  std::ifstream f(path);
  if (!f) {
    ADD_FAILURE() << "cannot read " << path << ": the scipy peer did not run";
    return nlohmann::json::array();
  }
  return nlohmann::json::parse(f)["cases"];
}

Eigen::MatrixXd matrix(const nlohmann::json& j) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(j.size()), static_cast<Eigen::Index>(j[0].size()));
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index k = 0; k < m.cols(); ++k) {
      m(i, k) = j[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)].get<double>();
    }
  }
  return m;
}

Eigen::VectorXd vector(const nlohmann::json& j) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    v(i) = j[static_cast<std::size_t>(i)].get<double>();
  }
  return v;
}

Roots roots(const nlohmann::json& j) {
  Roots r;
  for (const auto& p : j) {
    r.emplace_back(p[0].get<double>(), p[1].get<double>());
  }
  return r;
}

double relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / b.norm();
}

TEST(ScipyPeer, PolePlacementZohAndSwitchingLawAgreeTo1e8) {
  const auto cases = peer_cases();
  ASSERT_GE(cases.size(), 16u);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& c = cases[i];
    SCOPED_TRACE(::testing::Message() << "case " << i << ", order " << c["b"].size());
    const Eigen::MatrixXd A = matrix(c["A"]);
    const auto placed = place_state_feedback(A, vector(c["b"]), roots(c["poles"]));
    EXPECT_LT(relative(placed.k.transpose(), vector(c["K"])), 1e-8);
    const Eigen::MatrixXd B = vector(c["b"]);
    const auto d = zero_order_hold(A, B, c["T"].get<double>());
    EXPECT_LT(relative(d.F, matrix(c["F"])), 1e-8);
    EXPECT_LT(relative(d.H, vector(c["H"])), 1e-8);
    const auto law = place_switching_law(A, vector(c["b_sliding"]), roots(c["sliding_poles"]));
    EXPECT_LT(relative(law.k.transpose(), vector(c["k_sliding"])), 1e-8);
  }
}

}  // namespace
}  // namespace slimo::design
