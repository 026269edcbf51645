#include "plant_models/plant_parameters.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "parameters/plant_file.hpp"
#include "plant_models/datasheet_motor.hpp"
#include "plant_models/linear_models.hpp"
#include "tests/support/enum_names_check.hpp"

namespace slimo::plant_models {
namespace {

TEST(PlantPresets, RigidBenchOfThesis_5_3) {
  const auto p = *preset("rigid");
  EXPECT_EQ(p.kind, PlantKind::Rigid);
  EXPECT_DOUBLE_EQ(p.T_a, 26.54e-3);
  EXPECT_DOUBLE_EQ(p.r_a, 0.0307);
  EXPECT_DOUBLE_EQ(p.T_m, 278e-3);
  EXPECT_DOUBLE_EQ(p.T_theta, 6.316e-3);
  EXPECT_DOUBLE_EQ(p.N_cap, 1440.0);
  EXPECT_DOUBLE_EQ(p.delta_sh, 0.1);
  EXPECT_DOUBLE_EQ(p.nominal.U_n, 200.0);
  // T_theta = Theta_n / Omega_n (5.15): 0.2 turn at 1900 rpm.
  EXPECT_NEAR(p.nominal.Theta_n_turn / (p.nominal.Omega_n_rpm / 60.0), p.T_theta, 1e-6);
}

TEST(PlantPresets, TwoMassBenchOfThesis_6_6) {
  const auto p = *preset("two-mass");
  EXPECT_EQ(p.kind, PlantKind::TwoMass);
  EXPECT_DOUBLE_EQ(p.T_M, 266e-3);
  EXPECT_DOUBLE_EQ(p.T_L, 12e-3);
  EXPECT_DOUBLE_EQ(p.k_t, 10.4);
  EXPECT_DOUBLE_EQ(p.delta_0, 0.4);
  EXPECT_DOUBLE_EQ(p.total_mechanical_time_constant(), 278e-3);
  EXPECT_FALSE(preset("three-mass"));
}

TEST(PlantParameters, OverrideByNameAndRejectBadValues) {
  auto p = *preset("two-mass");
  EXPECT_FALSE(set_parameter(p, "T_L", 24e-3));
  EXPECT_DOUBLE_EQ(p.T_L, 24e-3);
  EXPECT_FALSE(set_parameter(p, "delta_0", 0.0));     // an undamped screw is allowed (6.8.4)
  const auto unknown = set_parameter(p, "T_m", 0.3);  // rigid only
  ASSERT_TRUE(unknown);
  EXPECT_NE(unknown->find("unknown parameter 'T_m' for the two-mass plant"), std::string::npos);
  const auto negative = set_parameter(p, "k_t", -1.0);
  ASSERT_TRUE(negative);
  EXPECT_NE(negative->find("k_t"), std::string::npos);
  EXPECT_NE(negative->find("out of range"), std::string::npos);
  EXPECT_TRUE(set_parameter(p, "T_a", std::nan("")));
  auto r = *preset("rigid");
  EXPECT_TRUE(set_parameter(r, "delta_0", 0.4));
  EXPECT_FALSE(set_parameter(r, "Omega_n", 3000.0));
  EXPECT_DOUBLE_EQ(r.nominal.Omega_n_rpm, 3000.0);
}

TEST(DatasheetMotor, MaxonF2260Winding881InPerUnit) {
  PlantParameters p;
  ASSERT_FALSE(to_per_unit(maxon_f2260_881(), p));
  const double omega_n = 2740.0 * 2 * std::numbers::pi / 60.0;
  const double M_n = 15.0 * 5.87 / omega_n;
  EXPECT_NEAR(p.r_a, 0.381 * 5.87 / 15.0, 1e-12);       // (5.9)
  EXPECT_NEAR(p.T_a, 0.14e-3 / 0.381, 1e-15);           // (5.9)
  EXPECT_NEAR(p.phi, 50.1e-3 * omega_n / 15.0, 1e-12);  // (5.10)
  EXPECT_NEAR(p.T_m, 1290e-7 * omega_n / M_n, 1e-12);   // (5.15)
  EXPECT_NEAR(p.T_theta, 2 * std::numbers::pi / omega_n, 1e-12);
  EXPECT_DOUBLE_EQ(p.N_cap, 2000.0);
  // The motor's own mechanical time constant (datasheet line 16: 20 ms) is R J / K_T^2.
  EXPECT_NEAR(p.T_m * p.r_a / (p.phi * p.phi), 0.381 * 1290e-7 / (50.1e-3 * 50.1e-3), 1e-9);
  EXPECT_NEAR(0.381 * 1290e-7 / (50.1e-3 * 50.1e-3), 0.020, 0.0005);
}

TEST(DatasheetMotor, ShippedTomlMatchesTheBuiltInPreset) {
  const auto sheet = parameters::read_datasheet_file(std::string(SLIMO_SOURCE_DIR) +
                                                     "/scenarios/plants/maxon-f2260-881.toml");
  PlantParameters from_file;
  ASSERT_FALSE(to_per_unit(sheet, from_file));
  const auto built_in = *preset("maxon-f2260-881");
  for (const auto* d : parameters_of(PlantKind::Rigid)) {
    EXPECT_DOUBLE_EQ(get_parameter(from_file, *d), get_parameter(built_in, *d)) << d->name;
  }
}

TEST(DatasheetMotor, MissingValueIsNamed) {
  auto m = maxon_f2260_881();
  m.J = 0.0;
  PlantParameters p;
  const auto problem = to_per_unit(m, p);
  ASSERT_TRUE(problem);
  EXPECT_NE(problem->find("J"), std::string::npos);
}

TEST(LinearModels, TwoMassModelMatchesThesis_6_94) {
  const auto p = *preset("two-mass");
  const auto m = mechanical_subsystem(p);  // m_t, n_M, n_L, theta_L
  const double a = p.alpha_t();
  EXPECT_DOUBLE_EQ(m.A(0, 0), -a * (1 / p.T_M + 1 / p.T_L));
  EXPECT_DOUBLE_EQ(m.A(0, 1), p.k_t / p.T_theta);
  EXPECT_DOUBLE_EQ(m.A(0, 2), -p.k_t / p.T_theta);
  EXPECT_DOUBLE_EQ(m.A(1, 0), -1 / p.T_M);
  EXPECT_DOUBLE_EQ(m.A(2, 0), 1 / p.T_L);
  EXPECT_DOUBLE_EQ(m.A(3, 2), 1 / p.T_theta);
  EXPECT_DOUBLE_EQ(m.b(0), a * p.phi / p.T_M);
  EXPECT_DOUBLE_EQ(m.b(1), p.phi / p.T_M);
  EXPECT_DOUBLE_EQ(m.b_v(0), a / p.T_L);
  EXPECT_DOUBLE_EQ(m.b_v(2), -1 / p.T_L);
  // The free oscillation: eigenvalues -delta_0 omega_0 +- j omega (6.55).
  const auto f = two_mass_eigenfrequencies(p);
  Eigen::EigenSolver<Eigen::MatrixXd> es(m.A);
  bool found = false;
  for (const auto& ev : es.eigenvalues()) {
    found = found || std::abs(ev - std::complex<double>(-f.delta_0 * f.omega_0, f.omega)) < 1e-9;
  }
  EXPECT_TRUE(found);
}

TEST(LinearModels, BlockedLoadFollowsTheThesisLimit) {
  const auto p = *preset("two-mass");
  const auto m =
      mechanical_subsystem(p, {LoadCondition::Blocked, BlockedDamping::HoldRelativeDamping});
  const double a_blocked = 2 * p.delta_0 * std::sqrt(p.k_t * p.T_M / p.T_theta);
  EXPECT_NEAR(a_blocked, 16.74, 0.01);
  EXPECT_DOUBLE_EQ(m.A(0, 0), -a_blocked / p.T_M);
  EXPECT_TRUE(m.A.row(2).isZero());  // n_L = 0 (6.82)
  EXPECT_TRUE(m.A.col(2).isZero());
  const auto physical =
      mechanical_subsystem(p, {LoadCondition::Blocked, BlockedDamping::HoldPhysicalDamping});
  EXPECT_DOUBLE_EQ(physical.A(0, 0), -p.alpha_t() / p.T_M);  // (6.83a)
}

TEST(PlantKind, NamesRoundTrip) {
  testing::expect_round_trip<PlantKind>();
  EXPECT_EQ(name_of(PlantKind::TwoMass), "two-mass");
}

}  // namespace
}  // namespace slimo::plant_models
