// The identification experiment's file (parameters/experiment_file.hpp): keys over the
// default, and every refusal of the drive said with the key, its line and the bound.
#include "parameters/experiment_file.hpp"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "identification/rigid_identification.hpp"
#include "parameters/toml_reader.hpp"
#include "tests/support/firmware_sets.hpp"

namespace slimo::parameters {
namespace {

namespace fs = std::filesystem;

ExperimentFile read(const std::string& name, const std::string& table) {
  const fs::path path = fs::path(SLIMO_TEST_OUTPUT_DIR) / name;
  std::ofstream(path) << "# an experiment\n[experiment]\n" << table;
  return read_experiment_file(path, identification::rigid_experiment());
}

TEST(ExperimentFile, KeysItLeavesOutAreTheDefaultsAndTheSetIsSealed) {
  const ExperimentFile e = read("exp_chirp.toml", "kind = \"chirp\"\nf_start = 2\nf_end = 80\n");
  EXPECT_EQ(e.set.kind, firmware::ExcitationKind::Chirp);
  EXPECT_EQ(e.set.f_end, 80.0F);
  EXPECT_EQ(e.set.amplitude, identification::rigid_experiment().amplitude);
  const firmware::ParameterSet p = testing::firmware_set(testing::bench_spec());
  EXPECT_EQ(firmware::validate(e.set, p, 0.0F), firmware::IdentificationField::None);
  EXPECT_FALSE(experiment_refusal(e, p, 0.0F));
}

TEST(ExperimentFile, EachRefusalNamesTheKeyItsLineAndTheBound) {
  const firmware::ParameterSet p = testing::firmware_set(testing::bench_spec());
  struct Case {
    std::string table, says;
  };
  const Case cases[] = {
      {"amplitude = 0\n", "exp_case.toml:3: amplitude: refused by the drive: amplitude 0 must be"},
      {"duration = 601\n", "duration: refused by the drive: duration 601 s must be in (0, 600] s"},
      {"travel = 1e6\n", "travel: refused by the drive: the window 0 +- travel 1000000 must be"},
      {"speed_limit = 1e6\n",
       "speed_limit: refused by the drive: speed_limit 1000000 must be in (0, max_speed = "},
      {"period = 0.001\n", "period: refused by the drive: period 0.001 s must be in [T_E = 0.0025"},
      {"kind = \"chirp\"\nf_start = 5\nf_end = 1000\n",
       "exp_case.toml:4: f_start: refused by the drive: a chirp needs 0 < f_start (5 Hz) < f_end "
       "(1000 Hz) <= 1/(2 T_E) = 200 Hz"},
      {"k_d = -1\n", "exp_case.toml (k_p: the default): refused by the drive: k_p 6 and k_d -1"},
  };
  for (const auto& c : cases) {
    const auto why = experiment_refusal(read("exp_case.toml", c.table), p, 0.0F);
    ASSERT_TRUE(why) << c.table;
    EXPECT_NE(why->find(c.says), std::string::npos) << *why;
  }
  const ExperimentFile none{identification::rigid_experiment(), "", {}};
  firmware::ParameterSet weak = p;
  weak.i_max = 0.1F;
  const auto why = experiment_refusal(none, weak, 0.0F);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("the default experiment's amplitude: refused"), std::string::npos) << *why;
}

TEST(ExperimentFile, AnUnknownKeyOrKindIsRefusedWithItsLine) {
  EXPECT_THROW((void)read("exp_bad_key.toml", "amplitud = 1\n"), ParameterFileError);
  try {
    (void)read("exp_bad_kind.toml", "kind = \"relay\"\n");
    FAIL();
  } catch (const ParameterFileError& e) {
    EXPECT_NE(std::string(e.what()).find("exp_bad_kind.toml:3: 'kind' in [experiment] is one of"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace slimo::parameters
