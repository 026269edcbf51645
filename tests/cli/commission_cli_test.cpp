// `slimo commission --sil` (issue 17, deliverables 3 and 4): identify the axis, design from
// the identified plant, download the set over the bus, make the verification step, report.
// On axes drawn at random within the ranges, the design from the identified plant,
// evaluated on the true axis, has every closed-loop pole within 5 % of the design on the true
// parameters, and its step's overshoot within 1 point and rise time within 10 % of that
// design's.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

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

void expect_commissioned(const std::string& axis) {
  const auto r = run_slimo("commission --sil --json " + axis);
  ASSERT_EQ(r.status, 0) << axis << "\n" << r.out << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["verdict"], "commissioned") << axis;
  const auto& t = j["true_axis"];
  EXPECT_LE(t["largest_pole_error"].get<double>(), 0.05) << axis;
  EXPECT_TRUE(t["poles_agree"].get<bool>()) << axis;
  EXPECT_TRUE(t["step_agrees"].get<bool>()) << axis << t["checks_failed"];
  // No overshoot is null (the set point never crossed): 0 points.
  const auto overshoot = [](const nlohmann::json& v) {
    return v.is_null() ? 0.0 : v.get<double>();
  };
  EXPECT_NEAR(overshoot(j["measured"]["overshoot_pct"]), overshoot(t["step"]["overshoot_pct"]), 1.0)
      << axis;
  const double rise = t["step"]["rise_time_90_s"].get<double>();
  EXPECT_NEAR(j["measured"]["rise_time_90_s"].get<double>(), rise, 0.1 * rise) << axis;
}

TEST(CommissionCli, RandomAxesAreCommissionedAsTheirTrueDesignWouldBe) {
  std::mt19937 rng(17171);
  std::uniform_real_distribution<double> T_m(0.1, 1.0), coulomb(0.0, 0.05), m_r(-0.02, 0.02);
  for (int k = 0; k < 6; ++k) {
    expect_commissioned(
        fmt::format("--set T_m={} --friction {} --torque={}", T_m(rng), coulomb(rng), m_r(rng)));
  }
}

TEST(CommissionCli, TheReportSaysWhatWasIdentifiedDesignedDownloadedAndMeasured) {
  const fs::path log = kOut / "commission.log";
  const fs::path set = kOut / "commission_set.toml";
  const fs::path plant = kOut / "commission_plant.toml";
  const auto r =
      run_slimo("commission --sil --set T_m=0.4 --friction 0.02 --step 10 --candump " +
                log.string() + " --params-out " + set.string() + " --out " + plant.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto identified = r.out.find("identified         T_m ");
  ASSERT_NE(identified, std::string::npos) << r.out;
  EXPECT_NEAR(std::stod(r.out.substr(identified + 23)), 0.4, 0.002) << r.out;
  for (const char* line : {"design             position-integrator", "gains              ",
                           "downloaded         the parameter set", "predicted step     overshoot",
                           "measured step      overshoot", "over a count       overshoot",
                           "verdict            commissioned"}) {
    EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
  }
  // The verification's log holds the download: the unlock and the CRC commit of the set.
  const auto decoded = run_slimo("decode " + (kOut / "commission-verification.log").string());
  EXPECT_NE(decoded.out.find("ParameterUnlock"), std::string::npos);
  EXPECT_NE(decoded.out.find("ParameterCommit"), std::string::npos);
  // The set written is the one that ran: slimo sil --params runs it on the same axis.
  const auto again =
      run_slimo("sil --params " + set.string() + " --friction 0.02 --set T_m=0.4 --step 10 --json");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(again.json()["outcome"], "settled");
  EXPECT_TRUE(fs::exists(plant));
}

// The rule's rho (6.12.2): no closed-loop pole decays slower than -rho (1 % allowed; rho as
// the report prints it, to 5 digits).
// Whether a commission report warns that the identification leaves its poles uncertain.
bool warns_of_uncertain_poles(const nlohmann::json& report) {
  return std::any_of(report["warnings"].begin(), report["warnings"].end(), [](const auto& w) {
    return w.template get<std::string>().find("poles uncertain by") != std::string::npos;
  });
}

void expect_no_pole_slower_than_rho(const nlohmann::json& design) {
  const std::string chosen = design["poles_chosen"].get<std::string>();
  ASSERT_EQ(chosen.rfind("rho = ", 0), 0U) << chosen;
  const double rho = std::stod(chosen.substr(6));
  for (const auto& p : design["closed_loop_poles"]) {
    EXPECT_LE(p[0].get<double>(), -0.99 * rho * (1.0 - 1e-4)) << design["closed_loop_poles"];
  }
}

// An axis on which a computed pole aligns with the four at two values of rho, one of them
// leaving another pole near 0 (-0.46 rad/s at rho = 126: a step that creeps for seconds): the
// rule takes no rho beyond the largest with no slower pole (about 95), and the step settles.
TEST(CommissionCli, TheTwoMassRuleLeavesNoPoleSlowerThanRho) {
  const auto r = run_slimo(
      "commission --sil --plant two-mass --set T_M=0.1087 --set T_L=0.08125 --set k_t=11.48 "
      "--set delta_0=0.1808 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = r.json();
  expect_no_pole_slower_than_rho(j["design"]);
  EXPECT_EQ(j["measured"]["outcome"], "settled");
  EXPECT_EQ(j["true_axis"]["step"]["outcome"], "settled");
}

// The thesis' two-mass bench (6.6): identified from both encoders, designed by the partial
// structure's rule (6.12.2). Its load is light (T_L / T_M = 0.05) and the experiment leaves
// T_L and k_t +-13 %: no rho keeps the poles within 3 %, so rho is the fastest of those that
// leave them nearly the least uncertain, below the thesis' 148 (the rule's conditions alone).
TEST(CommissionCli, TheTwoMassBenchIsCommissionedByThePartialStructuresRule) {
  const auto r = run_slimo("commission --sil --plant two-mass --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["verdict"], "commissioned");
  EXPECT_EQ(j["identified"]["kind"], "two-mass");
  EXPECT_EQ(j["design"]["structure"], "two-mass-partial");
  const std::string chosen = j["design"]["poles_chosen"].get<std::string>();
  ASSERT_EQ(chosen.rfind("rho = ", 0), 0U) << chosen;
  EXPECT_GT(std::stod(chosen.substr(6)), 90.0) << chosen;
  EXPECT_LT(std::stod(chosen.substr(6)), 148.0) << chosen;
  EXPECT_NE(chosen.find("none keeps them within 3 %"), std::string::npos) << chosen;
  expect_no_pole_slower_than_rho(j["design"]);
  // The verification step stays in the linear design's range: K_thetaL step = half the
  // current limit, or 100 encoder counts if that is more (the bench: 1440 counts per unit).
  const double k_theta = j["design"]["gains"]["K_thetaL"].get<double>();
  EXPECT_DOUBLE_EQ(j["step"].get<double>(), std::max(0.5 / k_theta, 100.0 / 1440.0));
  EXPECT_LT(j["measured"]["overshoot_pct"].get<double>(), 15.0);  // fig. 6.19a: about 10 %
  const auto& t = j["true_axis"];
  EXPECT_TRUE(t["step_agrees"].get<bool>()) << t["checks_failed"];
  EXPECT_LE(t["largest_pole_error"].get<double>(), 0.05);
  EXPECT_EQ(j["measured"]["outcome"], "settled");
}

// The report of an axis commissioned by a fallback structure: its rule's poles and reason
// said, no pole slower than -rho, the step settled as on the true axis.
nlohmann::json expect_commissioned_by(const std::string& axis, const std::string& structure,
                                      const std::string& imposed, const std::string& why) {
  const auto r = run_slimo("commission --sil --plant two-mass " + axis + " --json");
  EXPECT_EQ(r.status, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["design"]["structure"], structure);
  const std::string chosen = j["design"]["poles_chosen"].get<std::string>();
  EXPECT_NE(chosen.find(imposed), std::string::npos) << chosen;
  EXPECT_NE(chosen.find(why), std::string::npos) << chosen;
  expect_no_pole_slower_than_rho(j["design"]);
  EXPECT_EQ(j["verdict"], "commissioned");
  EXPECT_EQ(j["measured"]["outcome"], "settled");
  EXPECT_TRUE(j["true_axis"]["step_agrees"].get<bool>()) << j["true_axis"]["checks_failed"];
  return j;
}

// An axis whose partial design (6.12.2) needs K_nM beyond its maximum at every rho (a heavy
// motor: its computed poles stay fast) is designed by the complete structure (6.10), every
// pole imposed, by the same rule; its step settles as predicted, and the report says how
// uncertain its poles are (its five dominant poles, imposed close together, split apart under
// a small error of T_L: +1.2 % moves them up to 66 % here).
TEST(CommissionCli, AnAxisThePartialStructureCannotServeIsDesignedByTheCompleteOne) {
  const auto j = expect_commissioned_by(
      "--set T_M=0.5 --set T_L=0.05 --set k_t=5 --set delta_0=0.05", "two-mass-complete",
      "five poles aligned, -rho, -rho +- j rho/2 and -rho +- j rho",
      "no partial design (6.12.2) keeps its gains within their maxima");
  const double uncertain = j["design"]["pole_uncertainty"]["largest_pole_shift"].get<double>();
  const bool warned = warns_of_uncertain_poles(j);
  EXPECT_EQ(warned, uncertain > 0.05);
  EXPECT_TRUE(j["true_axis"]["largest_pole_error"].get<double>() <= 0.05 || warned);
}

// An axis neither the partial nor the complete structure serves (a light motor, a very light
// stiff load: its resonance, 800 rad/s, beyond what T_E = 2.5 ms controls, 3.23) is designed
// on the load side alone (6.14): three poles aligned at -rho (6.105), rho such that the
// oscillating pair is no slower (the quasi-rigid response, 6.14.2); compared with the design
// of that structure on the true axis.
TEST(CommissionCli, AnAxisNeitherFullStructureServesIsDesignedOnTheLoadSide) {
  const auto j =
      expect_commissioned_by("--set T_M=0.128 --set T_L=0.0077 --set k_t=29.5 --set delta_0=0.066",
                             "two-mass-load", "three poles aligned, -rho and -rho +- j rho (6.105)",
                             "neither a partial (6.12.2) nor a complete design (6.10.5) fits");
  EXPECT_LE(j["true_axis"]["largest_pole_error"].get<double>(), 0.05);
}

// Two-mass axes drawn at random (T_L / T_M 0.05-1, k_t 3-30, delta_0 0.01-0.2, the sum of
// the time constants 0.1-1 s): each is commissioned with its step as the design on the true
// axis makes it, or refused with the reason. rho is as large as the identification's
// intervals allow (its poles within 3 % of them), so the poles on the true axis are within 5 %
// of the true design's, or the report says that the intervals leave them uncertain by more:
// every partial design's are within (measured: 54 of 57 on 80 axes), the complete
// structure's, fragile, are said. The steps are compared over a count of set points: one
// 100-count step's overshoot moves by a point with where the counts fall.
TEST(CommissionCli, RandomTwoMassAxesMatchTheirTrueDesignOrSayTheirPolesAreUncertain) {
  std::mt19937 rng(1706);
  std::uniform_real_distribution<double> J(0.1, 1.0), ratio(0.05, 1.0), k_t(3.0, 30.0),
      delta_0(0.01, 0.2);
  int partial = 0, within = 0, complete = 0;
  for (int k = 0; k < 12; ++k) {
    const double sum = J(rng), r = ratio(rng);
    const std::string axis =
        fmt::format("--plant two-mass --set T_M={} --set T_L={} --set k_t={} --set delta_0={}",
                    sum / (1.0 + r), sum * r / (1.0 + r), k_t(rng), delta_0(rng));
    const auto run = run_slimo("commission --sil --json " + axis);
    if (run.status == 2) {
      EXPECT_NE(run.err.find("no partial two-mass design (6.12.2)"), std::string::npos) << axis;
      continue;
    }
    ASSERT_EQ(run.status, 0) << axis << "\n" << run.err;
    const auto j = run.json();
    const bool is_partial = j["design"]["structure"] == "two-mass-partial";
    ++(is_partial ? partial : complete);
    EXPECT_EQ(j["verdict"], "commissioned") << axis;
    EXPECT_TRUE(j["true_axis"]["step_agrees"].get<bool>()) << axis;
    const auto& u = j["design"]["pole_uncertainty"];
    const bool warned = warns_of_uncertain_poles(j);
    EXPECT_EQ(warned,
              u["largest_pole_shift"].is_null() || u["largest_pole_shift"].get<double>() > 0.05)
        << axis;
    const double error = j["true_axis"]["largest_pole_error"].get<double>();
    within += is_partial && error <= 0.05 ? 1 : 0;
    EXPECT_TRUE(error <= 0.05 || warned) << axis << " pole error " << error;
  }
  EXPECT_GE(partial, 5);  // the draw holds axes of both structures
  EXPECT_GE(complete, 1);
  EXPECT_EQ(within, partial);
}

TEST(CommissionCli, InSiTheReportIsOnTheIdentifiedPlantsBases) {
  const auto [p, s] = per_unit_and_si("commission --sil --set T_m=0.4 --step 10");
  // The bench's bases: Theta_n = 0.2 turn, M_n / Omega_n = U_n I_n / Omega_n^2.
  const double theta_n = 0.2 * 2.0 * M_PI, omega_n = 1900.0 * 2.0 * M_PI / 60.0;
  EXPECT_NEAR(s["step_rad"].get<double>(), 10.0 * theta_n, 1e-9);
  EXPECT_FALSE(s.contains("step"));
  EXPECT_NEAR(s["identified"]["parameters"]["J_kg_m2"].get<double>(),
              p["identified"]["parameters"]["T_m"].get<double>() * 4000.0 / (omega_n * omega_n),
              1e-9);
  EXPECT_NEAR(s["measured"]["final_error_rad"].get<double>(),
              p["measured"]["final_error"].get<double>() * theta_n, 1e-9);
  EXPECT_EQ(s["measured"]["overshoot_pct"], p["measured"]["overshoot_pct"]);
  // The gains as slimo design --units si names them: amperes per SI unit.
  EXPECT_TRUE(s["design"]["gains"].contains("K_theta_A_per_rad")) << s["design"]["gains"];
  EXPECT_EQ(s["verdict"], p["verdict"]);
  const auto text = run_slimo("commission --sil --set T_m=0.4 --step 10 --units si");
  EXPECT_NE(text.out.find("identified         J_kg_m2 0.04"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("step 12.5664 rad"), std::string::npos) << text.out;
}

TEST(CommissionCli, ABadLineOrAnAxisItCannotIdentifyIsRefused) {
  const auto no_sil = run_slimo("commission");
  EXPECT_EQ(no_sil.status, 2);
  EXPECT_NE(no_sil.err.find("give --sil"), std::string::npos) << no_sil.err;
  // An axis no two-mass structure's rule (6.12.2, 6.10.5, 6.14.2) finds a design for (a heavy
  // motor, a light load): said, with what to do.
  const auto undesignable = run_slimo(
      "commission --sil --plant two-mass --set T_M=0.9 --set T_L=0.08 --set k_t=26 "
      "--set delta_0=0.05");
  EXPECT_EQ(undesignable.status, 2);
  EXPECT_NE(undesignable.err.find("no partial two-mass design (6.12.2)"), std::string::npos)
      << undesignable.err;
  // ... naming the stable design that comes closest and the gain it needs beyond its maximum.
  EXPECT_NE(undesignable.err.find("the closest, rho = "), std::string::npos) << undesignable.err;
  EXPECT_NE(undesignable.err.find("needs K_nM = "), std::string::npos) << undesignable.err;
  EXPECT_NE(undesignable.err.find("nor a complete one (6.10.5), nor one on the load side alone "
                                  "(6.14.2)"),
            std::string::npos)
      << undesignable.err;
  const auto still = run_slimo("commission --sil --set T_m=1e9");
  EXPECT_EQ(still.status, 5) << still.err;
  const auto step = run_slimo("commission --sil --step nan");
  EXPECT_EQ(step.status, 2) << step.err;
}

}  // namespace
}  // namespace slimo
