// Every validation rule of the binary parameter set has a failing example with its message.
#include "firmware/parameter_validation.hpp"

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "parameters/firmware_parameters.hpp"
#include "tests/support/firmware_sets.hpp"

namespace slimo::firmware {
namespace {

ParameterSet bench() {
  return testing::firmware_set(testing::bench_spec());
}
ParameterSet two_mass() {
  return testing::firmware_set(testing::two_mass_partial_spec());
}
ParameterSet segmented() {
  testing::FirmwareSetSpec s = testing::bench_spec();
  s.speed_limit = design::SpeedLimitMode::Segments;
  return testing::firmware_set(s);
}
ParameterSet observer() {
  testing::FirmwareSetSpec s = testing::bench_spec();
  s.speed_source = SpeedSource::Observer;
  return testing::firmware_set(s);
}

struct Rule {
  const char* name;
  ParameterSet (*base)();
  std::function<void(ParameterSet&)> breaks;
  const char* message;  // as the host tools print it
  bool reseal = true;   // false for the header and CRC rules
};

TEST(ParameterValidation, ValidSetsPass) {
  for (const auto& p : {bench(), two_mass(), segmented(), observer()}) {
    EXPECT_TRUE(validate(p).ok()) << parameters::describe(validate(p));
  }
}

TEST(ParameterValidation, EveryRuleRejectsNamingItsField) {
  const float nan = std::nanf("");
  const std::vector<Rule> rules = {
      {"magic", bench, [](ParameterSet& p) { p.magic = 0; },
       "field magic: not a slimo parameter set", false},
      {"version", bench, [](ParameterSet& p) { p.version = 2; },
       "field version: unsupported version", false},
      {"size", bench, [](ParameterSet& p) { p.size = 100; }, "field size: wrong size", false},
      {"crc", bench, [](ParameterSet& p) { p.gains.K_w += 1.0F; }, "field crc: CRC mismatch",
       false},
      {"structure", bench, [](ParameterSet& p) { p.structure = StructureId{9}; },
       "field structure: out of range"},
      {"speed source", bench, [](ParameterSet& p) { p.speed_source = SpeedSource{7}; },
       "field speed_source: out of range"},
      {"samples 0", bench, [](ParameterSet& p) { p.difference_samples = 0; },
       "field speed_difference_samples: out of range"},
      {"samples 9", bench, [](ParameterSet& p) { p.difference_samples = 9; },
       "field speed_difference_samples: out of range"},
      {"fault action", bench, [](ParameterSet& p) { p.fault_action = FaultAction{3}; },
       "field fault_action: out of range"},
      {"limit mode", bench, [](ParameterSet& p) { p.speed_limit_mode = SpeedLimitMode{5}; },
       "field speed_limit: out of range"},
      {"reserved", bench, [](ParameterSet& p) { p.reserved[1] = 1; },
       "field reserved: out of range"},
      {"T_E nan", bench, [nan](ParameterSet& p) { p.T_E = nan; }, "field te: not a finite number"},
      {"T_E 0", bench, [](ParameterSet& p) { p.T_E = 0.0F; }, "field te: out of range"},
      {"T_E 1 s", bench, [](ParameterSet& p) { p.T_E = 1.0F; }, "field te: out of range"},
      {"T_theta", bench, [](ParameterSet& p) { p.T_theta = -1.0F; }, "field T_theta: out of range"},
      {"N_cap", bench, [](ParameterSet& p) { p.N_cap = 0.5F; }, "field N_cap: out of range"},
      {"k_t two-mass", two_mass, [](ParameterSet& p) { p.k_t = 0.0F; }, "field k_t: out of range"},
      {"T_m observer", observer, [](ParameterSet& p) { p.T_m = 0.0F; }, "field T_m: out of range"},
      {"phi observer", observer, [](ParameterSet& p) { p.phi = -1.0F; }, "field phi: out of range"},
      {"observer pole", observer, [](ParameterSet& p) { p.observer_poles[2] = 10.0F; },
       "field observer_poles: out of range"},
      {"k_i", bench, [](ParameterSet& p) { p.gains.k_i = 0.0F; }, "field k_i: out of range"},
      {"K_w", bench, [nan](ParameterSet& p) { p.gains.K_w = nan; },
       "field K_w: not a finite number"},
      {"K_theta speed", bench,
       [](ParameterSet& p) {
         p.structure = StructureId::Speed;
         p.gains.K_R = 0.0F;
       },
       "field K_theta: inconsistent with the structure"},
      {"K_nL rigid", bench, [](ParameterSet& p) { p.gains.K_nL = 1.0F; },
       "field K_nL: inconsistent with the structure"},
      {"K_nM load side", two_mass, [](ParameterSet& p) { p.structure = StructureId::TwoMassLoad; },
       "field K_nM: inconsistent with the structure"},
      {"K_mt partial", two_mass, [](ParameterSet& p) { p.gains.K_mt = -6.6F; },
       "field K_mt: inconsistent with the structure"},
      {"K_R missing", bench, [](ParameterSet& p) { p.gains.K_R = 0.0F; },
       "field K_R: inconsistent with the structure"},
      {"K_R without integrator", bench,
       [](ParameterSet& p) { p.structure = StructureId::Position; },
       "field K_R: inconsistent with the structure"},
      {"i_max", bench, [](ParameterSet& p) { p.i_max = -1.0F; }, "field i_max: out of range"},
      {"k_mn", bench, [](ParameterSet& p) { p.k_mn = 0.0F; }, "field k_mn: out of range"},
      {"n_max", bench, [](ParameterSet& p) { p.n_max = 0.0F; }, "field n_max: out of range"},
      {"segment count", segmented, [](ParameterSet& p) { p.segment_count = 0; },
       "field segment_count: out of range"},
      {"segment nan", segmented, [nan](ParameterSet& p) { p.segments[2].p = nan; },
       "field speed_segments[2]: not a finite number"},
      {"segment negative", segmented, [](ParameterSet& p) { p.segments[1].c = -0.1F; },
       "field speed_segments[1]: out of range"},
      {"segment start", segmented, [](ParameterSet& p) { p.segments[0].e_start = 0.01F; },
       "field speed_segments[0]: segments not ordered from |e| = 0"},
      {"segment order", segmented,
       [](ParameterSet& p) { p.segments[3].e_start = p.segments[2].e_start; },
       "field speed_segments[3]: segments not ordered from |e| = 0"},
      {"segment gap", segmented, [](ParameterSet& p) { p.segments[4].c += 0.05F; },
       "field speed_segments[4]: segments do not join (discontinuous limit)"},
      {"travel", bench, [](ParameterSet& p) { p.travel_min = p.travel_max; },
       "field travel: out of range"},
      {"travel nan", bench, [nan](ParameterSet& p) { p.travel_max = nan; },
       "field travel: not a finite number"},
      {"max speed", bench, [](ParameterSet& p) { p.max_speed = 0.0F; },
       "field max_speed: out of range"},
      {"timeout", bench, [](ParameterSet& p) { p.command_timeout = -0.1F; },
       "field command_timeout: out of range"},
      {"stop ramp", bench, [](ParameterSet& p) { p.stop_ramp_time = 0.0F; },
       "field stop_ramp_time: out of range"},
  };
  for (const auto& rule : rules) {
    ParameterSet p = rule.base();
    rule.breaks(p);
    if (rule.reseal) {
      seal(p);
    }
    const ValidationResult r = validate(p);
    EXPECT_FALSE(r.ok()) << rule.name;
    EXPECT_EQ(parameters::describe(r), rule.message) << rule.name;
  }
}

}  // namespace
}  // namespace slimo::firmware
