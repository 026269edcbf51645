// `slimo identify --kind two-mass` (issue 17): the two-mass axis of the SIL from the drive's
// PRBS experiment, the same from the candump log of it, the plant file `slimo design --plant`
// takes, the SI keys, the plot with the frequency response, and the refusal of an axis
// without a twist.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <gtest/gtest.h>

#include "tests/support/per_unit_and_si.hpp"
#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

namespace fs = std::filesystem;
using testing::per_unit_and_si;
using testing::run_slimo;

const fs::path kOut = SLIMO_TEST_OUTPUT_DIR;

std::string first_line(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  return line;
}

TEST(IdentifyTwoMassCli, TheSimulatedAxisIsIdentifiedAndItsLogGivesTheSame) {
  const fs::path log = kOut / "identify_two_mass.log";
  const fs::path plant = kOut / "identify_two_mass.toml";
  const fs::path plot = kOut / "identify_two_mass.png";
  const auto r = run_slimo(
      "identify --sil --plant two-mass --set T_L=0.12 --set k_t=12 --set delta_0=0.1 --json "
      "--candump " +
      log.string() + " --out " + plant.string() + " --plot " + plot.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["kind"], "two-mass");
  const auto& p = j["parameters"];
  const auto& t = j["simulated"];
  for (const char* key : {"T_M", "T_L", "k_t"}) {
    EXPECT_NEAR(p[key].get<double>(), t[key].get<double>(), 0.05 * t[key].get<double>()) << key;
  }
  for (const char* key : {"omega_0", "omega_0L"}) {
    EXPECT_NEAR(p[key].get<double>(), t[key].get<double>(), 0.02 * t[key].get<double>()) << key;
  }
  EXPECT_NEAR(p["delta_0"].get<double>(), 0.1, 0.03);
  for (const auto& [name, half] : j["confidence"].items()) {
    EXPECT_GT(half.get<double>(), 0.0) << name;
  }
  EXPECT_EQ(j["warnings"].size(), 0U) << j["warnings"];
  EXPECT_LT(j["fit"]["rms_residual"].get<double>(), 0.8);

  // The bench's log of the same experiment gives the same plant.
  const auto from_log = run_slimo("identify " + log.string() + " --kind two-mass --json");
  ASSERT_EQ(from_log.status, 0) << from_log.err;
  EXPECT_EQ(from_log.json()["parameters"], p);

  // The plant file designs as a two-mass axis with the identified parameters.
  const auto design = run_slimo("design --plant " + plant.string() + " --json");
  ASSERT_EQ(design.status, 0) << design.err;
  const auto designed = design.json()["plant"]["parameters"];
  EXPECT_NEAR(designed["T_L"].get<double>(), p["T_L"].get<double>(), 1e-8);
  EXPECT_NEAR(designed["k_t"].get<double>(), p["k_t"].get<double>(), 1e-6);

  // The plot: both encoders against the model, and the frequency response's data.
  EXPECT_TRUE(fs::exists(plot));
  EXPECT_EQ(first_line(fs::path(plot).replace_extension(".plot.csv")),
            "t_s,motor_counts,model_counts,w1,load_counts,model_load_counts");
  EXPECT_EQ(first_line(fs::path(plot).replace_extension(".frf.csv")).substr(0, 24),
            "f_Hz,motor_magnitude_dB,");
}

// The 95 % intervals hold the error on random frictionless axes (T_M + T_L 0.1-1 s, T_L/T_M
// 0.05-1, k_t 3-30, delta_0 0.01-0.2) as often as they say: the fit's own held omega_0's on
// 81 % of 100, the replicas' (identification/experiment_replicas.hpp) every parameter's on
// 95-96 % of 80. 30 axes: at 95 % the binomial count is 28.5 +- 1.2; 26 or more is asked of
// each parameter.
TEST(IdentifyTwoMassCli, TheIntervalsHoldTheErrorOnRandomAxesAsOftenAsTheySay) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> inertia(0.1, 1.0), ratio(0.05, 1.0), stiffness(3.0, 30.0),
      damping(0.01, 0.2);
  const std::vector<std::string> names{"T_M", "T_L", "k_t", "delta_0", "omega_0", "omega_0L"};
  std::map<std::string, int> held;
  constexpr int kAxes = 30;
  for (int k = 0; k < kAxes; ++k) {
    const double J = inertia(rng), r = ratio(rng), k_t = stiffness(rng), d = damping(rng);
    const auto run = run_slimo(
        fmt::format("identify --sil --plant two-mass --set T_M={} --set T_L={} --set k_t={} "
                    "--set delta_0={} --json",
                    J / (1.0 + r), J * r / (1.0 + r), k_t, d));
    ASSERT_EQ(run.status, 0) << run.err;
    const auto j = run.json();
    for (const auto& name : names) {
      const double error = j["parameters"][name].get<double>() - j["simulated"][name].get<double>();
      held[name] += std::abs(error) <= j["confidence"][name].get<double>() ? 1 : 0;
    }
  }
  for (const auto& name : names) {
    EXPECT_GE(held[name], 26) << name << " of " << kAxes;
  }
}

TEST(IdentifyTwoMassCli, InSiTheInertiasAndTheStiffnessAreOnThePlantsBases) {
  const auto [pu, si] = per_unit_and_si("identify --sil --plant two-mass --set T_L=0.1");
  const auto& p = pu["parameters"];
  const auto& s = si["parameters"];
  // The preset's bases: M_n = U_n I_n / Omega_n, Theta_n = 0.2 turn (6.19, 6.21).
  const double omega_n = 1900.0 * 2.0 * M_PI / 60.0, M_n = 200.0 * 20.0 / omega_n;
  const double theta_n = 0.2 * 2.0 * M_PI;
  EXPECT_NEAR(s["J_M_kg_m2"].get<double>(), p["T_M"].get<double>() * M_n / omega_n, 1e-9);
  EXPECT_NEAR(s["J_L_kg_m2"].get<double>(), p["T_L"].get<double>() * M_n / omega_n, 1e-9);
  EXPECT_NEAR(s["K_theta_Nm_per_rad"].get<double>(), p["k_t"].get<double>() * M_n / theta_n, 1e-6);
  EXPECT_EQ(s["delta_0"], p["delta_0"]);
  EXPECT_FALSE(s.contains("T_M"));
}

TEST(IdentifyTwoMassCli, AnAxisWithoutATwistIsNotIdentified) {
  const auto r = run_slimo("identify --sil --plant rigid --kind two-mass");
  EXPECT_EQ(r.status, 5) << r.out << r.err;
  EXPECT_NE(r.err.find("no twist to measure a resonance from"), std::string::npos) << r.err;
}

TEST(IdentifyTwoMassCli, TheLoadsStickingIsSaid) {
  const auto r = run_slimo("identify --sil --plant two-mass --friction 0.01 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto warnings = r.json()["warnings"];
  EXPECT_TRUE(std::any_of(warnings.begin(), warnings.end(), [](const auto& w) {
    return w.template get<std::string>().find("the load sticks at its reversals") !=
           std::string::npos;
  })) << warnings;
}

}  // namespace
}  // namespace slimo
