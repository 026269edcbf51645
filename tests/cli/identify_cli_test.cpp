// `slimo identify` (issue 17): the rigid mechanics of a simulated axis from the drive's own
// experiment, the same from the candump log of it, the plant file `slimo design --plant`
// takes, the plot, and a clear answer with its exit status for each bad experiment.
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

fs::path experiment_file(const std::string& name, const std::string& table) {
  const fs::path path = kOut / name;
  std::ofstream(path) << "[experiment]\n" << table;
  return path;
}

void expect_said(const testing::CommandRun& r, int status, const std::string& says) {
  EXPECT_EQ(r.status, status) << r.out << r.err;
  EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
}

TEST(IdentifyCli, TheSimulatedAxisIsIdentifiedAndItsLogGivesTheSame) {
  const fs::path log = kOut / "identify_axis.log";
  const fs::path plant = kOut / "identify_axis.toml";
  const auto r = run_slimo(
      "identify --sil --set T_m=0.7 --friction 0.03 --torque=-0.01 --json "
      "--candump " +
      log.string() + " --out " + plant.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["kind"], "rigid");
  const auto& p = j["parameters"];
  EXPECT_NEAR(p["T_m"].get<double>(), 0.7, 0.02 * 0.7);
  EXPECT_NEAR(p["coulomb"].get<double>(), 0.03, 0.003);
  EXPECT_NEAR(p["resistant_torque"].get<double>(), -0.01, 0.003);
  EXPECT_NEAR(p["coulomb_forward"].get<double>(), 0.02, 0.006);
  EXPECT_NEAR(p["coulomb_backward"].get<double>(), 0.04, 0.006);
  for (const auto& [name, half] : j["confidence"].items()) {
    EXPECT_GT(half.get<double>(), 0.0) << name;
  }
  EXPECT_LT(j["confidence"]["T_m"].get<double>(), 0.01 * 0.7);
  EXPECT_DOUBLE_EQ(j["simulated"]["T_m"].get<double>(), 0.7);
  EXPECT_DOUBLE_EQ(j["experiment"]["duration_s"].get<double>(), 3.0);
  EXPECT_LE(j["experiment"]["travel"].get<double>(), 0.3);
  EXPECT_GT(j["experiment"]["peak_current"].get<double>(), 0.3);
  EXPECT_LT(j["fit"]["rms_residual"].get<double>(), 0.5);
  EXPECT_EQ(j["plant_file"], plant.string());

  // The bench's log of the same experiment gives the same plant.
  const auto from_log = run_slimo("identify " + log.string() + " --kind rigid --json");
  ASSERT_EQ(from_log.status, 0) << from_log.err;
  EXPECT_EQ(from_log.json()["parameters"], j["parameters"]);
  EXPECT_EQ(from_log.json()["confidence"], j["confidence"]);  // the log holds the experiment
  EXPECT_EQ(from_log.json()["source"], log.string());

  // A log without the experiment's download keeps the fit's intervals, and says so.
  const fs::path bare = kOut / "identify_axis_bare.log";
  {
    std::ifstream in(log);
    std::ofstream out(bare);
    const std::string write = " 02F#";  // IdentificationWrite of node 1: 1 * 32 + 15
    for (std::string line; std::getline(in, line);) {
      if (line.find(write) == std::string::npos) {
        out << line << "\n";
      }
    }
  }
  const auto from_bare = run_slimo("identify " + bare.string() + " --kind rigid --json");
  ASSERT_EQ(from_bare.status, 0) << from_bare.err;
  EXPECT_EQ(from_bare.json()["parameters"], j["parameters"]);
  EXPECT_LE(from_bare.json()["confidence"]["T_m"].get<double>(),
            j["confidence"]["T_m"].get<double>());
  EXPECT_NE(from_bare.json()["warnings"].dump().find("holds no experiment set"), std::string::npos)
      << from_bare.json()["warnings"];

  // The plant file is one `slimo design --plant` takes, its T_m the identified one.
  const auto design = run_slimo("design --plant " + plant.string() + " --json");
  ASSERT_EQ(design.status, 0) << design.err;
  EXPECT_NEAR(design.json()["plant"]["parameters"]["T_m"].get<double>(), p["T_m"].get<double>(),
              1e-8);
}

// A candump log without the frames of one CAN identifier (" 03C#": node 1's command 28): all
// of them, or only every drop_every-th.
fs::path without_frames(const fs::path& log, const std::string& name, const std::string& id,
                        int drop_every = 0) {
  fs::path out_path = kOut / name;
  std::ifstream in(log);
  std::ofstream out(out_path);
  int seen = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.find(id) == std::string::npos || (drop_every > 0 && ++seen % drop_every != 0)) {
      out << line << "\n";
    }
  }
  return out_path;
}

// A board that measures its current streams it (IdentificationCurrent) and the fit takes the
// measured mean as the mechanics' input: an identification on wrong electrical constants (a
// winding's T_a three times the real one, or half the bridge's voltage) still finds T_m within
// 1 %, where on this axis the analog loop emulated from w_1 on those constants is 2-4 % off. A log
// that lost one of the current's frames is refused, the frame named.
TEST(IdentifyCli, TheMeasuredCurrentMakesTheFitIndependentOfTheElectricalConstants) {
  const fs::path log = kOut / "identify_current.log";
  const auto r = run_slimo("identify --sil --json --candump " + log.string());  // T_m = 0.278
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.json()["experiment"]["current"], "measured");
  const fs::path emulated = without_frames(log, "identify_current_emulated.log", " 03C#");
  for (const char* wrong : {"--set T_a=0.08", "--set u_max=0.5"}) {
    const auto measured =
        run_slimo(fmt::format("identify {} --kind rigid {} --json", log.string(), wrong));
    ASSERT_EQ(measured.status, 0) << measured.err;
    EXPECT_EQ(measured.json()["experiment"]["current"], "measured");
    EXPECT_NEAR(measured.json()["parameters"]["T_m"].get<double>(), 0.278, 0.01 * 0.278) << wrong;
    const auto from_w1 =
        run_slimo(fmt::format("identify {} --kind rigid {} --json", emulated.string(), wrong));
    ASSERT_EQ(from_w1.status, 0) << from_w1.err;
    EXPECT_EQ(from_w1.json()["experiment"]["current"], "emulated from w_1");
    EXPECT_GT(std::abs(from_w1.json()["parameters"]["T_m"].get<double>() - 0.278), 0.02 * 0.278)
        << wrong;
  }
  // --no-current-sense on a log leaves its current frames aside: the fit of the log without them.
  const auto aside =
      run_slimo("identify " + log.string() + " --kind rigid --no-current-sense --json");
  const auto stripped = run_slimo("identify " + emulated.string() + " --kind rigid --json");
  ASSERT_EQ(aside.status, 0) << aside.err;
  EXPECT_EQ(aside.json()["experiment"]["current"], "emulated from w_1");
  EXPECT_EQ(aside.json()["parameters"], stripped.json()["parameters"]);
  const fs::path lost = without_frames(log, "identify_current_lost.log", " 03C#", 700);
  expect_said(run_slimo("identify " + lost.string() + " --kind rigid"), 2,
              "its IdentificationCurrent frame was lost");
  // A simulated board without a current sense: the fit emulates the loop, as on the thesis'.
  const auto analog = run_slimo("identify --sil --set T_m=0.5 --no-current-sense --json");
  ASSERT_EQ(analog.status, 0) << analog.err;
  EXPECT_EQ(analog.json()["experiment"]["current"], "emulated from w_1");
  EXPECT_NEAR(analog.json()["parameters"]["T_m"].get<double>(), 0.5, 0.01);
}

// The 95 % intervals hold the error on random axes (T_m 0.1-1 s, Coulomb 0-0.05, m_r
// +-0.02) as often as they say: the fit's own (the jackknife's over the runs) held T_m's on
// 67-72 % of them, the replicas' (identification/experiment_replicas.hpp) on 95-96 % of 300.
// 40 axes: at 95 % the binomial count is 38 +- 1.4; 34 or more is asked.
TEST(IdentifyCli, TheIntervalsHoldTheErrorOnRandomAxesAsOftenAsTheySay) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> inertia(0.1, 1.0), friction(0.0, 0.05),
      torque(-0.02, 0.02);
  int held = 0, friction_held = 0;
  constexpr int kAxes = 40;
  for (int k = 0; k < kAxes; ++k) {
    const double T_m = inertia(rng), coulomb = friction(rng), m_r = torque(rng);
    const auto r = run_slimo(fmt::format(
        "identify --sil --set T_m={} --friction {} --torque={} --json", T_m, coulomb, m_r));
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = r.json();
    const auto within = [&](const char* name, double truth) {
      return std::abs(j["parameters"][name].get<double>() - truth) <=
             j["confidence"][name].get<double>();
    };
    held += within("T_m", T_m) ? 1 : 0;
    friction_held += within("coulomb", coulomb) ? 1 : 0;
  }
  EXPECT_GE(held, 34) << "of " << kAxes;
  EXPECT_GE(friction_held, 34) << "of " << kAxes;
}

TEST(IdentifyCli, InSiTheInertiaAndTorquesAreOnThePlantsBases) {
  const auto [p, s] = per_unit_and_si("identify --sil --set T_m=0.4 --friction 0.02");
  // The bench's bases: M_n = U_n I_n / Omega_n, J = T_m M_n / Omega_n (5.13).
  const double omega_n = 1900.0 * 2.0 * 3.14159265358979 / 60.0;
  const double M_n = 200.0 * 20.0 / omega_n;
  EXPECT_NEAR(s["parameters"]["J_kg_m2"].get<double>(),
              p["parameters"]["T_m"].get<double>() * M_n / omega_n, 1e-9);
  EXPECT_NEAR(s["parameters"]["coulomb_Nm"].get<double>(),
              p["parameters"]["coulomb"].get<double>() * M_n, 1e-9);
  EXPECT_NEAR(s["confidence"]["J_kg_m2"].get<double>(),
              p["confidence"]["T_m"].get<double>() * M_n / omega_n, 1e-9);
  EXPECT_NEAR(s["simulated"]["coulomb_Nm"].get<double>(), 0.02 * M_n, 1e-9);
  EXPECT_FALSE(s["parameters"].contains("T_m"));
  const auto text = run_slimo("identify --sil --set T_m=0.4 --units si");
  EXPECT_NE(text.out.find(" kg m^2"), std::string::npos) << text.out;
}

TEST(IdentifyCli, ThePlotShowsTheMeasuredCountsAgainstTheModel) {
  const fs::path plot = kOut / "identify_plot.svg";
  const auto r = run_slimo("identify --sil --friction 0.01 --plot " + plot.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("T_m "), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(plot));
  std::ifstream data(kOut / "identify_plot.plot.csv");
  std::string line;
  std::getline(data, line);
  EXPECT_EQ(line, "t_s,motor_counts,model_counts,w1");
  int fitted = 0, rows = 0;
  while (std::getline(data, line)) {
    ++rows;
    fitted += line.find(",,") == std::string::npos ? 1 : 0;
  }
  EXPECT_EQ(rows, 1200);
  EXPECT_GT(fitted, 800);  // the runs of motion; the samples next to a reversal have no model
}

TEST(IdentifyCli, AnExperimentTheDriveRefusesNamesItsKeyAndLine) {
  const fs::path big = experiment_file("identify_big.toml", "kind = \"steps\"\namplitude = 5\n");
  expect_said(run_slimo("identify --sil --experiment " + big.string()), 2,
              big.string() +
                  ":3: amplitude: refused by the drive: amplitude 5 must be in (0, "
                  "k_i i_max = ");
  const fs::path unknown = experiment_file("identify_unknown.toml", "amplitud = 0.2\n");
  expect_said(run_slimo("identify --sil --experiment " + unknown.string()), 2,
              "unknown key 'amplitud' in [experiment]");
  const fs::path kind = experiment_file("identify_kind.toml", "kind = \"sine\"\n");
  expect_said(run_slimo("identify --sil --experiment " + kind.string()), 2,
              "'kind' in [experiment] is one of steps, prbs, chirp");
}

TEST(IdentifyCli, AnExperimentThatLeavesItsWindowFaultsWithWhatToChange) {
  const fs::path narrow =
      experiment_file("identify_narrow.toml", "travel = 0.01\nk_p = 0\nk_d = 0\n");
  expect_said(run_slimo("identify --sil --experiment " + narrow.string()), 3,
              "(10): the axis left its window; widen the experiment's travel");
}

TEST(IdentifyCli, TooLittleExcitationIsNotIdentifiedAndSaysWhatToChange) {
  const fs::path weak =
      experiment_file("identify_weak.toml", "amplitude = 0.02\nk_p = 40\nk_d = 10\n");
  const auto r = run_slimo("identify --sil --friction 0.01 --json --experiment " + weak.string());
  EXPECT_EQ(r.status, 5) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.err);
  EXPECT_EQ(j["class"], "not_identified");
  EXPECT_NE(j["message"].get<std::string>().find("raise the amplitude"), std::string::npos)
      << j["message"];
}

TEST(IdentifyCli, ALineThatDoesNotSayWhatToIdentifyIsRefused) {
  expect_said(run_slimo("identify"), 2, "name the experiment's data: --sil");
  const fs::path log = kOut / "identify_plain_sil.log";
  ASSERT_EQ(run_slimo("sil --duration 0.1 --candump " + log.string()).status, 0);
  expect_said(run_slimo("identify " + log.string()), 2, "give --kind rigid");
  expect_said(run_slimo("identify " + log.string() + " --kind rigid --friction 0.1"), 2,
              "--friction describes the simulated axis (--sil)");
  expect_said(run_slimo("identify " + log.string() + " --kind rigid --candump other.log"), 2,
              "--candump describes a run (--sil or --bus)");
  expect_said(run_slimo("identify " + log.string() + " --kind rigid"), 2,
              "no IdentificationSample frame of node 1");
  expect_said(run_slimo("identify --sil --out " + log.string() + " --candump " + log.string()), 2,
              "");
}

}  // namespace
}  // namespace slimo
