// The sweep library: grid, shards, point evaluation, threads, summary, tables and merge.
#include "design/sensitivity_sweep.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "cli/sweep_options.hpp"
#include "design/design_error.hpp"
#include "design/sweep_table.hpp"
#include "tests/support/designs.hpp"
#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

namespace fs = std::filesystem;
using design::DesignError;
using design::GridAxis;
using design::make_grid_axis;
using design::Shard;
using design::shard_range;
using design::SweepGrid;

design::DesignResult complete_design() {
  return testing::make_design({.plant = "two-mass",
                               .structure = design::Structure::TwoMassComplete,
                               .poles = testing::aligned5(148)});
}

fs::path output(const std::string& name) {
  return fs::path(SLIMO_TEST_OUTPUT_DIR) / name;
}

TEST(SweepGrid, AxisIncludesHighEndWithinRounding) {
  const GridAxis a = make_grid_axis("--vary", "T_L", 0.006, 0.024, 0.0001);
  ASSERT_EQ(a.size, 181u);
  EXPECT_EQ(a.value(0), 0.006);
  EXPECT_EQ(a.value(180), 0.024);
  EXPECT_NEAR(a.value(60), 0.012, 1e-15);
  EXPECT_EQ(make_grid_axis("--scale-gain", "K_R", 0.5, 2.0, 0.05).size, 31u);
  EXPECT_EQ(make_grid_axis("--vary", "k_t", 5, 20, 0.5).size, 31u);
  EXPECT_EQ(make_grid_axis("--vary", "k_t", 5, 5, 0.5).size, 1u);
  const GridAxis partial_step = make_grid_axis("--vary", "k_t", 5, 6, 0.3);  // 5, 5.3, 5.6, 5.9
  ASSERT_EQ(partial_step.size, 4u);
  EXPECT_NEAR(partial_step.value(3), 5.9, 1e-12);
}

TEST(SweepGrid, AxisErrorsNameTheProblem) {
  const auto message = [](double lo, double hi, double step) {
    try {
      (void)make_grid_axis("--vary", "k_t", lo, hi, step);
    } catch (const DesignError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(2, 1, 0.1), "--vary k_t: LO = 2 is above HI = 1");
  EXPECT_EQ(message(1, 2, 0), "--vary k_t: STEP = 0 must be > 0");
  EXPECT_EQ(message(1, 2, -0.1), "--vary k_t: STEP = -0.1 must be > 0");
  EXPECT_EQ(message(1, INFINITY, 0.1), "--vary k_t: LO, HI and STEP must be finite numbers");
  EXPECT_EQ(message(0, 1e7, 1), "--vary k_t=0:10000000:1 holds more than 10000000 points");
  EXPECT_EQ(message(0, 1e7 - 1, 1), "no error");
}

TEST(SweepGrid, ProductGridRunsTheGainFastest) {
  SweepGrid g{make_grid_axis("--vary", "T_L", 0.01, 0.012, 0.001),
              make_grid_axis("--scale-gain", "K_R", 0.5, 1.0, 0.25)};
  ASSERT_EQ(g.size(), 9u);
  EXPECT_EQ(*g.at(0).parameter, 0.01);
  EXPECT_EQ(*g.at(0).scale, 0.5);
  EXPECT_EQ(*g.at(2).scale, 1.0);
  EXPECT_NEAR(*g.at(4).parameter, 0.011, 1e-15);
  EXPECT_EQ(*g.at(4).scale, 0.75);
  EXPECT_EQ(*g.at(8).parameter, 0.012);
  g.parameter = make_grid_axis("--vary", "k_t", 0, 9999, 1);
  g.gain = make_grid_axis("--scale-gain", "K_R", 0, 1000, 1);
  EXPECT_THROW(design::check_grid(g), DesignError);  // 10^4 * 1001 > 10^7
  EXPECT_THROW(design::check_grid(SweepGrid{}), DesignError);
}

TEST(SweepGrid, ShardsCoverTheGridOnceInContiguousBlocks) {
  for (const std::size_t points : {1u, 7u, 181u, 1000u}) {
    for (const std::size_t n : {1u, 2u, 3u, 8u, 200u}) {
      std::size_t next = 0;
      for (std::size_t i = 1; i <= n; ++i) {
        const auto r = shard_range(points, Shard{i, n});
        EXPECT_EQ(r.first, next) << points << " points, shard " << i << "/" << n;
        EXPECT_LE(r.size(), points / n + 1);
        next = r.last;
      }
      EXPECT_EQ(next, points);
    }
  }
  EXPECT_EQ(shard_range(10, {2, 4}).first, 2u);
  EXPECT_EQ(shard_range(10, {2, 4}).last, 5u);
}

TEST(SweepOptions, ParseAxisAndShard) {
  const auto a = cli::parse_grid_axis("T_L=0.006:0.024:0.0001", "--vary");
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->name, "T_L");
  EXPECT_EQ(a->size, 181u);
  EXPECT_FALSE(cli::parse_grid_axis("", "--vary").has_value());
  for (const char* bad : {"T_L", "T_L=1:2", "=1:2:0.1", "T_L=1:2:0.1:3", "T_L=1:x:0.1"}) {
    EXPECT_THROW((void)cli::parse_grid_axis(bad, "--vary"), std::runtime_error) << bad;
  }
  EXPECT_EQ(cli::parse_shard("3/8").index, 3u);
  EXPECT_EQ(cli::parse_shard("3/8").count, 8u);
  EXPECT_EQ(cli::parse_shard("").count, 1u);
  for (const char* bad : {"3", "0/2", "3/2", "1.5/2", "a/b", "1/0", "-1/2"}) {
    EXPECT_THROW((void)cli::parse_shard(bad), std::runtime_error) << bad;
  }
}

TEST(SensitivitySweep, TwoMassTimeConstantsKeepTheirSum) {
  const auto p = *plant_models::preset("two-mass");
  const auto q = design::varied_plant(p, "T_L", 0.024);
  EXPECT_EQ(q.T_L, 0.024);
  EXPECT_NEAR(q.T_M, 0.278 - 0.024, 1e-15);  // thesis fig. 6.12: T_M = 278 ms - T_L
  EXPECT_NEAR(design::varied_plant(p, "T_M", 0.27).T_L, 0.008, 1e-15);
  EXPECT_EQ(design::varied_plant(p, "k_t", 5).T_M, p.T_M);
  const auto rigid = *plant_models::preset("rigid");
  EXPECT_EQ(design::varied_plant(rigid, "T_m", 0.3).T_m, 0.3);
  try {
    (void)design::varied_plant(p, "T_L", 0.3);
    FAIL() << "no error";
  } catch (const DesignError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--vary T_L = 0.3: T_M = (T_M + T_L) - T_L = 0.278 - 0.3 = -0.022 must be > 0 (T_M "
              "+ T_L is held, thesis 6.11.2)");
  }
  EXPECT_THROW((void)design::varied_plant(p, "T_x", 1.0), DesignError);
}

TEST(SensitivitySweep, ScalingKiScalesTheOtherGainsByItsInverse) {
  design::Gains g;
  g.structure = design::Structure::TwoMassPartial;
  g.record.k_i = 1.0;
  g.record.K_nM = 30.0;
  g.record.K_R = 2.0;
  const auto k = design::scaled_gains(g, "k_i", 2.0);  // fig. 6.18
  EXPECT_EQ(k.record.k_i, 2.0);
  EXPECT_EQ(k.record.K_nM, 15.0);
  EXPECT_EQ(k.record.K_R, 1.0);
  const auto r = design::scaled_gains(g, "K_R", 0.5);
  EXPECT_EQ(r.record.K_R, 1.0);
  EXPECT_EQ(r.record.K_nM, 30.0);
  EXPECT_THROW((void)design::scaled_gains(g, "K_n", 2.0), DesignError);  // the rigid name
}

TEST(SensitivitySweep, UnknownNamesListTheKnownOnes) {
  const auto d = complete_design();
  try {
    (void)design::make_sensitivity_sweep(
        d, {std::nullopt, make_grid_axis("--scale-gain", "K_n", 1, 2, 1)});
    FAIL() << "no error";
  } catch (const DesignError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--scale-gain: the two-mass-complete design has no gain 'K_n' (gains: k_i, K_mt, "
              "K_nM, K_nL, K_thetaL, K_R, K_w)");
  }
  EXPECT_THROW((void)design::make_sensitivity_sweep(
                   d, {make_grid_axis("--vary", "T_m", 0.1, 0.2, 0.1), std::nullopt}),
               DesignError);  // T_m is a rigid-plant parameter
}

TEST(SensitivitySweep, NominalPointIsTheDesignedLoop) {
  const auto d = complete_design();
  const auto s = design::make_sensitivity_sweep(
      d, {make_grid_axis("--vary", "T_L", 0.011, 0.013, 0.001), std::nullopt});
  const auto poles = design::sweep_poles(s, 1);
  ASSERT_EQ(poles.size(), d.sampled_closed_loop_poles.size());
  for (std::size_t i = 0; i < poles.size(); ++i) {
    EXPECT_NEAR(std::abs(poles[i] - d.sampled_closed_loop_poles[i]), 0.0, 1e-6);
  }
}

TEST(SensitivitySweep, OutputOrderDoesNotDependOnThreads) {
  const auto s = design::make_sensitivity_sweep(
      complete_design(), {make_grid_axis("--vary", "T_L", 0.006, 0.024, 0.00001), std::nullopt});
  const auto collect = [&](unsigned jobs) {
    std::vector<std::pair<std::size_t, design::Roots>> out;
    design::run_sweep(s, {5, 1801}, jobs,
                      [&](std::size_t p, const design::Roots& r) { out.emplace_back(p, r); });
    return out;
  };
  const auto one = collect(1);
  ASSERT_EQ(one.size(), 1796u);
  EXPECT_EQ(one.front().first, 5u);
  EXPECT_EQ(one.back().first, 1800u);
  EXPECT_EQ(collect(3), one);
  EXPECT_EQ(collect(0), one);
}

TEST(SensitivitySweep, SummaryFindsTheUnstableRuns) {
  design::SweepSummary s;
  const design::Roots stable = {{-1.0, 0.0}}, unstable = {{-1.0, 0.0}, {0.5, 2.0}};
  for (std::size_t p = 0; p < 10; ++p) {
    s.add(p, (p >= 3 && p <= 4) || p == 8 ? unstable : stable);
  }
  EXPECT_EQ(s.points, 10u);
  EXPECT_EQ(s.stable, 7u);
  EXPECT_EQ(s.max_re, 0.5);
  ASSERT_EQ(s.unstable_runs.count(), 2u);
  ASSERT_EQ(s.unstable_runs.first().size(), 2u);
  EXPECT_EQ(s.unstable_runs.first()[0].first, 3u);
  EXPECT_EQ(s.unstable_runs.first()[0].last, 4u);
  EXPECT_EQ(s.unstable_runs.first()[1].first, 8u);
  EXPECT_EQ(s.unstable_runs.first()[1].last, 8u);
  EXPECT_TRUE(s.unstable_runs.last().empty());
  EXPECT_EQ(s.unstable_runs.omitted(), 0u);
}

// Every other point unstable: 500 runs, of which the first and the last five are kept.
TEST(SensitivitySweep, SummaryKeepsTheFirstAndLastRunsAndTheirCount) {
  design::SweepSummary s;
  const design::Roots stable = {{-1.0, 0.0}}, unstable = {{0.5, 0.0}};
  for (std::size_t p = 0; p < 1000; ++p) {
    s.add(p, p % 2 == 1 ? unstable : stable);
  }
  const auto& runs = s.unstable_runs;
  EXPECT_EQ(runs.count(), 500u);
  EXPECT_EQ(runs.omitted(), 490u);
  ASSERT_EQ(runs.first().size(), 5u);
  ASSERT_EQ(runs.last().size(), 5u);
  EXPECT_EQ(runs.first()[4].first, 9u);
  EXPECT_EQ(runs.last()[0].first, 991u);
  EXPECT_EQ(runs.last()[4].last, 999u);
}

// Writes the table of `shard` of a small T_L sweep; returns its path.
fs::path write_shard(const design::DesignResult& d, const SweepGrid& grid, Shard shard,
                     const std::string& name) {
  const auto s = design::make_sensitivity_sweep(d, grid);
  design::SweepTableInfo info;
  info.identity = design::sweep_identity(d, s.grid);
  info.grid = s.grid;
  info.poles_per_point = design::sweep_poles(s, 0).size();
  info.shard = shard;
  info.range = shard_range(grid.size(), shard);
  const fs::path path = output(name);
  design::SweepTableWriter writer(path, info.grid);
  design::run_sweep(s, info.range, 2,
                    [&](std::size_t p, const design::Roots& r) { writer.add(p, r); });
  writer.finish(info);
  return path;
}

std::string merge_error(const std::vector<fs::path>& shards) {
  try {
    (void)design::merge_sweep_tables(shards, output("merge_error.csv"));
  } catch (const DesignError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SweepTable, MergedShardsEqualTheWholeSweep) {
  const auto d = complete_design();
  const SweepGrid grid{make_grid_axis("--vary", "T_L", 0.006, 0.024, 0.001), std::nullopt};
  const auto whole = write_shard(d, grid, {1, 1}, "table_whole.csv");
  const auto a = write_shard(d, grid, {1, 3}, "table_1_3.csv");
  const auto b = write_shard(d, grid, {2, 3}, "table_2_3.csv");
  const auto c = write_shard(d, grid, {3, 3}, "table_3_3.csv");
  const auto merged = output("table_merged.csv");
  const auto summary = design::merge_sweep_tables({c, a, b}, merged);
  EXPECT_EQ(testing::slurp(merged), testing::slurp(whole));
  EXPECT_EQ(summary.points, 19u);
  ASSERT_EQ(summary.unstable_runs.count(), 1u);  // T_L = 20 ... 24 ms (fig. 6.12)
  EXPECT_EQ(summary.unstable_runs.first()[0].first, 14u);
  EXPECT_EQ(summary.unstable_runs.first()[0].last, 18u);
  const auto info = design::read_description(merged);
  EXPECT_EQ(info.shard.count, 1u);
  EXPECT_EQ(info.range.last, 19u);
  EXPECT_EQ(info.poles_per_point, 7u);

  EXPECT_EQ(merge_error({a, c}),
            "points 6 to 11 of 19 are in none of the shards given (point 6, T_L = 0.012): a "
            "shard is missing");
  EXPECT_EQ(merge_error({a, b, b, c}),
            "point 6, T_L = 0.012 is in two shards: " + b.string() + " and " + b.string());
  const auto other =
      write_shard(d, {make_grid_axis("--vary", "T_L", 0.006, 0.024, 0.002), std::nullopt}, {1, 2},
                  "table_other.csv");
  EXPECT_EQ(merge_error({a, other}), a.string() + " and " + other.string() +
                                         " are not shards of one sweep ('vary' differs)");
  std::ofstream(output("table_bare.csv")) << "point,value,re,im\n";
  EXPECT_EQ(merge_error({output("table_bare.csv")}),
            output("table_bare.csv").string() + ": no sweep description " +
                output("table_bare.csv").string() +
                ".sweep.json beside it (slimo sweep --out writes both)");
}

TEST(SweepTable, MergeRejectsATamperedTable) {
  const auto d = complete_design();
  const SweepGrid grid{make_grid_axis("--vary", "k_t", 5, 6, 0.5), std::nullopt};
  const auto a = write_shard(d, grid, {1, 1}, "table_tampered.csv");
  std::string text = testing::slurp(a);
  text.erase(text.rfind('\n', text.size() - 2) + 1);  // drop the last pole of the last point
  std::ofstream(a) << text;
  EXPECT_EQ(merge_error({a}), a.string() + ": point 2 has 6 rows, not 7 (one per pole)");
}

}  // namespace
}  // namespace slimo
