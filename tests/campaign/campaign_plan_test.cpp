// The plan of a campaign: which values each run takes, the draws' distributions and their
// independence from the order the runs are made in.
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "campaign/campaign_plan.hpp"
#include "campaign/campaign_summary.hpp"

namespace slimo::campaign {
namespace {

CampaignPlan drawn(const std::string& draw, std::size_t samples, std::uint64_t seed = 1) {
  CampaignPlan plan;
  plan.draws.push_back(parse_draw(draw));
  plan.samples = samples;
  plan.seed = seed;
  check_plan(plan);
  return plan;
}

struct Moments {
  double mean = 0.0, sd = 0.0;
};

Moments moments_of(const CampaignPlan& plan) {
  std::vector<double> v;
  for (std::size_t run = 0; run < plan.runs(); ++run) {
    v.push_back(plan.values(run)[0]);
  }
  const double n = static_cast<double>(v.size());
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / n;
  double ss = 0.0;
  for (const double x : v) {
    ss += (x - mean) * (x - mean);
  }
  return {mean, std::sqrt(ss / (n - 1.0))};
}

TEST(CampaignPlan, TheGridRunsTheLastAxisFastestAndEachPointTheSamplesInARow) {
  CampaignPlan plan;
  plan.grid.push_back(design::make_grid_axis("--vary", "T_m", 0.2, 0.3, 0.05));
  plan.grid.push_back(design::make_grid_axis("--vary", "torque", 0.0, 0.1, 0.1));
  plan.draws.push_back(parse_draw("delay=uniform:0:0.001"));
  plan.samples = 2;
  check_plan(plan);
  EXPECT_EQ(plan.runs(), 3U * 2U * 2U);
  EXPECT_EQ(plan.names(), (std::vector<std::string>{"T_m", "torque", "delay"}));
  // run = (i_T_m * 2 + i_torque) * samples + sample
  const std::vector<double> run7 = plan.values(7);  // point 3: T_m 0.25, torque 0.1; sample 1
  EXPECT_DOUBLE_EQ(run7[0], 0.25);
  EXPECT_DOUBLE_EQ(run7[1], 0.1);
  EXPECT_EQ(plan.grid_index(7, 0), 1U);
  EXPECT_EQ(plan.grid_index(7, 1), 1U);
  EXPECT_NE(plan.values(6)[2], run7[2]);  // each sample its own draw
}

TEST(CampaignPlan, ADrawDependsOnTheSeedTheRunAndTheDrawAlone) {
  const CampaignPlan a = drawn("T_m=normal:0.278:0.03", 100, 7);
  CampaignPlan b = a;
  b.draws.push_back(parse_draw("k_t=uniform:8:12"));  // another draw beside it
  for (std::size_t run : {99U, 0U, 42U}) {            // in any order
    EXPECT_EQ(a.values(run)[0], b.values(run)[0]);
  }
  EXPECT_NE(a.values(3)[0], drawn("T_m=normal:0.278:0.03", 100, 8).values(3)[0]);
}

TEST(CampaignPlan, TheDistributionsHaveTheirMomentsAndTheirRange) {
  const std::size_t n = 20000;
  // The sample mean within 4 standard errors, the standard deviation within 4 % (chi
  // distribution's spread at n = 20000 is 0.5 %).
  const Moments normal = moments_of(drawn("x=normal:2:0.5", n));
  EXPECT_NEAR(normal.mean, 2.0, 4.0 * 0.5 / std::sqrt(n));
  EXPECT_NEAR(normal.sd, 0.5, 0.02);
  const Moments uniform = moments_of(drawn("x=uniform:1:3", n));
  EXPECT_NEAR(uniform.mean, 2.0, 4.0 * (2.0 / std::sqrt(12.0)) / std::sqrt(n));
  EXPECT_NEAR(uniform.sd, 2.0 / std::sqrt(12.0), 0.02);
  const CampaignPlan u = drawn("x=uniform:1:3", n);
  for (std::size_t run = 0; run < n; ++run) {
    const double x = u.values(run)[0];
    ASSERT_TRUE(x > 1.0 && x < 3.0) << x;
  }
  // lognormal:MEDIAN:SIGMA: ln x is normal(ln MEDIAN, SIGMA)
  CampaignPlan ln = drawn("x=lognormal:0.01:0.2", n);
  std::vector<double> logs;
  for (std::size_t run = 0; run < n; ++run) {
    logs.push_back(std::log(ln.values(run)[0]));
  }
  std::sort(logs.begin(), logs.end());
  EXPECT_NEAR(quantile(logs, 0.5), std::log(0.01), 4.0 * 1.25 * 0.2 / std::sqrt(n));
}

TEST(CampaignPlan, TheNormalQuantileInvertsTheDistributionFunction) {
  for (const double p : {1e-12, 1e-6, 0.001, 0.02425, 0.1, 0.5, 0.77, 0.97575, 0.999999}) {
    const double x = normal_quantile(p);
    const double back = 0.5 * std::erfc(-x / std::sqrt(2.0));
    EXPECT_NEAR(back / p, 1.0, 1e-12) << p;
  }
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-13);
}

TEST(CampaignPlan, BadDrawsAndPlansAreRefusedNamingWhatIsWrong) {
  const auto refused = [](const std::string& draw, const std::string& part) {
    try {
      (void)parse_draw(draw);
      ADD_FAILURE() << draw << " was taken";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  refused("T_m", "expected NAME=normal:MEAN:SD");
  refused("T_m=gauss:1:2", "'gauss' is none of normal, uniform, lognormal");
  refused("T_m=normal:1", "expected");
  refused("T_m=normal:1:-2", "SD must be >= 0");
  refused("T_m=normal:nan:1", "MEAN 'nan' is not a finite number");
  refused("T_m=uniform:3:1", "LO is above HI");
  refused("T_m=lognormal:0:1", "MEDIAN must be > 0");

  CampaignPlan none;
  EXPECT_THROW(check_plan(none), std::runtime_error);
  CampaignPlan twice;
  twice.grid.push_back(design::make_grid_axis("--vary", "T_m", 0.2, 0.3, 0.05));
  twice.draws.push_back(parse_draw("T_m=uniform:0.2:0.3"));
  EXPECT_THROW(check_plan(twice), std::runtime_error);
  CampaignPlan samples_without_draws;
  samples_without_draws.grid = twice.grid;
  samples_without_draws.samples = 5;
  EXPECT_THROW(check_plan(samples_without_draws), std::runtime_error);
  CampaignPlan huge;
  huge.draws = twice.draws;
  huge.samples = kMaxRuns + 1;
  EXPECT_THROW(check_plan(huge), std::runtime_error);
}

TEST(CampaignSummary, CountsTheOutcomesRanksTheWorstAndTakesQuantiles) {
  CampaignSummary s({"T_m"}, {"in_position_time_s"}, 0, 0, 4);
  s.add({0, {0.2}, "settled", "", {0.5}, ""});
  s.add({1, {0.3}, "settled", "", {0.7}, ""});
  s.add({2, {0.4}, "not_settled", "", {std::nullopt}, ""});
  s.add({3, {0.5}, "invalid", "", {std::nullopt}, "T_m out of range"});
  const nlohmann::json j = s.to_json();
  EXPECT_EQ(j["outcomes"]["settled"], 2);
  EXPECT_EQ(j["outcomes"]["invalid"], 1);
  EXPECT_DOUBLE_EQ(j["share_settled"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["quantiles"]["in_position_time_s"]["median"].get<double>(), 0.6);
  EXPECT_EQ(j["worst_runs"][0]["run"], 3);  // a run that could not be made,
  EXPECT_EQ(j["worst_runs"][1]["run"], 2);  // then one that did not settle,
  EXPECT_EQ(j["worst_runs"][2]["run"], 1);  // then the slowest settled
  EXPECT_EQ(j["worst_runs"][0]["reason"], "T_m out of range");
  EXPECT_TRUE(std::isnan(s.figure_values()[2]));
  EXPECT_DOUBLE_EQ(s.figure_values()[1], 0.7);
}

}  // namespace
}  // namespace slimo::campaign
