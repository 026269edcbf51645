// The structure table: the ids the parameter set stores, the gains each structure feeds back
// and the names the firmware enums print.
#include "firmware/structures.hpp"

#include <cstddef>
#include <utility>

#include <gtest/gtest.h>

#include "firmware/parameter_set.hpp"
#include "firmware/parameter_validation.hpp"
#include "firmware/supervisor.hpp"
#include "tests/support/enum_names_check.hpp"

namespace slimo::firmware {
namespace {

// The stored byte of each structure: committed parameter files depend on these values.
TEST(StructureTable, IdsAreTheStoredStructureCodes) {
  const std::pair<std::string_view, int> stored[] = {{"speed", 0},
                                                     {"position", 1},
                                                     {"position-integrator", 2},
                                                     {"two-mass-complete", 3},
                                                     {"two-mass-partial", 4},
                                                     {"two-mass-load", 5},
                                                     {"state-feedback", 6},
                                                     {"state-feedback-integrator", 7}};
  ASSERT_EQ(kStructures.size(), std::size(stored));
  for (std::size_t i = 0; i < kStructures.size(); ++i) {
    EXPECT_EQ(kStructures[i].name, stored[i].first);
    EXPECT_EQ(static_cast<int>(kStructures[i].id), stored[i].second) << stored[i].first;
    EXPECT_EQ(parse_name<StructureId>(stored[i].first), kStructures[i].id);
  }
}

TEST(StructureTable, TheFirmwareRunsTheMotorStructuresOnly) {
  for (const auto& e : kStructures) {
    EXPECT_EQ(runs_on_firmware(e.id), e.plant != StructurePlant::StateSpace) << e.name;
    // k_i is the analog current loop of the motor plants (1.38).
    EXPECT_EQ(find_gain(e.id, Gain::k_i) != nullptr, e.firmware_runs) << e.name;
  }
  EXPECT_FALSE(runs_on_firmware(static_cast<StructureId>(200)));
}

TEST(StructureTable, GainsAreShownUnderTheStructuresNames) {
  EXPECT_EQ(find_gain(StructureId::Position, Gain::K_nM)->name, "K_n");
  EXPECT_EQ(find_gain(StructureId::TwoMassPartial, Gain::K_nM)->name, "K_nM");
  EXPECT_EQ(find_gain(StructureId::TwoMassLoad, Gain::K_theta)->name, "K_thetaL");
  EXPECT_EQ(find_gain(StructureId::PositionIntegrator, Gain::K_theta)->name, "K_theta");
  EXPECT_EQ(find_gain(StructureId::TwoMassLoad, Gain::K_nM), nullptr);
  EXPECT_EQ(find_gain(StructureId::Speed, Gain::K_theta), nullptr);
  EXPECT_EQ(find_gain(StructureId::Position, Gain::K_R), nullptr);
  for (const auto& e : kStructures) {
    EXPECT_EQ(has_integrator(e.id), e.integrator);
    EXPECT_EQ(find_gain(e.id, Gain::K_R) != nullptr, e.integrator) << e.name;
    EXPECT_NE(find_gain(e.id, Gain::K_w), nullptr) << e.name;
    for (const GainLabel& label : e.gains) {
      EXPECT_EQ(find_gain(e.id, label.gain), &label) << e.name << ": gain used twice";
    }
  }
}

TEST(GainRecord, EachGainIsItsField) {
  GainRecord<float> r{};
  for (std::size_t i = 0; i < kGainCount; ++i) {
    r[static_cast<Gain>(i)] = static_cast<float>(i + 1);
  }
  EXPECT_EQ(r.k_i, 1.0F);
  EXPECT_EQ(r.K_theta, 2.0F);
  EXPECT_EQ(r.K_nM, 3.0F);
  EXPECT_EQ(r.K_nL, 4.0F);
  EXPECT_EQ(r.K_mt, 5.0F);
  EXPECT_EQ(r.K_R, 6.0F);
  EXPECT_EQ(r.K_w, 7.0F);
}

TEST(EnumNames, FirmwareTablesRoundTrip) {
  testing::expect_round_trip<DriveState>();
  testing::expect_round_trip<FaultCode>();
  testing::expect_round_trip<ParameterField>();
  testing::expect_round_trip<ParameterError>();
  testing::expect_round_trip<SpeedSource>();
  testing::expect_round_trip<FaultAction>();
  testing::expect_round_trip<SpeedLimitMode>();
  testing::expect_round_trip<StructureId>();
  testing::expect_round_trip<Gain>();
}

}  // namespace
}  // namespace slimo::firmware
