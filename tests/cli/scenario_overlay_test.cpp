// The scenario overlay: a flag over the scenario file over the default, for one field of each
// kind (a number, a text, a flag, an appended NAME = VALUE list, a replaced list of steps, a
// friction table whose values overlay one by one).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "cli/simulation_options.hpp"

namespace slimo::cli {
namespace {

namespace fs = std::filesystem;
using Pairs = std::vector<std::pair<std::string, double>>;

const fs::path& scenario_file() {
  static const fs::path path = [] {
    const fs::path p = fs::path(SLIMO_TEST_OUTPUT_DIR) / "overlay_scenario.toml";
    std::ofstream(p) << "[plant]\nset = { T_m = 0.3 }\n"
                        "[friction]\nviscous = 0.01\ncoulomb = 0.02\n"
                        "[design]\nte = 1e-3\nmethod = \"continuous\"\ngains = { K_R = 1.0 }\n"
                        "[[setpoint]]\nt = 0\nvalue = 10\n"
                        "[[torque]]\nt = 0.1\nvalue = 0.2\n"
                        "[output]\njson = true\n";
    return p;
  }();
  return path;
}

// The fields `slimo sil ARGS` runs with.
parameters::Scenario fields(std::vector<std::string> args) {
  CLI::App app;
  SimulationOptions o;
  o.add_to(app);
  o.add_link_to(app);
  std::reverse(args.begin(), args.end());  // CLI11 reads the vector from its back
  app.parse(args);
  return o.fields();
}

TEST(ScenarioOverlay, DefaultsWhenNeitherFileNorFlagSays) {
  const parameters::Scenario s = fields({});
  EXPECT_EQ(s.design.te, 2.5e-3);
  EXPECT_EQ(s.design.method, "sampled");
  EXPECT_EQ(s.design.plant, "rigid");
  EXPECT_EQ(s.run.json, false);
  EXPECT_TRUE(s.design.plant_set.empty());
  EXPECT_TRUE(s.run.gains.empty());
  EXPECT_TRUE(s.run.setpoints.empty());  // the run's step is the design's default
  EXPECT_TRUE(s.run.torque.empty());
  EXPECT_FALSE(s.run.friction.viscous);  // the plant file's, else none
  EXPECT_FALSE(s.run.friction.coulomb);
  EXPECT_FALSE(s.run.friction.stiction);
  EXPECT_FALSE(s.design.i_max);      // the amplifier's current limit, else 1
  EXPECT_FALSE(s.design.structure);  // chosen by the plant
  EXPECT_FALSE(s.run.duration);      // chosen by the step
}

TEST(ScenarioOverlay, FileOverDefaults) {
  const parameters::Scenario s = fields({"--scenario", scenario_file().string()});
  EXPECT_EQ(s.design.te, 1e-3);
  EXPECT_EQ(s.design.method, "continuous");
  EXPECT_EQ(s.design.plant, "rigid");  // not in the file
  EXPECT_EQ(s.run.json, true);
  EXPECT_EQ(s.design.plant_set, (Pairs{{"T_m", 0.3}}));
  EXPECT_EQ(s.run.gains, (Pairs{{"K_R", 1.0}}));
  ASSERT_EQ(s.run.setpoints.size(), 1u);
  EXPECT_EQ(s.run.setpoints[0].value, 10.0);
  ASSERT_EQ(s.run.torque.size(), 1u);
  EXPECT_EQ(s.run.torque[0].t, 0.1);
  EXPECT_EQ(s.run.friction.viscous, 0.01);
  EXPECT_EQ(s.run.friction.coulomb->value, 0.02);
  EXPECT_EQ(s.run.friction.stiction->value, 0.02);  // the file's stiction defaults to its coulomb
}

TEST(ScenarioOverlay, FlagsOverFile) {
  const parameters::Scenario s =
      fields({"--scenario", scenario_file().string(), "--te", "2e-3", "--method",
              "pseudo-continuous", "--set", "T_m=0.4", "--gains", "K_R=2", "--step", "5",
              "--torque-step", "0.3:0.1", "--friction", "0.05"});
  EXPECT_EQ(s.design.te, 2e-3);
  EXPECT_EQ(s.design.method, "pseudo-continuous");
  EXPECT_EQ(s.run.json, true);  // no --json: the file's value stays
  EXPECT_EQ(s.design.plant_set, (Pairs{{"T_m", 0.3}, {"T_m", 0.4}}));  // the flag's is applied last
  EXPECT_EQ(s.run.gains, (Pairs{{"K_R", 1.0}, {"K_R", 2.0}}));
  ASSERT_EQ(s.run.setpoints.size(), 1u);  // --step replaces the file's set points
  EXPECT_EQ(s.run.setpoints[0].t, 0.0);
  EXPECT_EQ(s.run.setpoints[0].value, 5.0);
  ASSERT_EQ(s.run.torque.size(), 1u);  // --torque-step replaces the file's torque steps
  EXPECT_EQ(s.run.torque[0].t, 0.3);
  EXPECT_EQ(s.run.torque[0].value, 0.1);
  EXPECT_EQ(s.run.friction.viscous, 0.01);         // --friction gives the dry part only
  EXPECT_EQ(s.run.friction.coulomb->value, 0.05);  // and its coulomb defaults to its stiction
  EXPECT_EQ(s.run.friction.stiction->value, 0.05);
}

TEST(ScenarioOverlay, FlagsOverDefaults) {
  const parameters::Scenario s = fields({"--te", "5e-3", "--json", "--kw", "xR"});
  EXPECT_EQ(s.design.te, 5e-3);
  EXPECT_EQ(s.design.kw, "xR");
  EXPECT_EQ(s.run.json, true);
  EXPECT_EQ(s.run.mode, "hybrid-real");
}

}  // namespace
}  // namespace slimo::cli
