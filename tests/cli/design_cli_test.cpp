// The command-line contract of `slimo design`, exercised through the real binary.

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "parameters/parameter_file.hpp"
#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

namespace fs = std::filesystem;

using testing::CommandRun;

CommandRun slimo(const std::string& args) {
  return testing::run_slimo(args);
}

nlohmann::json json_of(const CommandRun& r) {
  return nlohmann::json::parse(r.out);
}

TEST(DesignCli, ThesisBenchByDefault) {
  const CommandRun r = slimo("design");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("K_n       = 39.907"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("K_R       = 1.0912"), std::string::npos) << r.out;
}

// `--step` adds the step's time-optimal bound (no load torque; the two-mass axis' on T_M + T_L).
TEST(DesignCli, AStepHasItsTimeOptimalBound) {
  const auto j = json_of(slimo("design --step 25 --json"));
  EXPECT_NEAR(j["time_optimal_bound_s"].get<double>(), 0.4304, 5e-4);
  EXPECT_EQ(j["time_optimal_bound_model"], "rigid");
  EXPECT_FALSE(json_of(slimo("design --json")).contains("time_optimal_bound_s"));
  const auto two_mass = json_of(slimo("design --plant two-mass --step 0.05 --json"));
  EXPECT_EQ(two_mass["time_optimal_bound_model"], "rigid equivalent (T_M + T_L)");
  const CommandRun text = slimo("design --step 25");
  EXPECT_NE(text.out.find("Time-optimal bound of the step: 430."), std::string::npos) << text.out;
}

// The braking curve (firmware/braking_curve.hpp): its current, its points on the ideal
// characteristic (5.93) with the tangent loops' poles (5.95), and what it refuses.
TEST(DesignCli, TheBrakingCurveReportsItsPointsAndTheirLimitPoles) {
  const auto j = json_of(slimo("design --speed-limit braking-curve:0.8 --json"));
  const auto& b = j["braking_curve"];
  EXPECT_DOUBLE_EQ(b["braking_current"].get<double>(), 0.8);
  const double a_b = 0.8 / 0.278;  // phi i_b / T_m (5.85)
  EXPECT_NEAR(b["deceleration"].get<double>(), a_b, 1e-9);
  // Braking from n_max = 0.6 needs n^2 / (2 T_theta a_b) (5.93).
  EXPECT_NEAR(b["braking_error"].get<double>(), 0.36 / (2.0 * 6.316e-3 * a_b), 1e-9);
  ASSERT_GE(b["points"].size(), 5U);
  for (const auto& point : b["points"]) {
    EXPECT_NEAR(point["slope"].get<double>(),
                point["n_lim"].get<double>() / (2.0 * point["e"].get<double>()), 1e-12);  // (5.95b)
    EXPECT_TRUE(point["stable"].get<bool>()) << point;
  }
  EXPECT_EQ(j["limits"]["speed_limit"], "braking-curve");
  EXPECT_EQ(j["speed_segments"].size(), 1U);  // n_max away from braking
  for (const char* refused :
       {"design --speed-limit braking-curve:1.5", "design --speed-limit braking-curve:x",
        "design --plant two-mass --speed-limit braking-curve"}) {
    const CommandRun r = slimo(refused);
    EXPECT_EQ(r.status, 2) << refused;
    EXPECT_NE(r.err.find("braking"), std::string::npos) << refused << r.err;
  }
}

TEST(DesignCli, JsonContractRigid) {
  const CommandRun r = slimo(
      "design --plant rigid --structure position-integrator --te 0.0025 "
      "--poles=-53.333,-53.333+53.333j --kw zi --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = json_of(r);
  for (const char* key : {"k_i", "K_n", "K_theta", "K_R", "K_w"}) {
    EXPECT_TRUE(j["gains"].contains(key)) << key;
  }
  EXPECT_NEAR(j["gains"]["K_R"].get<double>(), 1.091, 0.005);
  EXPECT_EQ(j["te"].get<double>(), 0.0025);
  EXPECT_EQ(j["structure"], "position-integrator");
  ASSERT_EQ(j["closed_loop_poles"].size(), 3u);
  EXPECT_NEAR(j["closed_loop_poles"][0][0].get<double>(), -53.333, 1e-3);
  EXPECT_TRUE(j.contains("limit_poles"));
  EXPECT_TRUE(j.contains("warnings"));
  EXPECT_FALSE(j.contains("continuous_gains"));
}

TEST(DesignCli, JsonContractContinuousAndTwoMass) {
  const CommandRun c = slimo(
      "design --plant rigid --structure position-integrator --te 0.0025 "
      "--poles=-53.333,-53.333+53.333j --method continuous --kw pi --json");
  ASSERT_EQ(c.status, 0) << c.err;
  const auto cj = json_of(c);
  EXPECT_NEAR(cj["continuous_gains"]["kR_over_Ti"].get<double>(), 532.74, 0.5);
  EXPECT_NEAR(cj["continuous_gains"]["k_theta"].get<double>(), 19.98, 0.02);
  EXPECT_NEAR(cj["gains"]["K_R"].get<double>(), 1.332, 0.002);
  const CommandRun t = slimo(
      "design --plant two-mass --structure two-mass-complete --te 0.0025 "
      "--poles=-148,-148+74j,-148+148j --json");
  ASSERT_EQ(t.status, 0) << t.err;
  const auto tj = json_of(t);
  for (const char* key : {"K_mt", "K_nM", "K_nL", "K_thetaL", "K_R", "K_w"}) {
    EXPECT_TRUE(tj["gains"].contains(key)) << key;
  }
  EXPECT_EQ(tj["closed_loop_poles"].size(), 7u);
  EXPECT_TRUE(tj.contains("blocked_load_poles"));
  EXPECT_TRUE(tj["limit_poles"].contains("speed"));
}

TEST(DesignCli, SetOverridesAParameter) {
  const std::string thesis_poles =
      " --poles=-53.333333333333336,-53.333333333333336+53.333333333333336j";
  const CommandRun r = slimo("design --set T_m=0.556 --speed-limit fixed --json" + thesis_poles);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NEAR(json_of(r)["gains"]["K_n"].get<double>(), 2 * 39.907, 0.05);
  EXPECT_EQ(json_of(r)["pole_rule"]["rule"], "given");
}

// Without --poles, the thesis' poles scaled to the plant, and the result says by which rule.
TEST(DesignCli, DefaultPolesSayWhichRuleChoseThem) {
  const auto bench = json_of(slimo("design --json"));
  EXPECT_EQ(bench["pole_rule"]["rule"], "thesis");
  EXPECT_DOUBLE_EQ(bench["poles"][0][0].get<double>(), -160.0 / 3.0);
  const CommandRun heavy = slimo("design --set T_m=0.556 --speed-limit fixed --json");
  ASSERT_EQ(heavy.status, 0) << heavy.err;
  const auto j = json_of(heavy);
  EXPECT_EQ(j["pole_rule"]["rule"], "quantization");
  EXPECT_LT(j["pole_rule"]["scale"].get<double>(), 0.75);
  EXPECT_NEAR(j["poles"][0][0].get<double>(), -160.0 / 3.0 * j["pole_rule"]["scale"].get<double>(),
              1e-9);
  const CommandRun text = slimo("design --set T_m=0.556 --speed-limit fixed");
  EXPECT_NE(text.out.find("chosen: the thesis' poles x "), std::string::npos) << text.out;
}

void expect_error(const std::string& args, const std::string& message) {
  const CommandRun r = slimo(args);
  EXPECT_EQ(r.status, 2) << args;
  EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;  // one clear line
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(DesignCli, ErrorsNameTheProblem) {
  expect_error("design --set T_x=1", "unknown parameter 'T_x' for the rigid plant");
  expect_error("design --set T_m=-1", "parameter T_m = -1 is out of range");
  expect_error("design --plant three-mass", "unknown plant 'three-mass'");
  expect_error("design --structure helical", "--structure helical: unknown structure; use one of");
  expect_error("design --plant rigid --structure two-mass-partial", "needs the two-mass plant");
  expect_error("design --poles=-53,-53+53j,-20", "exactly 3 poles");
  expect_error("design --poles=-53,-53+53", "malformed pole '-53+53'");
  expect_error("design --poles=-53,-53+53jj", "malformed pole");
  expect_error("design --te 0", "--te 0: the sampling period T_E must be > 0");
  expect_error("design --te -0.001", "--te -0.001: the sampling period T_E must be > 0");
  expect_error("design --poles=53,-53+53j", "is not stable");
  expect_error("design --method fast", "--method fast: unknown method; use one of");
  expect_error("design --kw zz", "malformed --kw 'zz'");
  expect_error(
      "design --plant two-mass --structure two-mass-complete "
      "--poles=-180,-180+90j,-180+180j",
      "the design is unstable: the non-imposed pole");
}

// A design whose numbers the firmware cannot hold is refused, as a run of it would be, and
// with or without --params-out: a current limit beyond float32 was once a silent exit 0.
TEST(DesignCli, ADesignTheFirmwareCannotHoldIsRefused) {
  const fs::path out = fs::path(SLIMO_TEST_OUTPUT_DIR) / "never-written.toml";
  fs::remove(out);
  for (const std::string& args :
       {std::string("design --i-max 1e300"), std::string("design --i-max 1e300A --json"),
        "design --i-max 1e39 --params-out " + out.string()}) {
    SCOPED_TRACE(args);
    const CommandRun r = slimo(args);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("the design: the firmware rejects the parameter set: field i_max: not "
                         "a finite number (the firmware holds float32 numbers, at most 3.4e+38"),
              std::string::npos)
        << r.err;
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(slimo("design --i-max 1e30").status, 0);  // large, but a float32 holds it
}

fs::path write_plant(const std::string& name, const std::string& body) {
  fs::path path = fs::path(SLIMO_TEST_OUTPUT_DIR) / name;
  std::ofstream(path) << body;
  return path;
}

TEST(DesignCli, AnySingleInputStateSpacePlant) {
  const fs::path plant = write_plant("triple.toml",
                                     "[state_space]\nstates = [\"x1\", \"x2\", \"x3\"]\n"
                                     "A = [[0, 1, 0], [0, 0, 1], [-1, -2, -3]]\n"
                                     "b = [0, 0, 1]\nc = [1, 0, 0]\n");
  const CommandRun s =
      slimo("design --plant " + plant.string() + " --te 0.01 --poles=-2,-2+2j --json");
  ASSERT_EQ(s.status, 0) << s.err;
  const auto j = json_of(s);
  EXPECT_EQ(j["structure"], "state-feedback");
  EXPECT_TRUE(j["gains"].contains("K_x3"));
  EXPECT_FALSE(j["gains"].contains("k_i"));
  for (const auto& p : j["closed_loop_poles"]) {
    EXPECT_NEAR(p[0].get<double>(), -2.0, 1e-9);
  }
  const CommandRun c = slimo("design --plant " + plant.string() +
                             " --structure state-feedback-integrator --method continuous "
                             "--poles=-2,-2+2j --kw xR --json");
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_EQ(json_of(c)["continuous_gains"]["k_x1"].get<double>(), 1.0);  // (1.38)
}

TEST(DesignCli, UncontrollableSystemIsAnError) {
  const fs::path plant = write_plant("uncontrollable.toml",
                                     "[state_space]\nstates = [\"x1\", \"x2\"]\n"
                                     "A = [[-1, 0], [0, -2]]\nb = [1, 0]\nc = [1, 1]\n");
  expect_error("design --plant " + plant.string() + " --poles=-3,-4",
               "the sampled system is not controllable (Q_c (1.35) is singular; uncontrollable "
               "modes at s = -2)");
  expect_error("design --plant " + plant.string() + " --poles=-3 --method continuous",
               "the system is not controllable (Q_c (1.35) is singular; uncontrollable modes: -2)");
}

TEST(DesignCli, BadPlantFileNamesTheLine) {
  const fs::path plant = write_plant("bad_a.toml",
                                     "[state_space]\nstates = [\"x1\", \"x2\"]\n"
                                     "A = [[0, 1], [0]]\nb = [1, 0]\nc = [1, 1]\n");
  expect_error("design --plant " + plant.string() + " --poles=-3,-4",
               "bad_a.toml:3: row 2 of 'A' must have 2 numbers");
  const fs::path unknown = write_plant("bad_key.toml", "[datasheet]\nR = 1.0\nRR = 2.0\n");
  expect_error("design --plant " + unknown.string(),
               "bad_key.toml:3: unknown key 'RR' in [datasheet]");
}

// A warning is the result's, said once: in its JSON or its text, not on stderr as well.
TEST(DesignCli, WarningsAreInTheResultOnce) {
  const CommandRun r = slimo("design --te 0.0075 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto j = json_of(r);
  ASSERT_FALSE(j["warnings"].empty());
  EXPECT_NE(j["warnings"][0].get<std::string>().find("T_E = 0.0075 s is beyond T_ns/4 ="),
            std::string::npos);
  EXPECT_NE(j["warnings"][0].get<std::string>().find("(3.22)"), std::string::npos);
  const CommandRun q = slimo("design --poles=-200,-200+200j");  // K_n above 0.1/n_1q
  ASSERT_EQ(q.status, 0) << q.err;
  EXPECT_EQ(q.err, "");
  const std::string warning = "warning: gain K_n = 113.8 exceeds its quantization maximum";
  const auto at = q.out.find(warning);
  ASSERT_NE(at, std::string::npos) << q.out;
  EXPECT_EQ(q.out.find(warning, at + 1), std::string::npos) << q.out;
}

// A design's warnings (issue 16, 2), one a line.
std::string warnings_of(const std::string& args) {
  const CommandRun r = slimo("design --json " + args);
  EXPECT_EQ(r.status, 0) << args << ": " << r.err;
  const auto j = json_of(r);
  std::string all;
  for (const auto& w : j["warnings"]) {
    all += w.get<std::string>() + "\n";
  }
  return all;
}

// The complete two-mass structure is unstable with the load blocked by stiction (thesis
// 6.10.6: p_6 = +256); the partial and load-side structures are not.
TEST(DesignCli, AnUnstableBlockedLoadPoleIsAWarning) {
  const std::string complete = warnings_of("--plant two-mass --structure two-mass-complete");
  EXPECT_NE(complete.find("with the load blocked by stiction the loop has the unstable pole "
                          "256.35"),
            std::string::npos)
      << complete;
  for (const char* stable : {"two-mass-partial", "two-mass-load"}) {
    const std::string w = warnings_of(std::string("--plant two-mass --structure ") + stable);
    EXPECT_EQ(w.find("unstable pole"), std::string::npos) << stable << ": " << w;
  }
}

// The Maxon motor's small armature time constant makes the bridge switch at 45.6 kHz (1.77):
// a warning that names the hysteresis threshold that brings it within the bridge's 20 kHz,
// and that threshold does.
TEST(DesignCli, ASwitchingFrequencyBeyondTheBridgeIsAWarningWithItsRemedy) {
  const std::string w = warnings_of("--plant maxon-f2260-881");
  const std::string marker = "raise the hysteresis threshold to delta_sh >= ";
  const auto at = w.find(marker);
  ASSERT_NE(at, std::string::npos) << w;
  EXPECT_NE(w.find("f_c,max = 45.63 kHz (1.77), beyond 20 kHz"), std::string::npos) << w;
  const std::string threshold =
      w.substr(at + marker.size(), w.find(' ', at + marker.size()) - at - marker.size());
  EXPECT_EQ(threshold, "0.229");
  const CommandRun fixed =
      slimo("design --json --plant maxon-f2260-881 --set delta_sh=" + threshold);
  ASSERT_EQ(fixed.status, 0) << fixed.err;
  const auto j = json_of(fixed);
  EXPECT_LE(j["switching"]["f_c_max_hz"].get<double>(), 20e3);
  EXPECT_EQ(j["warnings"].dump().find("f_c,max"), std::string::npos) << j["warnings"];
  EXPECT_EQ(warnings_of("").find("f_c,max"), std::string::npos);  // the bench: 3 kHz
}

TEST(DesignCli, ParamsOutReadsBack) {
  const fs::path file = fs::path(SLIMO_TEST_OUTPUT_DIR) / "cli_params.toml";
  const CommandRun r = slimo("design --json --params-out " + file.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto set = parameters::read_parameter_file(file);
  const auto j = json_of(r);
  for (const auto& [name, value] : set.gains.named()) {
    EXPECT_EQ(value, j["gains"][name].get<double>()) << name;
  }
  EXPECT_EQ(set.speed_segments.size(), 6u);
}

TEST(DesignCli, DatasheetPlantFile) {
  const CommandRun r = slimo("design --plant " + std::string(SLIMO_SOURCE_DIR) +
                             "/scenarios/plants/maxon-f2260-881.toml --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(json_of(r)["plant"]["preset"], "maxon-f2260-881");
}

}  // namespace
}  // namespace slimo
