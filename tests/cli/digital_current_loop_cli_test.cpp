// The command-line contract of the digital current loop: `--current-loop digital:FS` and the
// ADC's flags (or [run] current_loop, adc_bits, adc_full_scale, adc_delay), its figures in the
// result, and the errors of a loop that cannot run.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

namespace fs = std::filesystem;
using testing::run_slimo;

const std::string kBench =
    std::string("--scenario ") + SLIMO_SOURCE_DIR + "/scenarios/fig-5-34-bench-six-segments.toml ";

nlohmann::json sil(const std::string& args) {
  const auto r = run_slimo("sil --json " + kBench + args);
  EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
  return r.status == 0 ? r.json() : nlohmann::json::object();
}

void expect_error(const std::string& args, const std::string& message) {
  const auto r = run_slimo(args);
  EXPECT_EQ(r.status, 2) << args;
  EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
}

TEST(DigitalCurrentLoopCli, RunsTheSampledLoopAndSaysWhichLoopRan) {
  const auto analog = sil("");
  const auto digital = sil("--current-loop digital:20000");
  EXPECT_EQ(analog["current_loop"], "analog");
  EXPECT_EQ(digital["current_loop"], "digital:20000");
  EXPECT_EQ(digital["outcome"], "settled");
  EXPECT_NEAR(analog["current_ripple"].get<double>(), 0.2, 1e-6);  // 2 Delta_sh / k_i (5.6)
  EXPECT_GT(digital["current_ripple"].get<double>(), 0.25);
  EXPECT_LE(digital["max_switching_hz"].get<double>(), 10000.0);
  EXPECT_GT(digital["peak_current"].get<double>(), analog["peak_current"].get<double>());
  // The outer loop is the same firmware: the move's times stay within a few per cent.
  EXPECT_NEAR(digital["rise_time_s"].get<double>(), analog["rise_time_s"].get<double>(),
              0.02 * analog["rise_time_s"].get<double>());
  EXPECT_TRUE(sil("--mode hybrid-ideal")["current_ripple"].is_null());  // no switching
}

// digital-pwm:FS, the law selecting a fixed-frequency PWM's duty: the bridge at the carrier's
// frequency, FS / 2, whatever the law decides; the same checks of the ADC as digital:FS.
TEST(DigitalCurrentLoopCli, TheFixedFrequencyVariantSwitchesAtTheCarriersRate) {
  const auto pwm = sil("--current-loop digital-pwm:40000");
  EXPECT_EQ(pwm["current_loop"], "digital-pwm:40000");
  EXPECT_EQ(pwm["outcome"], "settled");
  EXPECT_NEAR(pwm["max_switching_hz"].get<double>(), 20000.0, 200.0);
  expect_error("sil --current-loop digital-pwm:", "the sampling rate is not a number");
  expect_error("sil --current-loop digital-pwm:20000 --adc-delay 5e-5", "must be in [0, 1/FS");
  expect_error("sil --current-loop pwm:20000", "digital-pwm:FS");
}

TEST(DigitalCurrentLoopCli, TheScenarioKeysAreTheFlags) {
  const fs::path file = fs::path(SLIMO_TEST_OUTPUT_DIR) / "digital_loop.toml";
  std::ofstream(file) << "[run]\ncurrent_loop = \"digital:12000\"\nadc_bits = 10\n"
                         "adc_full_scale = 2.5\nadc_delay = 5e-6\nduration = 0.6\n"
                         "[[setpoint]]\nt = 0\nvalue = 10\n";
  const auto from_file = run_slimo("sil --json --scenario " + file.string());
  const auto from_flags = run_slimo(
      "sil --json --step 10 --duration 0.6 --current-loop digital:12000 --adc-bits 10 "
      "--adc-full-scale 2.5 --adc-delay 5e-6");
  ASSERT_EQ(from_file.status, 0) << from_file.err;
  ASSERT_EQ(from_flags.status, 0) << from_flags.err;
  for (const char* key : {"current_ripple", "peak_current", "rise_time_s", "max_switching_hz"}) {
    EXPECT_EQ(from_file.json()[key], from_flags.json()[key]) << key;
  }
  // A flag over the file's key: another ADC, another band (sil/digital_current_loop_test.cpp
  // checks which way a coarser one moves it).
  const auto coarse = run_slimo("sil --json --scenario " + file.string() + " --adc-bits 5");
  ASSERT_EQ(coarse.status, 0) << coarse.err;
  EXPECT_NE(coarse.json()["current_ripple"], from_file.json()["current_ripple"]);
}

TEST(DigitalCurrentLoopCli, TheRippleInSiIsInAmperes) {
  const auto j = sil("--current-loop digital:20000 --units si");
  EXPECT_TRUE(j.contains("current_ripple_A"));
  EXPECT_GT(j["current_ripple_A"].get<double>(), 0.0);
}

TEST(DigitalCurrentLoopCli, ALoopThatCannotRunIsRefusedWithItsReason) {
  expect_error("sil --current-loop digital", "unknown current loop \"digital\"");
  expect_error("sil --current-loop digital:fast", "the sampling rate is not a number");
  expect_error("sil --current-loop digital:50", "the sampling rate is out of range");
  expect_error("sil --current-loop digital:nan", "the sampling rate is out of range");
  expect_error("sil --current-loop pwm:20000", "use \"analog\"");
  expect_error("sil --mode hybrid-pwm --current-loop digital:20000",
               "--mode hybrid-pwm has an analog loop of its own");
  expect_error("sil --mode continuous-real --current-loop digital:20000",
               "the digital loop samples the hybrid controller's law");
  expect_error("sil --current-loop digital:20000 --adc-delay 5e-5",
               "--adc-delay 5e-05: the ADC's delay");
  expect_error("sil --current-loop digital:20000 --adc-bits 30", "the ADC has 4 to 24 bits");
  expect_error("sil --current-loop digital:500000 --adc-delay 0 --duration 3600",
               "is 1.8e+09 samples of the current, more than 1e+09 in one run");
  expect_error("sil --current-loop digital:20000 --adc-full-scale 1.05",
               "the ADC reads at most 1.04949, below i_max + Delta_sh / k_i = 1.1");
  expect_error("sil --current-loop digital:20000 --adc-full-scale -1",
               "the ADC's full scale is the current at its largest code");
  const fs::path file = fs::path(SLIMO_TEST_OUTPUT_DIR) / "bad_current_loop.toml";
  std::ofstream(file) << "[run]\nmode = \"hybrid-real\"\ncurrent_loop = \"digital:1e9\"\n"
                         "[[setpoint]]\nt = 0\nvalue = 1\n";
  expect_error("sil --scenario " + file.string(),
               "bad_current_loop.toml:3: 'current_loop' in [run]: \"digital:1e9\": the sampling "
               "rate is out of range");
  const fs::path delay = fs::path(SLIMO_TEST_OUTPUT_DIR) / "bad_adc_delay.toml";
  std::ofstream(delay) << "[run]\ncurrent_loop = \"digital:20000\"\nadc_delay = 1e-4\n"
                          "[[setpoint]]\nt = 0\nvalue = 1\n";
  expect_error("sil --scenario " + delay.string(), "bad_adc_delay.toml:3: adc_delay = 0.0001");
}

TEST(DigitalCurrentLoopCli, ACampaignVariesTheRateOfADigitalLoopOnly) {
  const fs::path out = fs::path(SLIMO_TEST_OUTPUT_DIR) / "digital_rates.csv";
  const auto analog =
      run_slimo("campaign --step 5 --vary current_rate=10000:20000:10000 --out " + out.string());
  ASSERT_EQ(analog.status, 0) << analog.err;
  std::ifstream table(out);
  const std::string text((std::istreambuf_iterator<char>(table)), {});
  EXPECT_NE(text.find("invalid"), std::string::npos);
  EXPECT_NE(text.find("the campaign runs an analog loop; give --current-loop digital:FS"),
            std::string::npos);
  const auto digital = run_slimo(
      "campaign --step 5 --current-loop digital:10000 --vary "
      "current_rate=10000:20000:10000 --vary adc_bits=3:4:1 --out " +
      out.string());
  ASSERT_EQ(digital.status, 0) << digital.err;
  std::ifstream again(out);
  const std::string rows((std::istreambuf_iterator<char>(again)), {});
  EXPECT_NE(rows.find("adc_bits = 3: the ADC has 4 to 24 bits"), std::string::npos) << rows;
  EXPECT_NE(rows.find(",settled,"), std::string::npos) << rows;
}

}  // namespace
}  // namespace slimo
