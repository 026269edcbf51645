// The command-line contract of `slimo sweep`: the table, shards and merge, plots, errors.
#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

namespace fs = std::filesystem;
using testing::run_slimo;
using testing::slurp;

const std::string kComplete =
    "sweep --plant two-mass --structure two-mass-complete --te 0.0025 "
    "--poles=-148,-148+74j,-148+148j ";

std::string out(const std::string& name) {
  return (fs::path(SLIMO_TEST_OUTPUT_DIR) / name).string();
}

std::size_t lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

TEST(SweepCli, TableHasOneRowPerPointAndPole) {
  const auto r =
      run_slimo(kComplete + "--vary T_L=0.006:0.024:0.001 --json --out " + out("cli_sweep.csv"));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string table = slurp(out("cli_sweep.csv"));
  EXPECT_EQ(table.substr(0, table.find('\n')), "point,value,re,im");
  EXPECT_EQ(lines(table), 1 + 19 * 7);
  EXPECT_NE(table.find("\n6,0.012,-148,148\n"), std::string::npos);  // the imposed poles
  const auto j = r.json();
  EXPECT_EQ(j["points"], 19);
  EXPECT_EQ(j["poles_per_point"], 7);
  EXPECT_EQ(j["stable"], false);
  EXPECT_EQ(j["unstable_points"], 5);
  EXPECT_NEAR(j["first_unstable"]["T_L"].get<double>(), 0.020, 1e-12);
  EXPECT_GT(j["max_re"].get<double>(), 0.0);
  EXPECT_TRUE(fs::exists(out("cli_sweep.csv.sweep.json")));
}

TEST(SweepCli, MergedShardsEqualTheUnshardedRun) {
  const std::string sweep = kComplete + "--vary k_t=5:20:0.5 --scale-gain K_R=0.9:1.1:0.1 ";
  const auto whole = run_slimo(sweep + "--jobs 1 --out " + out("cli_whole.csv"));
  ASSERT_EQ(whole.status, 0) << whole.err;
  std::string shards;
  for (int i = 1; i <= 4; ++i) {
    const std::string file = out("cli_shard_" + std::to_string(i) + ".csv");
    const auto r = run_slimo(sweep + "--shard " + std::to_string(i) + "/4 --out " + file);
    ASSERT_EQ(r.status, 0) << r.err;
    shards = file + " " + shards;  // the merge sorts: give them in reverse
  }
  const auto merged =
      run_slimo("sweep --merge " + shards + "--out " + out("cli_merged.csv") + " --json");
  ASSERT_EQ(merged.status, 0) << merged.err;
  const std::string table = slurp(out("cli_merged.csv"));
  EXPECT_EQ(table, slurp(out("cli_whole.csv")));
  EXPECT_EQ(table.substr(0, table.find('\n')), "point,value,scale,re,im");
  EXPECT_EQ(lines(table), 1 + 31 * 3 * 7);
  EXPECT_EQ(merged.json()["points"], 93);
  EXPECT_EQ(merged.json()["evaluated_points"], 93);
}

TEST(SweepCli, MergeFindsMissingShardsAndForeignFlags) {
  const std::string sweep = kComplete + "--vary delta_0=0:1:0.025 ";
  for (int i = 1; i <= 3; ++i) {
    ASSERT_EQ(run_slimo(sweep + "--shard " + std::to_string(i) + "/3 --out " +
                        out("cli_d" + std::to_string(i) + ".csv"))
                  .status,
              0);
  }
  const auto missing = run_slimo("sweep --merge " + out("cli_d1.csv") + " " + out("cli_d3.csv") +
                                 " --out " + out("cli_d.csv"));
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(missing.err,
            "slimo sweep: error: points 13 to 26 of 41 are in none of the shards given (point 13, "
            "delta_0 = 0.325): a shard is missing\n");
  const auto foreign = run_slimo("sweep --merge " + out("cli_d1.csv") + " --vary k_t=1:2:1 --out " +
                                 out("cli_d.csv"));
  EXPECT_EQ(foreign.status, 2);
  EXPECT_EQ(foreign.err,
            "slimo sweep: error: --merge joins shard tables, which carry their sweep: --vary does "
            "not apply\n");
}

// A 2-D sweep has a run of unstable points per grid row: the summary lists the first and the
// last five with the count of the runs between them, in text and in JSON.
TEST(SweepCli, TwoDimensionalSummaryIsBounded) {
  const std::string sweep = kComplete +
                            "--vary T_L=0.006:0.024:0.001 --scale-gain K_mt=0.5:2:0.05 --out " +
                            out("cli_2d.csv");
  const auto text = run_slimo(sweep);
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_EQ(std::count(text.out.begin(), text.out.end(), '\n'), 2 + 5 + 1 + 5) << text.out;
  EXPECT_NE(text.out.find("  ... 3 more unstable runs (of 13; --json lists the same ones)\n"),
            std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("unstable from T_L = 0.024, K_mt x 0.8 to T_L = 0.024, K_mt x 2 "
                          "(points 564 to 588)\n"),
            std::string::npos)
      << text.out;
  const auto json = run_slimo(sweep + " --json");
  ASSERT_EQ(json.status, 0) << json.err;
  const auto j = json.json();
  EXPECT_EQ(j["unstable_run_count"], 13);
  EXPECT_EQ(j["unstable_runs_omitted"], 3);
  ASSERT_EQ(j["unstable_runs"].size(), 10u);
  EXPECT_EQ(j["unstable_runs"][5]["first"]["point"], 444);
}

TEST(SweepCli, RootLocusPlot) {
  const auto r = run_slimo(kComplete + "--scale-gain K_mt=0.5:2:0.05 --out " + out("cli_k.csv") +
                           " --plot " + out("cli_locus"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_GT(fs::file_size(out("cli_locus.png")), 1000u);
  EXPECT_GT(fs::file_size(out("cli_locus.svg")), 1000u);
  EXPECT_NE(r.out.find("unstable from K_mt x 1.9 to K_mt x 2"), std::string::npos) << r.out;
}

// The root locus is framed around every pole and the imaginary axis (issue 16, 5), its colour
// bar says the parameter's unit, and a 2-D sweep has a panel per axis.
TEST(SweepCli, TheRootLocusFramesEveryPoleAndShowsBothAxes) {
  const auto r =
      run_slimo(kComplete + "--vary T_L=0.006:0.024:0.002 --scale-gain K_mt=0.5:2:0.25 --out " +
                out("cli_2d_locus.csv") + " --plot " + out("cli_2d_locus.png"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_GT(fs::file_size(out("cli_2d_locus.png")), 1000u);
  const std::string gp = slurp(out("cli_2d_locus.gp"));
  for (const char* line :
       {"x_lo = STATS_min_x < 0 ? STATS_min_x : 0; x_hi = STATS_max_x > 0 ? STATS_max_x : 0\n",
        "set xrange [x_lo - dx : x_hi + dx]\n", "set multiplot layout 1,2", "set cblabel 'T_L [s]'",
        "set cblabel 'K_mt factor (1 = the design)'"}) {
    EXPECT_NE(gp.find(line), std::string::npos) << line << "\n" << gp;
  }
  std::size_t plots = 0;
  for (std::size_t at = gp.find("\nplot "); at != std::string::npos;
       at = gp.find("\nplot ", at + 1)) {
    ++plots;
  }
  EXPECT_EQ(plots, 2U) << gp;
}

TEST(SweepCli, BadInputExitsWithStatusTwoAndOneLine) {
  const std::string csv = " --out " + out("cli_bad.csv");
  const std::pair<std::string, std::string> cases[] = {
      {"--vary T_L=0.024:0.006:0.001", "--vary T_L: LO = 0.024 is above HI = 0.006"},
      {"--vary T_L=0.006:0.024:0", "--vary T_L: STEP = 0 must be > 0"},
      {"--vary T_L=0.006:abc:0.001", "--vary T_L HI: 'abc' is not a finite number"},
      {"--vary T_L", "--vary 'T_L': expected NAME=LO:HI:STEP (e.g. T_L=0.006:0.024:0.0001)"},
      {"--vary k_t=1:2e7:1", "--vary k_t=1:20000000:1 holds more than 10000000 points"},
      {"--vary T_L=0.006:0.3:0.001",
       "--vary T_L = 0.3: T_M = (T_M + T_L) - T_L = 0.278 - 0.3 = -0.022 must be > 0 (T_M + T_L "
       "is held, thesis 6.11.2)"},
      {"--vary k=1:2:1",
       "--vary k = 1: unknown parameter 'k' for the two-mass plant (known: T_a, r_a, phi, u_max, "
       "T_M, T_L, k_t, delta_0, T_theta, N_cap, delta_sh, U_n, I_n, Omega_n, Theta_n)"},
      {"--scale-gain K_theta=0.5:2:0.05",
       "--scale-gain: the two-mass-complete design has no gain 'K_theta' (gains: k_i, K_mt, K_nM, "
       "K_nL, K_thetaL, K_R, K_w)"},
      {"--vary k_t=5:20:1 --shard 5/4", "--shard 5/4: I = 5 is above N = 4"},
      {"--vary k_t=5:20:1 --shard 2", "--shard '2': expected I/N (e.g. 3/8)"},
      {"", "a sweep needs --vary NAME=LO:HI:STEP or --scale-gain K=LO:HI:STEP"},
  };
  for (const auto& [flags, message] : cases) {
    const auto r = run_slimo(kComplete + flags + csv);
    EXPECT_EQ(r.status, 2) << flags;
    EXPECT_EQ(r.err, "slimo sweep: error: " + message + "\n") << flags;
  }
  const auto no_out = run_slimo(kComplete + "--vary k_t=5:20:1");
  EXPECT_EQ(no_out.status, 2);
  EXPECT_EQ(no_out.err, "slimo sweep: error: --out FILE.csv is required\n");
}

}  // namespace
}  // namespace slimo
