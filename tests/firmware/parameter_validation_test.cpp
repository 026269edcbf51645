// Every validation rule of the binary parameter set has a failing example with its message.
#include "firmware/parameter_validation.hpp"

#include <cmath>
#include <functional>
#include <limits>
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
ParameterSet curve() {
  testing::FirmwareSetSpec s = testing::bench_spec();
  s.speed_limit = design::SpeedLimitMode::BrakingCurve;
  return testing::firmware_set(s);
}
ParameterSet observer() {
  testing::FirmwareSetSpec s = testing::bench_spec();
  s.speed_source = SpeedSource::Observer;
  return testing::firmware_set(s);
}

ParameterSet speed() {
  testing::FirmwareSetSpec s;
  s.design.structure = design::Structure::Speed;
  s.design.poles = "-160";
  return testing::firmware_set(s);
}

constexpr const char* kKmnMessage =
    "field k_mn: inconsistent with the gains (k_mn = K_nM + K_nL, 2.24, 6.81)";

struct Rule {
  const char* name;
  ParameterSet (*base)();
  std::function<void(ParameterSet&)> breaks;
  const char* message;  // as the host tools print it
  bool reseal = true;   // false for the header and CRC rules
};

TEST(ParameterValidation, ValidSetsPass) {
  for (const auto& p : {bench(), two_mass(), segmented(), curve(), observer(), speed()}) {
    EXPECT_TRUE(validate(p).ok()) << parameters::describe(validate(p));
  }
}

TEST(ParameterValidation, EveryRuleRejectsNamingItsField) {
  const float nan = std::nanf("");
  const std::vector<Rule> rules = {
      {"magic", bench, [](ParameterSet& p) { p.magic = 0; },
       "field magic: not a slimo parameter set", false},
      {"version", bench, [](ParameterSet& p) { p.version = kParameterVersion + 1; },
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
      {"N_cap fraction", bench, [](ParameterSet& p) { p.N_cap = 1440.5F; },
       "field N_cap: not a whole number"},
      {"N_cap 1e30", bench, [](ParameterSet& p) { p.N_cap = 1e30F; }, "field N_cap: out of range"},
      {"N_cap above 2^24", bench, [](ParameterSet& p) { p.N_cap = kMaxEncoderCounts * 2.0F; },
       "field N_cap: out of range"},
      {"k_t two-mass", two_mass, [](ParameterSet& p) { p.k_t = 0.0F; }, "field k_t: out of range"},
      {"T_m observer", observer, [](ParameterSet& p) { p.T_m = 0.0F; }, "field T_m: out of range"},
      {"phi observer", observer, [](ParameterSet& p) { p.phi = -1.0F; }, "field phi: out of range"},
      {"current slew negative", bench, [](ParameterSet& p) { p.current_slew = -1.0F; },
       "field current_slew: out of range"},
      {"current slew inf", bench,
       [](ParameterSet& p) { p.current_slew = std::numeric_limits<float>::infinity(); },
       "field current_slew: not a finite number"},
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
      {"k_mn 1 with K_n 39.9", bench, [](ParameterSet& p) { p.k_mn = 1.0F; }, kKmnMessage},
      {"k_mn off by 1e-3", bench, [](ParameterSet& p) { p.k_mn *= 1.001F; }, kKmnMessage},
      {"k_mn two-mass K_nM only", two_mass, [](ParameterSet& p) { p.k_mn = p.gains.K_nM; },
       kKmnMessage},
      {"k_mn speed structure", speed, [](ParameterSet& p) { p.k_mn = 2.0F * p.gains.K_nM; },
       kKmnMessage},
      {"segment beyond count", segmented, [](ParameterSet& p) { p.segment_count = 3; },
       "field segment_count: segments given beyond segment_count"},
      {"segment count 9", bench, [](ParameterSet& p) { p.segment_count = 9; },
       "field segment_count: out of range"},
      {"n_max", bench, [](ParameterSet& p) { p.n_max = 0.0F; }, "field n_max: out of range"},
      {"braking current 0", curve, [](ParameterSet& p) { p.braking_current = 0.0F; },
       "field braking_current: out of range"},
      {"braking current above i_max", curve, [](ParameterSet& p) { p.braking_current = 1.5F; },
       "field braking_current: out of range"},
      {"braking current nan", curve, [nan](ParameterSet& p) { p.braking_current = nan; },
       "field braking_current: not a finite number"},
      {"braking current without the curve", bench,
       [](ParameterSet& p) { p.braking_current = 0.5F; }, "field braking_current: out of range"},
      {"braking curve T_m", curve, [](ParameterSet& p) { p.T_m = 0.0F; },
       "field T_m: out of range"},
      {"braking curve on the two-mass axis", two_mass,
       [](ParameterSet& p) {
         p.speed_limit_mode = SpeedLimitMode::BrakingCurve;
         p.braking_current = 0.5F;
       },
       "field speed_limit: inconsistent with the structure"},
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
      // The decisions the coverage run found untaken (README, "Under the sanitizers"):
      // NaN where a value may be zero, a NaN or a non-positive N_cap, a NaN observer pole,
      // each segment field NaN or negative on its own, a non-zero slope after the count, a
      // speed structure's bad k_mn, a NaN lower travel limit.
      {"timeout nan", bench, [nan](ParameterSet& p) { p.command_timeout = nan; },
       "field command_timeout: not a finite number"},
      {"K_nL nan rigid", bench, [nan](ParameterSet& p) { p.gains.K_nL = nan; },
       "field K_nL: not a finite number"},
      {"N_cap nan", bench, [nan](ParameterSet& p) { p.N_cap = nan; },
       "field N_cap: not a finite number"},
      {"N_cap 0", bench, [](ParameterSet& p) { p.N_cap = 0.0F; }, "field N_cap: out of range"},
      {"observer pole nan", observer, [nan](ParameterSet& p) { p.observer_poles[1] = nan; },
       "field observer_poles: not a finite number"},
      {"segment c nan", segmented, [nan](ParameterSet& p) { p.segments[1].c = nan; },
       "field speed_segments[1]: not a finite number"},
      {"segment e_start nan", segmented, [nan](ParameterSet& p) { p.segments[3].e_start = nan; },
       "field speed_segments[3]: not a finite number"},
      {"segment slope negative", segmented, [](ParameterSet& p) { p.segments[2].p = -0.5F; },
       "field speed_segments[2]: out of range"},
      {"slope beyond count", segmented,
       [](ParameterSet& p) { p.segments[kMaxSegments - 1].p = 1.0F; },
       "field segment_count: segments given beyond segment_count"},
      {"k_mn speed structure negative", speed, [](ParameterSet& p) { p.k_mn = -1.0F; },
       "field k_mn: out of range"},
      {"n_max speed structure nan", speed, [nan](ParameterSet& p) { p.n_max = nan; },
       "field n_max: not a finite number"},
      {"travel_min nan", bench, [nan](ParameterSet& p) { p.travel_min = nan; },
       "field travel: not a finite number"},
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

// k_mn is the sum of the speed gains (2.24, 6.81) up to float32 rounding of a file's text.
TEST(ParameterValidation, SpeedLimiterCoefficientWithinItsTolerance) {
  for (ParameterSet p : {bench(), two_mass(), segmented()}) {
    const float sum = p.gains.K_nM + p.gains.K_nL;
    EXPECT_FLOAT_EQ(p.k_mn, sum);
    p.k_mn = sum * (1.0F + 0.5F * kGainSumTolerance);
    seal(p);
    EXPECT_TRUE(validate(p).ok()) << parameters::describe(validate(p));
    p.k_mn = sum * (1.0F + 2.0F * kGainSumTolerance);
    seal(p);
    EXPECT_EQ(validate(p).error, ParameterError::InconsistentWithGains);
  }
  ParameterSet unused = speed();  // no speed limiter runs: k_mn = 0 is allowed
  unused.k_mn = 0.0F;
  seal(unused);
  EXPECT_TRUE(validate(unused).ok());
}

TEST(ParameterValidation, EncoderCountsAreWholeNumbersUpTo2To24) {
  ParameterSet p = bench();
  for (const float n : {1.0F, 1440.0F, 1e6F, kMaxEncoderCounts}) {
    p.N_cap = n;
    seal(p);
    EXPECT_TRUE(validate(p).ok()) << n;
  }
}

TEST(ParameterValidation, DacSettingsHaveOneRange) {
  EXPECT_TRUE(validate_dac(12, 1.25F).ok());
  EXPECT_TRUE(validate_dac(kDacBitsMin, 1.25F).ok());
  EXPECT_TRUE(validate_dac(kDacBitsMax, kMaxDacFullScale).ok());
  for (const int bits : {-1, 0, 1, kDacBitsMax + 1, 32, 99}) {
    const ValidationResult r = validate_dac(bits, 1.25F);
    EXPECT_EQ(parameters::describe(r), "field dac_bits: out of range") << bits;
  }
  for (const float fs : {0.0F, -1.25F, kMaxDacFullScale * 2.0F}) {
    EXPECT_EQ(parameters::describe(validate_dac(12, fs)), "field dac_full_scale: out of range")
        << fs;
  }
  EXPECT_EQ(parameters::describe(validate_dac(12, std::nanf(""))),
            "field dac_full_scale: not a finite number");
  EXPECT_FALSE(dac_full_scale_valid(std::nanf("")));
}

// The current limiter bounds w_1 at k_i i_max (2.2): the DAC must be able to output it.
TEST(ParameterValidation, CurrentLimitMustFitTheDac) {
  ParameterSet p = bench();
  const float limit = p.gains.k_i * p.i_max;
  EXPECT_TRUE(validate_for_dac(p, limit).ok());
  EXPECT_TRUE(validate_for_dac(p, 1.25F).ok());
  const ValidationResult r = validate_for_dac(p, limit * 0.99F);
  EXPECT_EQ(parameters::describe(r),
            "field i_max: k_i i_max beyond the DAC's full scale (w_1 would clip)");
  p.i_max = 2.0F;
  EXPECT_EQ(validate_for_dac(p, 1.25F).error, ParameterError::BeyondDac);
}

}  // namespace
}  // namespace slimo::firmware
