// The verdict of `slimo sil` (issue 14, findings 1-3 and the memory of 6): a latched fault is
// "faulted" with exit 3, unreached metrics are null, in-position does not move with the run's
// length, and memory does not grow with the duration.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

namespace fs = std::filesystem;
using testing::run_slimo;

const fs::path kOut = SLIMO_TEST_OUTPUT_DIR;

// The designed set of `design_flags` with its command watchdog set to `timeout`.
fs::path watchdog_params(const std::string& name, const std::string& design_flags, double timeout) {
  const fs::path designed = kOut / (name + "_designed.toml");
  const auto d = run_slimo("design " + design_flags + " --params-out " + designed.string());
  EXPECT_EQ(d.status, 0) << d.err;
  const std::string text = testing::slurp(designed);
  const fs::path path = kOut / (name + ".toml");
  std::ofstream(path) << std::regex_replace(text, std::regex("command_timeout = [^\\n]*"),
                                            "command_timeout = " + std::to_string(timeout));
  return path;
}

// The last row's theta of a trace CSV (column 4).
double last_theta(const fs::path& trace) {
  std::ifstream f(trace);
  std::string line, last;
  while (std::getline(f, line)) {
    last = line;
  }
  std::stringstream row(last);
  std::string cell;
  for (int k = 0; k < 4; ++k) {
    std::getline(row, cell, ',');
  }
  return std::stod(cell);
}

TEST(VerdictCli, ALatchedWatchdogFaultIsFaultedWithItsTimeAndMetricsAgainstTheSetPoint) {
  for (const auto& [name, flags, step] :
       {std::tuple{"wd_bench", "", 25.0},
        std::tuple{"wd_fast", "--poles=-80,-80+80j,-80-80j", 10.0}}) {
    const fs::path params = watchdog_params(name, flags, 0.05);
    const fs::path trace = kOut / (std::string(name) + "_trace.csv");
    const auto r = run_slimo("sil --params " + params.string() + " --step " + std::to_string(step) +
                             " --json --trace " + trace.string());
    EXPECT_EQ(r.status, 3) << r.err;
    const auto j = r.json();
    EXPECT_EQ(j["outcome"], "faulted");
    EXPECT_EQ(j["final_state"], "FAULT");
    ASSERT_EQ(j["faults"].size(), 1U) << j;
    EXPECT_EQ(j["faults"][0]["code"], 5);
    EXPECT_EQ(j["faults"][0]["name"], "command timeout");
    const double t = j["faults"][0]["t_s"].get<double>();
    EXPECT_GT(t, 0.05);
    EXPECT_LT(t, j["sim_seconds"].get<double>());
    // The error to the commanded set point, not to the reference frozen at the fault.
    EXPECT_NEAR(j["final_error"].get<double>(), step - last_theta(trace), 1e-6);
    EXPECT_GT(j["final_error"].get<double>(), 0.1 * step);
    for (const char* key : {"rise_time_s", "settling_time_s", "in_position_time_s"}) {
      EXPECT_TRUE(j[key].is_null()) << key << " " << j;
    }
    const auto text =
        run_slimo("sil --params " + params.string() + " --step " + std::to_string(step));
    EXPECT_EQ(text.status, 3);
    EXPECT_NE(text.out.find("faulted: command timeout (fault 5) at"), std::string::npos)
        << text.out;
    EXPECT_NE(text.out.find("in position        not reached"), std::string::npos) << text.out;
  }
}

TEST(VerdictCli, AShortRunReachesNothingItDidNotReach) {
  const auto r = run_slimo("sil --duration 0.05 --json");
  ASSERT_EQ(r.status, 0) << r.err;  // short on purpose: not a failure
  const auto j = r.json();
  EXPECT_EQ(j["outcome"], "not_settled");
  EXPECT_EQ(j["final_state"], "RUNNING");
  EXPECT_TRUE(j["faults"].empty());
  for (const char* key : {"rise_time_s", "overshoot_pct", "settling_time_s", "in_position_time_s",
                          "torque_step_peak_deviation"}) {
    EXPECT_TRUE(j[key].is_null()) << key << " " << j;
  }
  EXPECT_GT(j["final_error"].get<double>(), 20.0);  // it had not gone far from 0 towards 25
  EXPECT_FALSE(j["t_hg_s"].is_null());              // it did reach the switching surface
  EXPECT_GT(j["peak_speed"].get<double>(), 0.0);
  const auto text = run_slimo("sil --duration 0.05");
  EXPECT_NE(text.out.find("rise time          not reached"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("outcome            not_settled"), std::string::npos) << text.out;
}

// A check that needs the axis in position asks for it: not_settled is then exit 4, said on
// stderr as the other verdicts are; a run that settled still exits 0.
TEST(VerdictCli, ARequiredSettlingThatDidNotHappenIsExitFour) {
  const auto r = run_slimo("sil --duration 0.05 --require-settled --json");
  ASSERT_EQ(r.status, 4) << r.err;
  EXPECT_EQ(r.json()["outcome"], "not_settled");
  const auto failure = nlohmann::json::parse(r.err);
  EXPECT_EQ(failure["exit_status"], 4);
  EXPECT_EQ(failure["class"], "not_settled");
  const auto text = run_slimo("sil --duration 0.05 --require-settled");
  EXPECT_EQ(text.status, 4);
  EXPECT_NE(text.err.find("slimo sil: the run did not settle"), std::string::npos) << text.err;
  const auto settled = run_slimo("sil --duration 0.8 --require-settled --json");
  EXPECT_EQ(settled.status, 0) << settled.err;
  EXPECT_EQ(settled.json()["outcome"], "settled");
  // A fault stays exit 3 whether settling is required or not.
  const auto aborted = run_slimo("sil --set delta_sh=1e-7 --duration 0.05 --require-settled");
  EXPECT_EQ(aborted.status, 3) << aborted.err;
}

TEST(VerdictCli, AnOverwhelmingTorqueIsNeverInPosition) {
  const auto r = run_slimo("sil --torque 1e30 --json");
  ASSERT_TRUE(r.status == 0 || r.status == 2 || r.status == 3) << r.err;
  if (r.status != 2) {  // a bound may refuse the torque; a run must not claim the position
    const auto j = r.json();
    EXPECT_NE(j["outcome"], "settled");
    EXPECT_TRUE(j["in_position_time_s"].is_null()) << j;
    EXPECT_TRUE(j["settling_time_s"].is_null()) << j;
  }
}

TEST(VerdictCli, ADriveThatNeverMovesIsNotReportedAsPerfect) {
  const auto r = run_slimo("sil --set N_cap=1e30 --json");
  ASSERT_TRUE(r.status == 2 || r.status == 3 || r.status == 0) << r.err;
  if (r.status != 2) {  // a bound may refuse N_cap; a run must say it did not get there
    const auto j = r.json();
    EXPECT_NE(j["outcome"], "settled") << j;
    EXPECT_NEAR(j["final_error"].get<double>(), 25.0, 1.0) << j;
    EXPECT_TRUE(j["rise_time_s"].is_null()) << j;
  }
}

double in_position(const std::string& args) {
  const auto r = run_slimo("sil --json " + args);
  EXPECT_EQ(r.status, 0) << args << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["outcome"], "settled") << args;
  EXPECT_FALSE(j["in_position_time_s"].is_null()) << args << j;
  return j["in_position_time_s"].is_null() ? -1.0 : j["in_position_time_s"].get<double>();
}

TEST(VerdictCli, InPositionDoesNotDependOnTheRunsLength) {
  constexpr double kTe = 2.5e-3;
  for (const std::string step : {"25", "10"}) {
    const double by_default = in_position("--step " + step);
    for (const char* duration : {"0.8", "1.5", "5"}) {
      EXPECT_NEAR(in_position("--step " + step + " --duration " + duration), by_default, kTe)
          << step << " " << duration;
    }
  }
  // A wider band is entered no later; the scenario key says the same as the flag.
  const double wide = in_position("--in-position-band 4");
  EXPECT_LE(wide, in_position(""));
  const fs::path scenario = kOut / "band_scenario.toml";
  std::ofstream(scenario) << "[run]\nin_position_band = 4\n[[setpoint]]\nt = 0\nvalue = 25\n";
  EXPECT_EQ(in_position("--scenario " + scenario.string()), wide);
}

TEST(VerdictCli, ABadInPositionBandIsRefusedWithItsFileLineAndKey) {
  const fs::path scenario = kOut / "bad_band_scenario.toml";
  std::ofstream(scenario) << "[run]\nin_position_band = 0.0\n[[setpoint]]\nt = 0\nvalue = 25\n";
  const auto r = run_slimo("sil --scenario " + scenario.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(scenario.string() + ":2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("in_position_band"), std::string::npos) << r.err;
  EXPECT_EQ(run_slimo("sil --in-position-band -1").status, 2);
  EXPECT_EQ(run_slimo("sil --in-position-band nan").status, 2);
}

TEST(VerdictCli, HelpSaysTheOutcomesAndTheExitStatuses) {
  const auto r = run_slimo("sil --help");
  for (const char* word : {"not_settled", "faulted", "aborted", "Exit status", "null"}) {
    EXPECT_NE(r.out.find(word), std::string::npos) << word;
  }
}

// The peak resident memory of one slimo run [kB] (the child's own, from wait4).
long peak_rss_kb(const std::string& args) {
  std::vector<std::string> words{SLIMO_BINARY};
  std::stringstream in(args);
  for (std::string w; in >> w;) {
    words.push_back(w);
  }
  std::vector<char*> argv;
  for (auto& w : words) {
    argv.push_back(w.data());
  }
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
#if defined(__SANITIZE_ADDRESS__)
    // AddressSanitizer keeps freed blocks in a quarantine (256 MB by default) that would count
    // as the run's memory; without it the peak is the run's own and its shadow's.
    setenv("ASAN_OPTIONS", "quarantine_size_mb=0:halt_on_error=1", 1);
#endif
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  EXPECT_EQ(wait4(pid, &status, 0, &usage), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << args;
  return usage.ru_maxrss;
}

TEST(VerdictCli, MemoryDoesNotGrowWithTheDuration) {
  // The bench keeps ~1 MB of rows per simulated second when it keeps its trace: 60 s would
  // be ~60 MB; the metrics are computed online and the trace streams to its file.
  constexpr long kSlackKb = 10 * 1024;
  EXPECT_LT(peak_rss_kb("sil --duration 60"), peak_rss_kb("sil --duration 1") + kSlackKb);
  EXPECT_LT(peak_rss_kb("sil --duration 30 --trace /dev/null"),
            peak_rss_kb("sil --duration 1 --trace /dev/null") + kSlackKb);
}

TEST(VerdictCli, AStreamedTraceThatCannotBeWrittenIsExitTwoWithoutAResult) {
  for (const std::string flag : {"--trace /dev/full", "--plot /nonexistent-dir/plot"}) {
    const auto r = run_slimo("sil --json " + flag);
    EXPECT_EQ(r.status, 2) << flag;
    EXPECT_TRUE(r.out.empty()) << flag << ": " << r.out;  // no result, no success line
    EXPECT_NE(r.err.find("cannot write /"), std::string::npos) << flag << ": " << r.err;
  }
}

}  // namespace
}  // namespace slimo
