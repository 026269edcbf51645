// The command-line contract of `slimo campaign`: each run is the run slimo sil makes, the
// table is the same whatever the threads and shards, a merge refuses what is not one
// campaign, bad input is refused by name — and what campaigns find on the thesis' axes.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

namespace fs = std::filesystem;
using testing::run_slimo;
using testing::slurp;

std::string out(const std::string& name) {
  return (fs::path(SLIMO_TEST_OUTPUT_DIR) / name).string();
}

// The table as rows of named fields.
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;

  [[nodiscard]] const std::string& at(std::size_t row, const std::string& column) const {
    const auto c = std::find(columns.begin(), columns.end(), column);
    EXPECT_NE(c, columns.end()) << column;
    return rows.at(row).at(static_cast<std::size_t>(c - columns.begin()));
  }
  [[nodiscard]] double number(std::size_t row, const std::string& column) const {
    return std::stod(at(row, column));
  }
};

std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> fields;
  std::string f;
  std::istringstream in(line);
  while (std::getline(in, f, ',')) {
    fields.push_back(f);
  }
  if (!line.empty() && line.back() == ',') {
    fields.emplace_back();
  }
  return fields;
}

Table read_table(const std::string& path) {
  std::istringstream in(slurp(path));
  Table t;
  std::string line;
  std::getline(in, line);
  t.columns = fields_of(line);
  while (std::getline(in, line)) {
    t.rows.push_back(fields_of(line));
  }
  return t;
}

// A metric of slimo sil's JSON as the table writes it.
std::string as_field(const nlohmann::json& v) {
  if (v.is_null()) {
    return "";
  }
  return v.is_number_integer() ? v.dump() : fmt::format("{:.9g}", v.get<double>());
}

TEST(CampaignCli, EachRunIsTheRunSlimoSilMakesOfThatPlantWithTheNominalSet) {
  const std::string set = out("campaign_nominal.toml");
  ASSERT_EQ(run_slimo("design --params-out " + set).status, 0);
  const std::string table = out("campaign_each.csv");
  const auto r = run_slimo("campaign --params " + set +
                           " --vary T_m=0.25:0.31:0.03 --vary friction=0:0.02:0.02 --torque 0.1 "
                           "--out " +
                           table);
  ASSERT_EQ(r.status, 0) << r.err;
  const Table t = read_table(table);
  ASSERT_EQ(t.rows.size(), 3U * 2U);
  for (std::size_t row = 0; row < t.rows.size(); ++row) {
    const auto sil =
        run_slimo(fmt::format("sil --params {} --set T_m={} --friction {} --torque 0.1 "
                              "--json",
                              set, t.at(row, "T_m"), t.at(row, "friction")));
    ASSERT_EQ(sil.status, 0) << sil.err;
    const nlohmann::json j = sil.json();
    EXPECT_EQ(t.at(row, "outcome"), j["outcome"]);
    for (const char* m :
         {"in_position_time_s", "settling_time_s", "overshoot_pct", "current_limit_reversals",
          "peak_current", "final_error", "load_stick_slip_transitions", "time_optimal_bound_s",
          "time_optimal_ratio"}) {
      EXPECT_EQ(t.at(row, m), as_field(j[m])) << m << " of run " << row;
    }
  }
}

TEST(CampaignCli, TheSameSeedGivesTheSameTableWhateverTheThreadsOrShards) {
  const std::string campaign =
      "campaign --draw T_m=normal:0.278:0.03 --draw torque=uniform:0:0.2 --samples 24 ";
  const std::string flags = campaign + "--seed 11 ";
  const auto one = run_slimo(flags + "--jobs 1 --json --out " + out("campaign_jobs1.csv"));
  ASSERT_EQ(one.status, 0) << one.err;
  ASSERT_EQ(run_slimo(flags + "--jobs 2 --out " + out("campaign_jobs2.csv")).status, 0);
  const std::string table = slurp(out("campaign_jobs1.csv"));
  EXPECT_EQ(slurp(out("campaign_jobs2.csv")), table);
  std::string shards;
  for (int i = 1; i <= 5; ++i) {  // 24 runs in 5 shards: blocks of 4 and 5
    const std::string shard = out(fmt::format("campaign_shard{}.csv", i));
    ASSERT_EQ(run_slimo(flags + fmt::format("--shard {}/5 --out {}", i, shard)).status, 0);
    shards = shard + " " + shards;  // given in any order
  }
  const auto merged =
      run_slimo("campaign --json --merge " + shards + "--out " + out("campaign_merged.csv"));
  ASSERT_EQ(merged.status, 0) << merged.err;
  EXPECT_EQ(slurp(out("campaign_merged.csv")), table);
  nlohmann::json a = one.json(), b = merged.json();
  for (auto* j : {&a, &b}) {
    j->erase("timing");
    j->erase("out");
  }
  EXPECT_EQ(a, b);
  // No timing in the table: it goes to the description.
  const auto description = nlohmann::json::parse(slurp(out("campaign_jobs1.csv.campaign.json")));
  EXPECT_GT(description["timing"]["runs_per_core_second"].get<double>(), 0.0);
  ASSERT_EQ(run_slimo(campaign + "--seed 12 --out " + out("campaign_seed12.csv")).status, 0);
  EXPECT_NE(slurp(out("campaign_seed12.csv")), table);
}

TEST(CampaignCli, AMergeRefusesAnotherCampaignADuplicateAGapAndACutTable) {
  const std::string flags = "campaign --vary T_m=0.25:0.3:0.01 ";
  for (int i = 1; i <= 2; ++i) {
    ASSERT_EQ(run_slimo(flags + fmt::format("--shard {}/2 --out {}", i,
                                            out(fmt::format("campaign_m{}.csv", i))))
                  .status,
              0);
  }
  ASSERT_EQ(
      run_slimo("campaign --vary T_m=0.25:0.3:0.02 --shard 2/2 --out " + out("campaign_other.csv"))
          .status,
      0);
  const auto refused = [](const std::string& args, const std::string& part) {
    const auto r = run_slimo("campaign " + args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
  };
  const std::string m1 = out("campaign_m1.csv"), m2 = out("campaign_m2.csv");
  const std::string to = " --out " + out("campaign_bad_merge.csv");
  refused("--merge " + m1 + " " + out("campaign_other.csv") + to,
          "are shards of different campaigns (their 'plan' differ)");
  refused("--merge " + m1 + to, "runs 3 to 5 of 6 are in none of the shards given");
  fs::copy_file(m1, out("campaign_m1_copy.csv"), fs::copy_options::overwrite_existing);
  fs::copy_file(m1 + ".campaign.json", out("campaign_m1_copy.csv.campaign.json"),
                fs::copy_options::overwrite_existing);
  refused("--merge " + m1 + " " + out("campaign_m1_copy.csv") + " " + m2 + to,
          "run 0 is in two shards");
  refused("--merge " + m1 + " " + m2 + " --vary T_m=0.2:0.3:0.1" + to, "--vary does not apply");
  // A shard cut short (a killed job): its last row missing.
  std::string cut = slurp(m2);
  cut.erase(cut.rfind('\n', cut.size() - 2) + 1);
  const std::string cut_path = out("campaign_m2_cut.csv");
  { std::ofstream(cut_path) << cut; }
  fs::copy_file(m2 + ".campaign.json", cut_path + ".campaign.json",
                fs::copy_options::overwrite_existing);
  refused("--merge " + m1 + " " + cut_path + to, "ends after run 4");
  refused("--merge " + out("campaign_nowhere.csv") + to, "no campaign description");
}

TEST(CampaignCli, AValueARunCannotTakeIsAnInvalidRowAndTheCampaignGoesOn) {
  const std::string table = out("campaign_invalid.csv");
  const std::string flags =
      "campaign --draw T_m=normal:0.278:0.3 --samples 30 --seed 3 --out " + table;
  const auto r = run_slimo(flags + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const Table t = read_table(table);
  std::size_t invalid = 0;
  for (std::size_t row = 0; row < t.rows.size(); ++row) {
    if (t.number(row, "T_m") <= 0.0) {
      ++invalid;
      EXPECT_EQ(t.at(row, "outcome"), "invalid");
      EXPECT_NE(t.rows[row].back().find("T_m"), std::string::npos) << t.rows[row].back();
      EXPECT_EQ(t.at(row, "in_position_time_s"), "");
    } else {
      EXPECT_NE(t.at(row, "outcome"), "invalid");
    }
  }
  EXPECT_GT(invalid, 0U) << "a draw of sd 0.3 around 0.278 gives negative time constants";
  EXPECT_EQ(r.json()["outcomes"]["invalid"], invalid);
  const auto required = run_slimo(flags + " --require-settled");
  EXPECT_EQ(required.status, 4);
  EXPECT_NE(required.err.find("runs did not settle (--require-settled)"), std::string::npos)
      << required.err;
}

TEST(CampaignCli, BadFlagsAreRefusedNamingTheFlag) {
  const std::string to = " --out " + out("campaign_bad.csv");
  const auto refused = [](const std::string& args, const std::string& part) {
    const auto r = run_slimo("campaign " + args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_NE(r.err.find(part), std::string::npos) << args << ": " << r.err;
  };
  refused("--vary k_t=8:12:1" + to, "k_t is not a parameter a campaign varies: the rigid plant's");
  refused("--vary T_m=0.3:0.2:0.01" + to, "--vary");
  refused("--draw T_m=normal:0.278" + to, "expected NAME=normal:MEAN:SD");
  refused("--vary T_m=0.2:0.3:0.05 --samples 3" + to, "no --draw is given");
  refused("--vary T_m=0.2:0.3:0.05 --mode continuous-real" + to, "a hybrid mode");
  refused("--vary motor_stiction=0:0.1:0.05" + to, "the rigid drive has one body");
  refused("--vary T_m=0.2:0.3:0.05", "--out FILE.csv is required");
  refused("--vary T_m=0.2:0.3:0.05 --plot x.jpg" + to, ".png, .svg or .pdf");
  refused("--vary T_m=0.2:0.3:0.05 --plot-metric speed" + to, "not a metric of the table");
  refused("--vary T_m=0.2:0.3:0.05 --shard 3/2" + to, "I = 3 is above N = 2");
  refused("--draw T_m=uniform:0.2:0.3 --samples 1000001" + to, "--samples");
  refused("--vary T_m=0.2:0.3:0.05 --jobs 100000" + to, "--jobs");
  const std::string scenario = out("campaign_trace_scenario.toml");
  { std::ofstream(scenario) << "[[setpoint]]\nt = 0\nvalue = 25\n\n[output]\ntrace = \"t.csv\"\n"; }
  refused("--scenario " + scenario + " --vary T_m=0.2:0.3:0.05" + to,
          "campaign_trace_scenario.toml:6: trace = t.csv: campaign writes one table for all its "
          "runs");
  // The run's own files are not a campaign's: one table for all runs.
  EXPECT_NE(run_slimo("campaign --vary T_m=0.2:0.3:0.05 --trace t.csv" + to).status, 0);
}

TEST(CampaignCli, ASpeedStructureIsRankedByItsSettlingTimeAndHasNoPositioningBound) {
  const auto r = run_slimo("campaign --structure speed --vary T_m=0.25:0.3:0.05 --json --out " +
                           out("campaign_speed.csv"));
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = r.json();
  EXPECT_TRUE(j["worst_runs"][0].contains("settling_time_s")) << j.dump(2);
  EXPECT_EQ(j["quantiles"]["time_optimal_bound_s"]["runs"], 0);
  EXPECT_EQ(j["outcomes"]["settled"], 2);  // T_m 0.25 and 0.3
}

TEST(CampaignCli, TheFigureIsAHeatMapOverTwoAxesAndADistributionOtherwise) {
  const std::string heat = out("campaign_heat.png");
  const auto two = run_slimo("campaign --vary T_m=0.25:0.3:0.025 --vary torque=0:0.2:0.1 --out " +
                             out("campaign_heat.csv") + " --plot " + heat);
  ASSERT_EQ(two.status, 0) << two.err;
  EXPECT_GT(fs::file_size(heat), 1000U);
  const std::string data = slurp(out("campaign_heat.plot.csv"));
  EXPECT_EQ(std::count(data.begin(), data.end(), '\n'), 3 * 3 + 3);  // cells, a blank per T_m
  EXPECT_NE(slurp(out("campaign_heat.gp")).find("with image"), std::string::npos);
  const std::string hist = out("campaign_hist.svg");
  const auto draws =
      run_slimo("campaign --draw T_m=normal:0.278:0.02 --samples 12 --out " +
                out("campaign_hist.csv") + " --plot " + hist + " --plot-metric overshoot_pct");
  ASSERT_EQ(draws.status, 0) << draws.err;
  EXPECT_NE(slurp(hist).find("<svg"), std::string::npos);
  EXPECT_NE(slurp(out("campaign_hist.gp")).find("smooth frequency"), std::string::npos);
}

// The README shows the job script a user runs on a cluster: the file itself, verbatim.
TEST(CampaignCli, TheReadmeShowsTheJobArrayScriptAsItIs) {
  const std::string script = slurp(fs::path(SLIMO_SOURCE_DIR) / "campaign/slurm/campaign.sbatch");
  ASSERT_FALSE(script.empty());
  const std::string readme = slurp(fs::path(SLIMO_SOURCE_DIR) / "README.md");
  EXPECT_NE(readme.find("```bash\n" + script + "```\n"), std::string::npos)
      << "README's copy of campaign/slurm/campaign.sbatch differs from the file";
}

// README "What campaigns find": the bench's six segments (fig. 5.34) on T_m +-20 % around the
// design (6.11.1: the mechanical time constants are known to 10-20 %).
TEST(CampaignFindings, TheSixSegmentsSettleOverTmPlusMinus20PercentButOvershootAboveIt) {
  const std::string table = out("campaign_bench_tm.csv");
  ASSERT_EQ(run_slimo("campaign --vary T_m=0.2224:0.3336:0.00556 --out " + table).status, 0);
  const Table t = read_table(table);
  ASSERT_EQ(t.rows.size(), 21U);
  for (std::size_t row = 0; row < t.rows.size(); ++row) {
    EXPECT_EQ(t.at(row, "outcome"), "settled") << t.at(row, "T_m");
    const double tm = t.number(row, "T_m");
    // At most one current-limit reversal up to T_m + 16 %; two from + 18 %.
    EXPECT_EQ(t.number(row, "current_limit_reversals"), tm < 0.325 ? (tm < 0.225 ? 0 : 1) : 2)
        << tm;
  }
  // The overshoot grows with the inertia the segments were not designed for: about 100
  // counts at the design, over 1000 (4 %) at + 20 %.
  EXPECT_NEAR(t.number(10, "overshoot_counts"), 98.0, 5.0);
  EXPECT_GT(t.number(20, "overshoot_counts"), 1000.0);
  EXPECT_LT(t.number(20, "in_position_time_s"), 0.70);
}

// The braking curve learns the inertia it brakes (firmware/braking_curve.hpp): the same
// campaign keeps every run within 1.2x its bound and about a count of overshoot.
TEST(CampaignFindings, TheBrakingCurveKeepsItsMoveOverTmPlusMinus20Percent) {
  const std::string table = out("campaign_bench_tm_curve.csv");
  ASSERT_EQ(run_slimo("campaign --speed-limit braking-curve --vary T_m=0.2224:0.3336:0.00556 "
                      "--out " +
                      table)
                .status,
            0);
  const Table t = read_table(table);
  for (std::size_t row = 0; row < t.rows.size(); ++row) {
    EXPECT_EQ(t.at(row, "outcome"), "settled") << t.at(row, "T_m");
    EXPECT_LT(t.number(row, "time_optimal_ratio"), 1.2) << t.at(row, "T_m");
    EXPECT_LT(t.number(row, "overshoot_counts"), 1.5) << t.at(row, "T_m");
    EXPECT_LE(t.number(row, "current_limit_reversals"), 1) << t.at(row, "T_m");
  }
}

// 6.12: the partial structure (no m_t fed back) is the robust one. T_L and k_t drawn +-20 %
// and +-30 % around 6.6, the table's dry friction 0.05-0.15: the partial structure comes to
// rest in about half the runs and within about a count in most; the complete one in none, the
// load sticking and slipping around the set point (its blocked-load pole is unstable, 6.10.6).
TEST(CampaignFindings, ThePartialTwoMassStructureComesToRestWhereTheCompleteOneHunts) {
  const std::string draws =
      " --speed difference --step 0.05 --duration 2 --draw T_L=uniform:0.0096:0.0144 "
      "--draw k_t=uniform:7.28:13.52 --draw friction=uniform:0.05:0.15 --samples 40 --json "
      "--out ";
  const auto partial =
      run_slimo("campaign --plant two-mass --structure two-mass-partial --kw zi:-148" + draws +
                out("campaign_partial.csv"));
  const auto complete = run_slimo("campaign --plant two-mass --structure two-mass-complete" +
                                  draws + out("campaign_complete.csv"));
  ASSERT_EQ(partial.status, 0) << partial.err;
  ASSERT_EQ(complete.status, 0) << complete.err;
  const nlohmann::json p = partial.json(), c = complete.json();
  EXPECT_GT(p["share_settled"].get<double>(), 0.3);
  EXPECT_EQ(c["share_settled"].get<double>(), 0.0);
  // In position (one count): most of the partial structure's runs, within two seconds; none
  // of the complete one's.
  EXPECT_GE(p["quantiles"]["in_position_time_s"]["runs"].get<int>(), 24);
  EXPECT_LT(p["quantiles"]["in_position_time_s"]["median"].get<double>(), 0.5);
  EXPECT_EQ(c["quantiles"]["in_position_time_s"]["runs"].get<int>(), 0);
  const double count = 1.0 / 1440.0;  // a count of the load's encoder, per-unit
  EXPECT_LT(p["quantiles"]["final_error_rms"]["median"].get<double>(), 1.5 * count);
  EXPECT_GT(c["quantiles"]["final_error_rms"]["p05"].get<double>(), 20.0 * count);
  EXPECT_GT(c["quantiles"]["load_stick_slip_transitions"]["min"].get<double>(),
            p["quantiles"]["load_stick_slip_transitions"]["median"].get<double>());
}

}  // namespace
}  // namespace slimo
