// Limits given in SI (issue 16, 1): a unit suffix selects SI, a bare number stays per-unit;
// the plant's bases (docs/units.md) convert, and a unit of the wrong quantity, an unknown
// unit or a plant without nominal values is refused by name.
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

namespace fs = std::filesystem;
using testing::run_slimo;

nlohmann::json limits_of(const std::string& args) {
  const auto r = run_slimo("design --json " + args);
  EXPECT_EQ(r.status, 0) << args << ": " << r.err;
  return r.status == 0 ? r.json()["limits"] : nlohmann::json();
}

fs::path write(const std::string& name, const std::string& body) {
  const fs::path path = fs::path(SLIMO_TEST_OUTPUT_DIR) / name;
  std::ofstream(path) << body;
  return path;
}

// The bench's bases (5.3): I_n = 20 A, Omega_n = 1900 rpm, M_n = U_n I_n / Omega_n.
TEST(SiLimitsCli, AUnitSuffixConvertsOnThePlantsBases) {
  const double omega_n = 1900.0 * 2.0 * std::numbers::pi / 60.0;
  const double m_n = 200.0 * 20.0 / omega_n;
  const auto si = limits_of("--i-max 10A --n-max 1140rpm --mr-max 5Nm");
  EXPECT_DOUBLE_EQ(si["i_max"].get<double>(), 0.5);
  EXPECT_NEAR(si["n_max"].get<double>(), 0.6, 1e-15);
  EXPECT_NEAR(si["m_r_max"].get<double>(), 5.0 / m_n, 1e-15);
  // Other units of the same quantities, and blanks before the unit.
  const auto other = limits_of("--i-max 15000mA --n-max '99.48 rad/s' --mr-max 2500mNm");
  EXPECT_DOUBLE_EQ(other["i_max"].get<double>(), 0.75);
  EXPECT_NEAR(other["n_max"].get<double>(), 99.48 / omega_n, 1e-15);
  EXPECT_NEAR(other["m_r_max"].get<double>(), 2.5 / m_n, 1e-15);
  // A bare number stays per-unit.
  EXPECT_DOUBLE_EQ(limits_of("--i-max 0.8")["i_max"].get<double>(), 0.8);
  // Another motor, other bases: the Maxon preset's I_n = 5.87 A.
  EXPECT_NEAR(limits_of("--plant maxon-f2260-881 --i-max 2.935A")["i_max"].get<double>(), 0.5,
              1e-15);
}

TEST(SiLimitsCli, TheWrongUnitIsRefusedByName) {
  const std::pair<std::string, std::string> cases[] = {
      {"--i-max 3rpm",
       "--i-max: '3rpm': rpm is not a unit of a current (give mA, A or a bare per-unit number)"},
      {"--n-max 2A",
       "--n-max: '2A': A is not a unit of a speed (give rad/s, rpm or a bare "
       "per-unit number)"},
      {"--i-max 2X",
       "--i-max: '2X' is not a finite number, per-unit, or with a unit of a "
       "current (mA, A)"},
      {"--i-max A", "--i-max: 'A' is not a finite number"},
      {"--i-max nanA", "--i-max: 'nanA' is not a finite number"},
      {"--i-max -2A", "--i-max -2A: the current limit must be > 0"},
  };
  for (const auto& [flags, message] : cases) {
    const auto r = run_slimo("design " + flags);
    EXPECT_EQ(r.status, 2) << flags;
    EXPECT_NE(r.err.find(message), std::string::npos) << flags << ": " << r.err;
  }
  const fs::path plant = write("si_state_space.toml",
                               "[state_space]\nstates = [\"x1\", \"x2\"]\n"
                               "A = [[0, 1], [0, -1]]\nb = [0, 1]\nc = [1, 0]\n");
  const auto r = run_slimo("design --plant " + plant.string() + " --poles=-2,-3 --i-max 2A");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--i-max 2A: a state-space plant has no nominal values"), std::string::npos)
      << r.err;
}

// A scenario's [limits] takes a number (per-unit) or a string with a unit; the SIL runs it.
TEST(SiLimitsCli, AScenarioGivesLimitsWithUnits) {
  const fs::path good = write("si_limits.toml",
                              "[limits]\ni_max = \"10A\"\nn_max = 0.5\n"
                              "[[setpoint]]\nt = 0.0\nvalue = 5.0\n");
  const fs::path per_unit = write("si_limits_pu.toml",
                                  "[limits]\ni_max = 0.5\nn_max = 0.5\n"
                                  "[[setpoint]]\nt = 0.0\nvalue = 5.0\n");
  const auto run = run_slimo("sil --duration 0.05 --json --scenario " + good.string());
  const auto same = run_slimo("sil --duration 0.05 --json --scenario " + per_unit.string());
  ASSERT_NE(run.status, 2) << run.err;
  // 10 A is i = 0.5 on the bench: the same run, the current held at the same limit.
  for (const char* key : {"peak_current", "peak_speed", "final_error", "rise_time_s"}) {
    EXPECT_EQ(run.json()[key], same.json()[key]) << key;
  }
  EXPECT_LT(run.json()["peak_current"].get<double>(), 0.7);  // not the default limit 1
  const fs::path bad = write("si_limits_bad.toml",
                             "[limits]\n\ni_max = \"10rpm\"\n[[setpoint]]\nt = 0\nvalue = 1\n");
  const auto refused = run_slimo("sil --duration 0.05 --scenario " + bad.string());
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("si_limits_bad.toml:3: 'i_max' in [limits]: '10rpm': rpm is not a "
                             "unit of a current"),
            std::string::npos)
      << refused.err;
}

// A datasheet may give the encoder's lines (4 counts each) and the hysteresis in amperes
// (delta_sh I_n with k_i = 1) instead of counts per turn and the per-unit threshold.
TEST(SiLimitsCli, ADatasheetGivesEncoderLinesAndTheHysteresisInAmperes) {
  const std::string motor =
      "[datasheet]\nR = 0.381\nL = 0.14e-3\nJ = 1290e-7\ntorque_constant = 50.1e-3\n"
      "U_n = 15.0\nI_n = 5.0\nOmega_n = 2740.0\nTheta_n = 1.0\n";
  const fs::path si = write("si_motor.toml", motor + "encoder_lines = 500\nhysteresis_A = 0.75\n");
  const fs::path pu = write("pu_motor.toml", motor + "counts_per_turn = 2000\ndelta_sh = 0.15\n");
  const auto a = run_slimo("design --json --plant " + si.string());
  const auto b = run_slimo("design --json --plant " + pu.string());
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  const auto pa = a.json()["plant"]["parameters"];
  const auto pb = b.json()["plant"]["parameters"];
  EXPECT_EQ(pa["N_cap"], 2000.0);
  EXPECT_EQ(pa["N_cap"], pb["N_cap"]);
  EXPECT_DOUBLE_EQ(pa["delta_sh"].get<double>(), 0.15);
  const fs::path both =
      write("both_motor.toml", motor + "counts_per_turn = 2000\nencoder_lines = 500\n");
  const auto r = run_slimo("design --plant " + both.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("both_motor.toml:11: [datasheet] gives 'counts_per_turn' and "
                       "'encoder_lines': they say one thing, give one"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace slimo
