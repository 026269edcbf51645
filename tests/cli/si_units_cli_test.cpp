// --units si (issue 16, 1): a run's result and trace in SI on the plant's bases, every key and
// column named with its unit, the values the per-unit run's times its bases.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/per_unit_and_si.hpp"
#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

namespace fs = std::filesystem;
using testing::per_unit_and_si;
using testing::run_slimo;

// The bench's bases (5.3, docs/units.md); k_i = 1.
const double kCurrent = 20.0;
const double kSpeed = 1900.0 * 2.0 * std::numbers::pi / 60.0;
const double kPosition = 0.2 * 2.0 * std::numbers::pi;
const double kTorque = 200.0 * 20.0 / kSpeed;

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string c; std::getline(in, c, ',');) {
    out.push_back(c);
  }
  return out;
}

Csv read_csv(const fs::path& path) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  Csv csv{cells(line), {}};
  while (std::getline(f, line)) {
    std::vector<double> row;
    for (const auto& c : cells(line)) {
      row.push_back(std::stod(c));
    }
    csv.rows.push_back(row);
  }
  return csv;
}

// A per-unit and an SI trace of one run: same rows, each SI column its per-unit one times
// its base (the trace's 9 digits).
void expect_scaled(const Csv& pu, const Csv& si, const std::vector<double>& scale) {
  ASSERT_EQ(pu.rows.size(), si.rows.size());
  ASSERT_GT(pu.rows.size(), 10U);
  for (std::size_t r = 0; r < pu.rows.size(); ++r) {
    for (std::size_t c = 0; c < scale.size(); ++c) {
      const double want = pu.rows[r][c] * scale[c];
      EXPECT_NEAR(si.rows[r][c], want, 2e-8 * std::abs(want) + 1e-300)
          << si.header[c] << " at row " << r;
    }
  }
}

TEST(SiUnitsCli, TheTraceIsInSiWithTheUnitInEveryColumn) {
  const fs::path dir = SLIMO_TEST_OUTPUT_DIR;
  for (const char* plant : {"rigid", "two-mass"}) {
    const std::string name = std::string("si_trace_") + plant;
    const std::string run = std::string("sil --duration 0.05 --plant ") + plant + " --trace ";
    ASSERT_EQ(run_slimo(run + (dir / (name + "_pu.csv")).string()).status, 0);
    ASSERT_EQ(run_slimo(run + (dir / (name + "_si.csv")).string() + " --units si").status, 0);
    const Csv pu = read_csv(dir / (name + "_pu.csv"));
    const Csv si = read_csv(dir / (name + "_si.csv"));
    std::vector<std::string> names = {
        "t_s",     "i_A",           "n_rad_s",         "theta_rad", "s_A",   "u_V",
        "u_eq_V",  "w1_A",          "reference_rad",   "e_n_A",     "w_n_A", "e_1_A",
        "x_R_rad", "speed_limited", "current_limited", "sliding"};
    std::vector<double> scale = {1.0,       kCurrent, kSpeed,    kPosition, kCurrent, 200.0,
                                 200.0,     kCurrent, kPosition, kCurrent,  kCurrent, kCurrent,
                                 kPosition, 1.0,      1.0,       1.0};
    if (std::string(plant) == "two-mass") {
      names.insert(names.end(), {"m_t_Nm", "n_M_rad_s", "theta_M_rad", "load_stuck"});
      scale.insert(scale.end(), {kTorque, kSpeed, kPosition, 1.0});
    }
    EXPECT_EQ(si.header, names) << plant;
    expect_scaled(pu, si, scale);
  }
}

TEST(SiUnitsCli, TheResultsKeysAreInSiWithTheirUnit) {
  const auto [p, s] = per_unit_and_si("sil --duration 0.8");
  EXPECT_DOUBLE_EQ(s["peak_current_A"].get<double>(), p["peak_current"].get<double>() * kCurrent);
  EXPECT_DOUBLE_EQ(s["peak_speed_rad_s"].get<double>(), p["peak_speed"].get<double>() * kSpeed);
  EXPECT_DOUBLE_EQ(s["final_error_rad"].get<double>(), p["final_error"].get<double>() * kPosition);
  EXPECT_DOUBLE_EQ(s["step_rad"].get<double>(), 25.0 * kPosition);  // 5 turns
  EXPECT_TRUE(s["torque_step_peak_deviation_rad"].is_null());       // not reached stays null
  for (const char* per_unit : {"peak_current", "peak_speed", "final_error", "step"}) {
    EXPECT_FALSE(s.contains(per_unit)) << per_unit;
  }
  // What has a unit already is unchanged.
  for (const char* same : {"rise_time_s", "settling_time_s", "max_switching_hz", "outcome"}) {
    EXPECT_EQ(s[same], p[same]) << same;
  }
  // A speed structure's errors and step are speeds.
  const auto speed = run_slimo("sil --structure speed --duration 0.1 --json --units si");
  ASSERT_EQ(speed.status, 0) << speed.err;
  EXPECT_NEAR(speed.json()["step_rad_s"].get<double>(), 0.02 * kSpeed, 1e-12);
}

TEST(SiUnitsCli, TheTextShowsTheUnitsAndAScenarioMayAskForThem) {
  const auto text = run_slimo("sil --duration 0.8 --units si");
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("step 31.42 rad,"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("peak current 22 A, peak speed 119.4 rad/s, final error "),
            std::string::npos)
      << text.out;
  const fs::path dir = SLIMO_TEST_OUTPUT_DIR;
  const fs::path scenario = dir / "si_scenario.toml";
  std::ofstream(scenario) << "[output]\nunits = \"si\"\njson = true\n[[setpoint]]\nt = 0\nvalue = "
                             "5\n";
  const auto r = run_slimo("sil --duration 0.05 --scenario " + scenario.string());
  ASSERT_NE(r.status, 2) << r.err;
  EXPECT_EQ(r.json()["units"], "si");
  const fs::path bad = dir / "si_scenario_bad.toml";
  std::ofstream(bad) << "[output]\nunits = \"imperial\"\n[[setpoint]]\nt = 0\nvalue = 5\n";
  const auto refused = run_slimo("sil --duration 0.05 --scenario " + bad.string());
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("si_scenario_bad.toml:2: 'units' in [output] must be \"pu\" "
                             "(per-unit) or \"si\", not \"imperial\""),
            std::string::npos)
      << refused.err;
  const auto flag = run_slimo("sil --units kg");
  EXPECT_EQ(flag.status, 2);
  EXPECT_NE(flag.err.find("'kg': the units are pu (per-unit, the default) or si"),
            std::string::npos)
      << flag.err;
}

// A gain in SI is the current it asks for per SI unit of its input: K I_n / (k_i X_n).
TEST(SiUnitsCli, ADesignsGainsAndLimitsAreInSiWithTheirUnit) {
  const auto [p, s] = per_unit_and_si("design");
  const auto& g = p["gains"];
  EXPECT_DOUBLE_EQ(s["gains"]["K_n_A_s_per_rad"].get<double>(),
                   g["K_n"].get<double>() * kCurrent / kSpeed);
  EXPECT_DOUBLE_EQ(s["gains"]["K_theta_A_per_rad"].get<double>(),
                   g["K_theta"].get<double>() * kCurrent / kPosition);
  EXPECT_DOUBLE_EQ(s["gains"]["K_R_A_per_rad"].get<double>(),
                   g["K_R"].get<double>() * kCurrent / kPosition);
  EXPECT_EQ(s["gains"]["k_i"], g["k_i"]);
  EXPECT_DOUBLE_EQ(s["limits"]["i_max_A"].get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(s["limits"]["n_max_rad_s"].get<double>(), 0.6 * kSpeed);
  EXPECT_DOUBLE_EQ(s["limits"]["m_r_max_Nm"].get<double>(), kTorque);
  EXPECT_DOUBLE_EQ(s["quantization_maxima"]["K_n_A_s_per_rad"].get<double>(),
                   p["quantization_maxima"]["K_n"].get<double>() * kCurrent / kSpeed);
  EXPECT_DOUBLE_EQ(s["speed_segments"][0]["c_rad_s"].get<double>(),
                   p["speed_segments"][0]["c"].get<double>() * kSpeed);
  EXPECT_EQ(s["closed_loop_poles"], p["closed_loop_poles"]);  // rad/s already
  // The two-mass axis' transmission torque gain, per newton metre.
  const auto tm = run_slimo(
      "design --json --units si --plant two-mass --structure "
      "two-mass-complete");
  const auto tp = run_slimo("design --json --plant two-mass --structure two-mass-complete");
  EXPECT_DOUBLE_EQ(tm.json()["gains"]["K_mt_A_per_Nm"].get<double>(),
                   tp.json()["gains"]["K_mt"].get<double>() * kCurrent / kTorque);
  // The text adds the SI values; a state-space plant has no bases.
  const auto text = run_slimo("design --units si");
  EXPECT_NE(text.out.find("In SI, on the plant's bases"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("K_n_A_s_per_rad      = 4.01142"), std::string::npos) << text.out;
  const fs::path plant = fs::path(SLIMO_TEST_OUTPUT_DIR) / "si_units_state_space.toml";
  std::ofstream(plant) << "[state_space]\nstates = [\"x1\", \"x2\"]\nA = [[0, 1], [0, -1]]\n"
                          "b = [0, 1]\nc = [1, 0]\n";
  const auto refused = run_slimo("design --units si --poles=-2,-3 --plant " + plant.string());
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("--units si: a state-space plant has no nominal values"),
            std::string::npos)
      << refused.err;
}

// A sweep's summary gives its design's gains in SI, as `design --units si` does, and so does a
// merge of its shards (the tables' description carries the plant's nominal values).
TEST(SiUnitsCli, ASweepsGainsAreTheDesignsInSi) {
  const std::string design = "--plant two-mass --structure two-mass-complete ";
  const auto d = run_slimo("design --json --units si " + design);
  ASSERT_EQ(d.status, 0) << d.err;
  const std::string table = (fs::path(SLIMO_TEST_OUTPUT_DIR) / "si_sweep.csv").string();
  const auto sweep =
      run_slimo("sweep --json --units si " + design + "--vary T_L=0.01:0.02:0.005 --out " + table);
  ASSERT_EQ(sweep.status, 0) << sweep.err;
  EXPECT_EQ(sweep.json()["gains"], d.json()["gains"]);
  EXPECT_EQ(sweep.json()["units"], "si");
  const auto merged =
      run_slimo("sweep --json --units si --merge " + table + " --out " + table + ".merged.csv");
  ASSERT_EQ(merged.status, 0) << merged.err;
  EXPECT_EQ(merged.json()["gains"], d.json()["gains"]);
  const auto pu = run_slimo("sweep --json " + design + "--vary T_L=0.01:0.02:0.005 --out " + table);
  EXPECT_EQ(pu.json()["units"], "pu");
  EXPECT_TRUE(pu.json()["gains"].contains("K_mt"));
}

}  // namespace
}  // namespace slimo

namespace slimo {
namespace {

// The thesis' two-mass bench (6.6) as an SI plant file, with the friction and the amplifier's
// current limit a real axis' file gives.
std::string bench_plant_file(const std::string& name, const std::string& extra) {
  const auto path = std::filesystem::path(SLIMO_TEST_OUTPUT_DIR) / name;
  std::ofstream(path) << "[datasheet]\nR = 0.307\nL = 8.148e-3\nJ = 0.026872\n"
                         "torque_constant = 1.0052\nU_n = 200.0\nI_n = 20.0\nOmega_n = 1900.0\n"
                         "Theta_n = 0.2\ncounts_per_turn = 7200\ncurrent_limit = 24\n"
                         "[load]\nJ = 0.0012123\nK_theta = 166.3\ndelta_0 = 0.4\n"
                      << extra;
  return path.string();
}

TEST(SiPlantFileCli, TheAmplifiersCurrentLimitIsTheDefaultAndTheCeilingOfI_max) {
  const std::string plant = "design --plant " + bench_plant_file("amp.toml", "") + " --json";
  const auto d = run_slimo(plant);
  ASSERT_EQ(d.status, 0) << d.err;
  EXPECT_DOUBLE_EQ(d.json()["limits"]["i_max"].get<double>(), 1.2);  // 24 A on I_n = 20 A
  const auto within = run_slimo(plant + " --i-max 15A");
  ASSERT_EQ(within.status, 0) << within.err;
  EXPECT_DOUBLE_EQ(within.json()["limits"]["i_max"].get<double>(), 0.75);
  const auto beyond = run_slimo(plant + " --i-max 1.3");
  EXPECT_EQ(beyond.status, 2);
  EXPECT_NE(beyond.err.find("above the amplifier's current_limit 24 A"), std::string::npos)
      << beyond.err;
  const auto beyond_si = run_slimo(plant + " --i-max 30A");  // named as written, unit and all
  EXPECT_EQ(beyond_si.status, 2);
  EXPECT_NE(beyond_si.err.find("--i-max 30A: the current limit i_max = 1.5 (30 A) is above"),
            std::string::npos)
      << beyond_si.err;
}

TEST(SiPlantFileCli, ThePlantFilesFrictionRunsUnlessTheRunGivesItsOwn) {
  const std::string run =
      "sil --step 0.05 --duration 0.3 --json --plant " +
      bench_plant_file("rubbing.toml", "[friction]\ncoulomb_Nm = 1.0\nstiction_Nm = 1.5\n");
  const auto rubbing = run_slimo(run);
  ASSERT_EQ(rubbing.status, 0) << rubbing.err;
  EXPECT_GT(rubbing.json()["load_stick_slip_transitions"].get<int>(), 0);
  const auto free = run_slimo(run + " --friction 0");
  ASSERT_EQ(free.status, 0) << free.err;
  EXPECT_EQ(free.json()["load_stick_slip_transitions"].get<int>(), 0);
}

}  // namespace
}  // namespace slimo

namespace slimo {
namespace {

// M_n of the thesis bench: U_n I_n / Omega_n (6.24).
const double kBenchTorqueBase = 200.0 * 20.0 / (1900.0 * 2.0 * std::numbers::pi / 60.0);

std::string in_newton_metres(double per_unit) {
  return fmt::format("{:.17g}Nm", per_unit * kBenchTorqueBase);
}

// A run's metrics without what differs between two runs of one scenario (its id, its time).
nlohmann::json metrics(const std::string& args) {
  const auto r = run_slimo(args);
  EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
  nlohmann::json j = r.status == 0 ? r.json() : nlohmann::json::object();
  j.erase("run_id");
  j.erase("wall_seconds");
  return j;
}

// A torque or a friction in N m is the per-unit one times M_n: the same run, to the last digit.
TEST(SiTorqueCli, TorquesAndFrictionInNewtonMetresAreThePerUnitOnesTimesM_n) {
  const std::string run = "sil --duration 0.5 --json ";
  const std::vector<std::pair<std::string, std::string>> same = {
      {"--torque 0.125", "--torque " + in_newton_metres(0.125)},
      {"--torque-step 0.3:0.25", "--torque-step 0.3:" + in_newton_metres(0.25)},
      {"--friction 0.125,0.0625",
       "--friction " + in_newton_metres(0.125) + "," + in_newton_metres(0.0625)},
  };
  for (const auto& [pu, si] : same) {
    EXPECT_EQ(metrics(run + pu), metrics(run + si)) << pu << " against " << si;
  }
  const auto scenario = std::filesystem::path(SLIMO_TEST_OUTPUT_DIR) / "si_torque.toml";
  std::ofstream(scenario) << "[friction]\ncoulomb = \"" << in_newton_metres(0.0625)
                          << "\"\nstiction = 0.125\n[[setpoint]]\nt = 0\nvalue = 25\n"
                          << "[[torque]]\nt = 0.3\nvalue = \"" << in_newton_metres(0.25) << "\"\n";
  EXPECT_EQ(metrics(run + "--scenario " + scenario.string()),
            metrics(run + "--friction 0.125,0.0625 --torque-step 0.3:0.25"));
}

TEST(SiTorqueCli, ATorqueInAnotherUnitOrBeyondTheRangeIsRefusedByName) {
  const auto unit = run_slimo("sil --torque 5A");
  EXPECT_EQ(unit.status, 2);
  EXPECT_NE(unit.err.find("--torque: '5A': A is not a unit of a torque"), std::string::npos)
      << unit.err;
  const auto huge = run_slimo("sil --torque-step 0.1:1e6Nm");
  EXPECT_EQ(huge.status, 2);
  EXPECT_NE(huge.err.find("--torque-step 0.1 = 1000000 Nm"), std::string::npos) << huge.err;
  EXPECT_NE(huge.err.find("|m_r| must be <= 1000 (per-unit)"), std::string::npos) << huge.err;
  const auto stuck = run_slimo("sil --friction 1e5");
  EXPECT_EQ(stuck.status, 2);
  EXPECT_NE(stuck.err.find("[friction] stiction 100000 per-unit: |m_r| must be <= 1000"),
            std::string::npos)
      << stuck.err;
  const auto order = run_slimo("sil --friction 1Nm,0.2");  // 0.05 per-unit < 0.2
  EXPECT_EQ(order.status, 2);
  EXPECT_NE(order.err.find("stiction must be >= coulomb"), std::string::npos) << order.err;
  const auto scenario = std::filesystem::path(SLIMO_TEST_OUTPUT_DIR) / "si_torque_bad.toml";
  std::ofstream(scenario) << "[[setpoint]]\nt = 0\nvalue = 25\n[[torque]]\nt = 0.3\n"
                             "value = \"2 volts\"\n";
  const auto bad = run_slimo("sil --scenario " + scenario.string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("si_torque_bad.toml:6: 'value' in [torque]"), std::string::npos)
      << bad.err;
}

}  // namespace
}  // namespace slimo
