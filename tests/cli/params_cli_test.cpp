// Parameter sets validated as a whole, and `--params FILE` with the flags that would change the
// plant or the design (issue 14, findings 8 and 9): every case through the real binary.
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

namespace fs = std::filesystem;
using testing::run_slimo;
using testing::slurp;

fs::path output(const std::string& name) {
  return fs::path(SLIMO_TEST_OUTPUT_DIR) / name;
}

fs::path write(const std::string& name, const std::string& body) {
  const fs::path path = output(name);
  std::ofstream(path) << body;
  return path;
}

// A parameter set written by `slimo design FLAGS --params-out`.
fs::path designed(const std::string& name, const std::string& flags = "") {
  const fs::path path = output(name);
  const auto r = run_slimo("design " + flags + " --params-out " + path.string());
  EXPECT_EQ(r.status, 0) << r.err;
  return path;
}

// `text` with the first `from` replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

void expect_refused(const testing::CommandRun& r, const std::string& says,
                    const std::string& what) {
  EXPECT_EQ(r.status, 2) << what << ": " << r.err;
  EXPECT_NE(r.err.find(says), std::string::npos) << what << ": " << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << what << ": one line: " << r.err;
  EXPECT_TRUE(r.out.empty()) << what;
}

// Finding 9: a design flag with --params was ignored (same result, exit 0).
TEST(ParamsCli, DesignFlagsWithParamsAreRefusedByName) {
  const fs::path set = designed("params_flags.toml");
  for (const std::string flag :
       {"--te 0.002", "--i-max 2", "--plant two-mass", "--structure position", "--poles=-60",
        "--kw 9", "--method continuous", "--speed-model difference", "--design-model rigid",
        "--n-max 0.5", "--mr-max 0.5", "--speed-limit fixed"}) {
    const auto r = run_slimo("sil --params " + set.string() + " --duration 0.05 " + flag);
    const std::string name = flag.substr(0, flag.find_first_of(" ="));
    expect_refused(r, name + " would change the design, but --params runs its parameter set", flag);
  }
}

TEST(ParamsCli, ScenarioDesignKeysWithParamsAreRefusedByFileAndKey) {
  const fs::path set = designed("params_scenario_set.toml");
  const std::string steps = "[[setpoint]]\nt = 0.0\nvalue = 5.0\n[run]\nduration = 0.05\n";
  const struct {
    const char* table;
    const char* key;
  } cases[] = {{"plant", "preset = \"rigid\""},
               {"design", "poles = \"-60\""},
               {"design", "te = 0.002"},
               {"limits", "i_max = 2.0"},
               {"limits", "speed_limit = \"fixed\""}};
  for (const auto& c : cases) {
    const fs::path scenario =
        write("params_scenario.toml", fmt::format("[{}]\n{}\n{}", c.table, c.key, steps));
    const auto r = run_slimo("sil --params " + set.string() + " --scenario " + scenario.string());
    const std::string key(c.key);
    expect_refused(r,
                   fmt::format("{}: [{}] {} would change the design", scenario.string(), c.table,
                               key.substr(0, key.find(' '))),
                   key);
  }
}

// --set with --params is a mismatch study: the plant changes, the controller runs the file's
// set unchanged (not a design for the changed plant).
TEST(ParamsCli, SetWithParamsChangesTheSimulatedPlantOnly) {
  const fs::path set = designed("params_mismatch.toml");
  const std::string run = " --json --step 5 --duration 0.4";
  const auto nominal = run_slimo("sil --params " + set.string() + run);
  const auto mismatch = run_slimo("sil --params " + set.string() + run + " --set T_m=0.556");
  const auto redesigned = run_slimo("sil" + run + " --set T_m=0.556");
  ASSERT_EQ(nominal.status, 0) << nominal.err;
  ASSERT_EQ(mismatch.status, 0) << mismatch.err;
  ASSERT_EQ(redesigned.status, 0) << redesigned.err;
  const auto peak = [](const testing::CommandRun& r) {
    return r.json()["peak_speed"].get<double>();
  };
  EXPECT_NE(peak(mismatch), peak(nominal));     // the plant changed
  EXPECT_NE(peak(mismatch), peak(redesigned));  // the controller did not
  // A scenario's [plant] set acts the same way.
  const fs::path scenario =
      write("params_mismatch_scenario.toml",
            "[plant]\nset = { T_m = 0.556 }\n[[setpoint]]\nt = 0.0\nvalue = 5.0\n");
  const auto from_file =
      run_slimo("sil --params " + set.string() + run + " --scenario " + scenario.string());
  ASSERT_EQ(from_file.status, 0) << from_file.err;
  EXPECT_EQ(peak(from_file), peak(mismatch));
  // An out-of-range override is refused, not dropped.
  expect_refused(run_slimo("sil --params " + set.string() + run + " --set T_m=-1"),
                 "parameter T_m = -1 is out of range", "--set T_m=-1");
}

// k_mn is the speed gains' sum: a --gains override of K_n carries k_mn with it, with or
// without --params, instead of failing the firmware's consistency rule.
TEST(ParamsCli, GainsOverrideCarriesTheSpeedLimiterCoefficient) {
  const fs::path set = designed("params_gains.toml");
  for (const std::string& params : {std::string(), " --params " + set.string()}) {
    const auto r = run_slimo("sil --json --step 5 --duration 0.1" + params +
                             " --gains K_n=44.48,K_theta=19.98,K_R=1.332,K_w=9.99");
    EXPECT_NE(r.status, 2) << params << r.err;
    EXPECT_EQ(r.err.find("k_mn"), std::string::npos) << params << r.err;
  }
}

TEST(ParamsCli, ParamsInAContinuousModeIsRefused) {
  const fs::path set = designed("params_continuous.toml");
  expect_refused(
      run_slimo("sil --params " + set.string() + " --mode continuous-real --duration 0.05"),
      "--params runs the firmware's parameter set, but the continuous modes", "continuous");
}

// Finding 8: sets the firmware cannot run as the file shows them.
TEST(ParamsCli, InconsistentSetsAreRefused) {
  const fs::path good = designed("params_whole.toml");
  const std::string text = slurp(good);
  {  // k_mn = 1 with K_n = 39.9
    const fs::path bad =
        write("params_kmn.toml", replaced(text, "k_mn = ", "k_mn = 1.0\n# was k_mn = "));
    expect_refused(run_slimo("sil --params " + bad.string() + " --duration 0.05"),
                   bad.string() +
                       ": the firmware rejects the parameter set: field k_mn: "
                       "inconsistent with the gains",
                   "k_mn");
  }
  {  // segment_count = 3 with six segments listed
    const fs::path bad =
        write("params_count.toml", replaced(text, "segment_count = 6", "segment_count = 3"));
    expect_refused(run_slimo("sil --params " + bad.string() + " --duration 0.05"),
                   "segment_count = 3 but 6 [[limits.speed_segments]] are listed", "count");
    expect_refused(run_slimo("params " + bad.string()),
                   "segment_count = 3 but 6 [[limits.speed_segments]] are listed", "params count");
  }
  for (const std::string n_cap : {"1440.5", "1e30"}) {
    const fs::path bad =
        write("params_ncap.toml", replaced(text, "N_cap = 1440.0", "N_cap = " + n_cap));
    expect_refused(run_slimo("sil --params " + bad.string() + " --duration 0.05"),
                   "must be a whole number from 1 to 16777216", n_cap);
    expect_refused(run_slimo("sil --duration 0.05 --set N_cap=" + n_cap),
                   "parameter N_cap = ", "--set N_cap=" + n_cap);
  }
}

TEST(ParamsCli, DacSettingsHaveOneRangeEverywhere) {
  const fs::path set = designed("params_dac.toml");
  for (const std::string flags : {"--dac-bits 1", "--dac-bits 99", "--dac-bits 25"}) {
    expect_refused(
        run_slimo("controller --bus udp:239.0.0.1 --params " + set.string() + " " + flags),
        flags + " is out of range: the DAC has 2 to 24 bits", flags);
  }
  for (const std::string fs : {"0", "-1.25", "nan", "1e9"}) {
    expect_refused(run_slimo("controller --bus udp:239.0.0.1 --params " + set.string() +
                             " --dac-full-scale " + fs),
                   "", "--dac-full-scale " + fs);
  }
  const fs::path log = output("params_dac.log");
  ASSERT_EQ(run_slimo("sil --duration 0.05 --candump " + log.string()).status, 0);
  expect_refused(run_slimo("replay " + log.string() + " --check --dac-bits 1"),
                 "--dac-bits 1 is out of range: the DAC has 2 to 24 bits", "replay --dac-bits");
  expect_refused(run_slimo("replay " + log.string() + " --check --dac-full-scale -1.25"),
                 "--dac-full-scale -1.25 is out of range", "replay --dac-full-scale");
  const std::string steps = "[[setpoint]]\nt = 0.0\nvalue = 5.0\n";
  for (const std::string value : {"0.0", "-1.25", "nan", "1e9"}) {
    const fs::path scenario =
        write("params_dac_scenario.toml", "[run]\ndac_full_scale = " + value + "\n" + steps);
    expect_refused(run_slimo("sil --duration 0.05 --scenario " + scenario.string()),
                   scenario.string() + ":2: 'dac_full_scale' in [run] must be ", value);
  }
  for (const std::string bits : {"1", "25"}) {
    const fs::path scenario =
        write("params_dac_bits.toml", "[run]\ndac_bits = " + bits + "\n" + steps);
    expect_refused(run_slimo("sil --duration 0.05 --scenario " + scenario.string()),
                   "'dac_bits' in [run] must be 2 to 24", bits);
  }
}

// design --i-max 2 then sil --params clipped w_1 at the DAC's 1.25 silently.
TEST(ParamsCli, ACurrentLimitBeyondTheDacIsRefusedSayingWhatToChange) {
  const fs::path path = output("params_imax2.toml");
  const auto d = run_slimo("design --i-max 2 --params-out " + path.string());
  ASSERT_EQ(d.status, 0) << d.err;
  EXPECT_NE(d.out.find("warning: the current limit k_i i_max = 2 exceeds the default DAC full "
                       "scale 1.25"),
            std::string::npos)
      << d.out;
  const auto r = run_slimo("sil --params " + path.string() + " --duration 0.05");
  expect_refused(r,
                 path.string() +
                     ": the current limit k_i i_max = 2 exceeds the DAC's full "
                     "scale 1.25",
                 "sil");
  EXPECT_NE(r.err.find("lower i_max to at most 1.25"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("raise the DAC full scale to at least 2"), std::string::npos) << r.err;
  expect_refused(run_slimo("controller --bus udp:239.0.0.1 --params " + path.string()),
                 "exceeds the DAC's full scale 1.25", "controller");
  // A DAC that outputs the limit runs it.
  const fs::path scenario = write("params_imax2_dac.toml",
                                  "[run]\ndac_full_scale = 2.5\n[[setpoint]]\nt = 0.0\nvalue = "
                                  "5.0\n");
  const auto ok = run_slimo("sil --params " + path.string() + " --duration 0.05 --scenario " +
                            scenario.string());
  EXPECT_NE(ok.status, 2) << ok.err;
  // The default design stays within the default DAC: no warning.
  const auto plain = run_slimo("design --params-out " + output("params_plain.toml").string());
  EXPECT_EQ(plain.out.find("warning: the current limit"), std::string::npos) << plain.out;
}

}  // namespace
}  // namespace slimo
