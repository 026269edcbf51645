// The SI plant file (parameters/plant_file.hpp): a motor's datasheet, its load behind an
// elastic transmission, friction and the amplifier's current limit, to the per-unit plant.
#include "parameters/plant_file.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "parameters/toml_reader.hpp"

namespace slimo::parameters {
namespace {

namespace fs = std::filesystem;

// The thesis bench's motor (5.3) in SI on its bases: U_n = 200 V, I_n = 20 A, 1900 rpm,
// Theta_n = 0.2 turn, so M_n = U_n I_n / Omega_n = 20.10 N m; J is the motor side of 6.6.
constexpr const char* kBenchMotor =
    "[datasheet]\nR = 0.307\nL = 8.148e-3\nJ = 0.026872\ntorque_constant = 1.0052\n"
    "U_n = 200.0\nI_n = 20.0\nOmega_n = 1900.0\nTheta_n = 0.2\ncounts_per_turn = 7200\n";

constexpr double kOmega_n = 1900.0 * 2.0 * std::numbers::pi / 60.0;  // [rad/s]
constexpr double kTheta_n = 0.2 * 2.0 * std::numbers::pi;            // [rad]
constexpr double kM_n = 200.0 * 20.0 / kOmega_n;                     // [N m]

fs::path write(const std::string& name, const std::string& body) {
  const fs::path path = fs::path(SLIMO_TEST_OUTPUT_DIR) / name;
  std::ofstream(path) << body;
  return path;
}

plant_models::PlantParameters plant(const std::string& name, const std::string& tables) {
  return read_plant_file(write(name, kBenchMotor + tables));
}

TEST(PlantFile, TheTwoMassBenchInSiGivesTheThesisPerUnitAxis) {
  // J_L = T_L M_n / Omega_n and K = k_t M_n / Theta_n for the 6.6 values, a direct coupling.
  const auto p = plant("bench_two_mass.toml",
                       "[load]\nJ = 0.0012123\nK_theta = 166.3\ndelta_0 = 0.4\n"
                       "[friction]\ncoulomb_Nm = 1.0\nstiction_Nm = 1.5\n");
  EXPECT_EQ(p.kind, plant_models::PlantKind::TwoMass);
  EXPECT_NEAR(p.T_M, 0.266, 0.266 * 1e-3);  // 6.6
  EXPECT_NEAR(p.T_L, 0.012, 0.012 * 1e-3);
  EXPECT_NEAR(p.k_t, 10.4, 10.4 * 1e-3);
  EXPECT_DOUBLE_EQ(p.delta_0, 0.4);
  EXPECT_NEAR(p.defaults.coulomb, 1.0 / kM_n, 1e-12);
  EXPECT_NEAR(p.defaults.stiction, 1.5 / kM_n, 1e-12);
  EXPECT_FALSE(p.defaults.current_limit.has_value());
}

// The README's example file is the thesis' two-mass bench (6.6), held to the preset.
TEST(PlantFile, TheExampleFileIsTheThesisTwoMassAxis) {
  const auto file =
      read_plant_file(fs::path(SLIMO_SOURCE_DIR) / "scenarios/plants/thesis-two-mass-si.toml");
  const auto thesis = plant_models::preset("two-mass").value();
  for (const auto* d : plant_models::parameters_of(plant_models::PlantKind::TwoMass)) {
    const double want = plant_models::get_parameter(thesis, *d);
    EXPECT_NEAR(plant_models::get_parameter(file, *d), want, 2e-3 * std::abs(want)) << d->name;
  }
  EXPECT_DOUBLE_EQ(file.defaults.current_limit.value(), 1.2);
  EXPECT_NEAR(file.defaults.coulomb, 1.0 / kM_n, 1e-12);
}

TEST(PlantFile, AGearAndAScrewAreReferredToTheMotorShaft) {
  // A gear of 4 motor turns per load turn: J / 16, K / 16, a load torque / 4.
  const auto geared = plant("geared.toml",
                            "[load]\nJ = 0.016\ngear_ratio = 4\nK_theta = 1600\ndelta_0 = 0.2\n"
                            "[friction]\ncoulomb_Nm = 2.0\n");
  EXPECT_NEAR(geared.T_L, 0.001 * kOmega_n / kM_n, 1e-12);
  EXPECT_NEAR(geared.k_t, 100.0 * kTheta_n / kM_n, 1e-9);
  EXPECT_NEAR(geared.defaults.coulomb, 0.5 / kM_n, 1e-12);
  EXPECT_DOUBLE_EQ(geared.defaults.stiction, geared.defaults.coulomb);  // stiction: coulomb
  // A 200 kg table on a 10 mm screw: alpha = 0.01 / 2 pi (6.1), m alpha^2 (6.5), K_l alpha^2
  // (6.7), F alpha (6.4).
  const auto table = plant("table.toml",
                           "[load]\nmass = 200\nscrew_lead = 0.01\nK_l = 2e8\ndelta_0 = 0.4\n"
                           "[friction]\ncoulomb_N = 300\nstiction_N = 400\n"
                           "[motor_friction]\ncoulomb_Nm = 0.1\n");
  const double alpha = 0.01 / (2.0 * std::numbers::pi);
  EXPECT_NEAR(table.T_L, 200.0 * alpha * alpha * kOmega_n / kM_n, 1e-12);
  EXPECT_NEAR(table.k_t, 2e8 * alpha * alpha * kTheta_n / kM_n, 1e-9);
  EXPECT_NEAR(table.defaults.coulomb, 300.0 * alpha / kM_n, 1e-12);
  EXPECT_NEAR(table.defaults.stiction, 400.0 * alpha / kM_n, 1e-12);
  EXPECT_NEAR(table.defaults.motor_coulomb, 0.1 / kM_n, 1e-12);
}

TEST(PlantFile, TheAmplifiersCurrentLimitIsPerUnitOnI_n) {
  const auto p = plant("amplifier.toml", "");
  EXPECT_FALSE(p.defaults.current_limit.has_value());
  const auto limited = read_plant_file(
      write("amplifier_limited.toml", std::string(kBenchMotor) + "current_limit = 24\n"));
  ASSERT_TRUE(limited.defaults.current_limit.has_value());
  EXPECT_DOUBLE_EQ(*limited.defaults.current_limit, 1.2);
  EXPECT_EQ(limited.kind, plant_models::PlantKind::Rigid);
}

void expect_refused(const std::string& name, const std::string& body, const std::string& message) {
  try {
    (void)read_plant_file(write(name, body));
    ADD_FAILURE() << name << " was accepted";
  } catch (const ParameterFileError& e) {
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
  }
}

TEST(PlantFile, ABadLoadFrictionOrLimitIsRefusedByName) {
  struct Case {
    const char* file;
    std::string body;
    const char* message;
  };
  const std::string m = kBenchMotor;
  const std::string table = m + "[load]\nmass = 2\nscrew_lead = 0.01\nK_l = 1\ndelta_0 = 0\n";
  const Case cases[] = {
      {"mixed.toml", table + "J = 1\n", "gives both J (a rotary load) and mass"},
      {"screw_gear.toml", table + "gear_ratio = 2\n",
       "screw_gear.toml:16: [load] gear_ratio is for a rotary load"},
      {"no_damping.toml", m + "[load]\nJ = 1\nK_theta = 1\n",
       "no_damping.toml:11: missing key 'delta_0' in [load]"},
      {"no_stiffness.toml", m + "[load]\nJ = 1\ndelta_0 = 0.4\n", "K_theta = 0 is out of range"},
      {"force_unit.toml", table + "[friction]\ncoulomb_Nm = 1\n",
       "unknown key 'coulomb_Nm' in [friction]"},
      {"stiction.toml", m + "[friction]\ncoulomb_Nm = 2\nstiction_Nm = 1\n",
       "[friction] needs stiction >= coulomb >= 0"},
      {"motor_side.toml", m + "[motor_friction]\ncoulomb_Nm = 1\n",
       "[motor_friction] is the motor side of a plant with a [load]"},
      {"limit.toml", m + "current_limit = 0\n",
       "limit.toml:11: 'current_limit' in [datasheet] must be > 0 [A]"},
      {"state_space_load.toml",
       "[state_space]\nstates = [\"x\"]\nA = [[0]]\nb = [1]\nc = [1]\n[load]\nJ = 1\n",
       "[load] is for a motor's [datasheet]"},
  };
  for (const auto& c : cases) {
    expect_refused(c.file, c.body, c.message);
  }
}

TEST(PlantFile, APerUnitPlantReadsBackAsItWasWritten) {
  for (const char* name : {"rigid", "two-mass"}) {
    plant_models::PlantParameters p = *plant_models::preset(name);
    p.T_m = 0.4321;
    p.T_L = 0.0345;
    p.preset = "identified";
    p.defaults.coulomb = 0.0123;
    p.defaults.stiction = 0.0123;
    p.defaults.viscous = 0.004;
    p.defaults.motor_coulomb = 0.0021;
    p.defaults.motor_stiction = 0.003;
    const std::string text = per_unit_plant_text(p, {"identified by a test", "second line"});
    EXPECT_TRUE(text.starts_with("# identified by a test\n# second line\n[per_unit]\n")) << text;
    const auto back = read_plant_file(write(fmt::format("per_unit_{}.toml", name), text));
    EXPECT_EQ(back.kind, p.kind);
    EXPECT_EQ(back.preset, "identified");
    for (const auto* d : plant_models::parameters_of(p.kind)) {
      EXPECT_NEAR(plant_models::get_parameter(back, *d), plant_models::get_parameter(p, *d),
                  1e-8 * std::abs(plant_models::get_parameter(p, *d)))
          << d->name;
    }
    EXPECT_DOUBLE_EQ(back.defaults.coulomb, 0.0123);
    EXPECT_DOUBLE_EQ(back.defaults.viscous, 0.004);
    // The motor side's friction: a two-mass plant's own table, none on a rigid one.
    const bool two_mass = p.kind == plant_models::PlantKind::TwoMass;
    EXPECT_EQ(text.find("[motor_friction]") != std::string::npos, two_mass);
    EXPECT_DOUBLE_EQ(back.defaults.motor_coulomb, two_mass ? 0.0021 : 0.0);
    EXPECT_DOUBLE_EQ(back.defaults.motor_stiction, two_mass ? 0.003 : 0.0);
  }
}

TEST(PlantFile, APerUnitPlantMustGiveEveryParameterOfItsKind) {
  const std::string rigid = per_unit_plant_text(*plant_models::preset("rigid"), {});
  const std::string two_mass = per_unit_plant_text(*plant_models::preset("two-mass"), {});
  std::string no_T_m = rigid;
  no_T_m.erase(no_T_m.find("T_m = "),
               no_T_m.find('\n', no_T_m.find("T_m = ")) - no_T_m.find("T_m = ") + 1);
  struct Case {
    const char* file;
    std::string body;
    const char* message;
  };
  const Case cases[] = {
      {"pu_missing.toml", no_T_m, "missing key 'T_m' in [per_unit]"},
      {"pu_kind.toml", "[per_unit]\nkind = \"state-space\"\n", "is \"rigid\" or \"two-mass\""},
      {"pu_foreign.toml", "[per_unit]\nkind = \"rigid\"\nk_t = 3\n",
       "unknown key 'k_t' in [per_unit]"},
      {"pu_friction.toml",
       rigid.substr(0, rigid.find("[friction]")) + "[friction]\ncoulomb = 0.02\nstiction = 0.01\n",
       "[friction] needs stiction >= coulomb >= 0"},
      {"pu_datasheet.toml", rigid + std::string(kBenchMotor), "unknown key 'datasheet'"},
      {"pu_motor_side.toml", rigid + "[motor_friction]\ncoulomb = 0.01\n",
       "[motor_friction] is the motor side of a two-mass plant"},
      {"pu_motor_stiction.toml",
       two_mass.substr(0, two_mass.find("[motor_friction]")) +
           "[motor_friction]\ncoulomb = 0.02\nstiction = 0.01\n",
       "[motor_friction] needs stiction >= coulomb >= 0"},
  };
  for (const auto& c : cases) {
    expect_refused(c.file, c.body, c.message);
  }
}

}  // namespace
}  // namespace slimo::parameters
