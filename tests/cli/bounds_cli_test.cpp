// Bounded runs, checked writes and clear errors (issue 14): every number that sizes a run has
// a stated maximum, a chattering run stops within seconds, a write that fails is exit 2 with
// the path and the reason and no success line, two outputs never share a path, and no
// std:: message, raw number dump or flag name for a file's value reaches the user.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "sil/run_bounds.hpp"
#include "sil/simulation_types.hpp"
#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

namespace fs = std::filesystem;
using testing::run_command;
using testing::run_slimo;

const fs::path kDir = fs::path(SLIMO_TEST_OUTPUT_DIR) / "bounds";

fs::path write(const std::string& name, const std::string& body) {
  fs::create_directories(kDir);
  const fs::path path = kDir / name;
  std::ofstream(path) << body;
  return path;
}

// A refusal as the user sees it: exit 2, one line holding `message`, nothing on stdout, no
// std:: text and no number dump.
void expect_refused(const testing::CommandRun& r, const std::string& what,
                    const std::string& message) {
  EXPECT_EQ(r.status, 2) << what << "\n" << r.err;
  EXPECT_NE(r.err.find(message), std::string::npos) << what << "\n" << r.err;
  EXPECT_TRUE(r.out.empty()) << what << "\n" << r.out;
  EXPECT_EQ(r.err.find("std::"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("basic_"), std::string::npos) << r.err;
  EXPECT_LT(r.err.size(), 400u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

void expect_refused(const std::string& args, const std::string& message) {
  expect_refused(run_slimo(args), args, message);
}

TEST(BoundsCli, EveryNumberThatSizesARunHasAStatedMaximum) {
  const std::string longest = fmt::format("<= {} s", sil::kMaxDurationS);
  expect_refused("sil --duration inf", "--duration: 'inf' is not a finite number");
  expect_refused("sil --duration 1e300",
                 "--duration 1e+300: the duration must be > 0 and " + longest);
  expect_refused("sil --duration 1e6",
                 "--duration 1000000: the duration must be > 0 and " + longest);
  expect_refused(fmt::format("sil --duration {}", sil::kMaxDurationS * 1.01),
                 "the duration must be > 0 and " + longest);
  expect_refused("sil --duration -1", "--duration -1: the duration must be > 0");
  expect_refused(fmt::format("sil --step {}", sil::kMaxSetpoint * 1000),
                 fmt::format("|value| must be <= {:g}", sil::kMaxSetpoint));
  // A set point in range whose default duration (travel at the speed limit) is not.
  expect_refused(
      fmt::format("sil --step {}", sil::kMaxSetpoint),
      fmt::format("is beyond the longest run ({} s); give --duration", sil::kMaxDurationS));
  expect_refused("sil --pace -1", "--pace: '-1' is not from 0 to");
  expect_refused("sil --torque nan", "--torque: 'nan' is not a finite number");
  expect_refused("sil --torque 1e30",
                 fmt::format("--torque 1e+30: |m_r| must be <= {:g}", sil::kMaxTorque));
  expect_refused(fmt::format("sil --torque-step {}:0.1", sil::kMaxDurationS + 1),
                 "s is beyond the longest run");
  expect_refused(fmt::format("sil --te 1e-7 --duration {}", sil::kMaxControlSteps * 2e-7),
                 fmt::format("more than {} in one run", sil::kMaxControlSteps));
  expect_refused("sil --speed-limit segments:1e30", "segments:N needs a whole number N >= 1");
}

TEST(BoundsCli, ARunWithinTheBoundsStillRuns) {
  const auto r =
      run_slimo("sil --json --duration 0.05 --pace 0 --torque 0.1 --torque-step 0.01:0.2");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_DOUBLE_EQ(r.json()["sim_seconds"].get<double>(), 0.05);
}

TEST(BoundsCli, AChatteringRunStopsWithinSecondsNamingTheCauseAndTheTime) {
  const auto start = std::chrono::steady_clock::now();
  // A hysteresis band a millionth of the bench's: the bridge would switch at gigahertz.
  const auto r = run_slimo("sil --set delta_sh=1e-7 --duration 1 --json");
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // The run is the verdict "aborted" (exit 3), its reason and time in the result.
  EXPECT_EQ(r.status, 3) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["outcome"], "aborted");
  const std::string reason = j["abort_reason"].get<std::string>();
  EXPECT_NE(reason.find("chattering at t = "), std::string::npos) << reason;
  EXPECT_NE(reason.find(fmt::format("more than {} events", sil::kMaxEventsPerWindow)),
            std::string::npos)
      << reason;
  EXPECT_GT(j["abort_t_s"].get<double>(), 0.0);
  EXPECT_LT(j["abort_t_s"].get<double>(), 1.0);
  EXPECT_LT(wall, 10.0);
}

TEST(EventRateGuard, StopsAtTheBoundWithinOneWindowOnly) {
  sil::EventRateGuard spread;
  const double dt = sil::kEventWindowS / static_cast<double>(sil::kMaxEventsPerWindow / 2);
  double t = 0.0;
  for (std::uint64_t i = 0; i < 4 * sil::kMaxEventsPerWindow; ++i, t += dt) {
    spread.count(t);  // half the bound in every window: never stopped
  }
  sil::EventRateGuard zeno;
  for (std::uint64_t i = 0; i < sil::kMaxEventsPerWindow; ++i) {
    zeno.count(0.25);
  }
  try {
    zeno.count(0.25);
    ADD_FAILURE() << "one event beyond the bound was not stopped";
  } catch (const sil::RunAborted& e) {
    EXPECT_DOUBLE_EQ(e.t(), 0.25);
    EXPECT_NE(std::string(e.what()).find("chattering at t = 0.25 s"), std::string::npos);
  }
}

TEST(BoundsCli, EveryWriterRefusesAFullDeviceWithThePathAndNoSuccessLine) {
  const std::string full = "cannot write /dev/full: No space left on device";
  expect_refused("sil --duration 0.05 --candump /dev/full", full);
  const fs::path set = kDir / "bench.toml";
  fs::create_directories(kDir);
  ASSERT_EQ(run_slimo("design --params-out " + set.string()).status, 0);
  expect_refused("params " + set.string() + " --out /dev/full", full);
  expect_refused("params " + set.string() + " --json --out /dev/full", full);
  expect_refused("design --params-out /dev/full", full);
  const std::string sweep = "sweep --plant two-mass --vary T_L=0.006:0.024:0.006 ";
  expect_refused(sweep + "--out /dev/full", full);
  const fs::path missing = kDir / "no" / "such";
  expect_refused(sweep + "--out " + (kDir / "s.csv").string() + " --plot " + missing.string(),
                 "cannot write " + (missing.string() + ".gp") + ": No such file or directory");
  const fs::path gen = fs::path(SLIMO_BINARY).parent_path() / "slimo-protocol-gen";
  const auto g = run_command(gen.string() + " " + SLIMO_SOURCE_DIR +
                             "/firmware/protocol/protocol.toml /dev/full /dev/full /dev/full");
  EXPECT_NE(g.status, 0);
  EXPECT_NE(g.err.find(full), std::string::npos) << g.err;
}

TEST(BoundsCli, TwoFilesOfACommandOnOnePathAreRefusedBeforeTheRun) {
  const fs::path x = kDir / "one.csv";
  fs::create_directories(kDir);
  fs::remove(x);
  expect_refused("sil --duration 0.05 --trace " + x.string() + " --candump " + x.string(),
                 "--trace and --candump name one file, " + x.string());
  EXPECT_FALSE(fs::exists(x));  // refused before anything ran or was written
  const fs::path plot = kDir / "fig";
  expect_refused(
      "sil --duration 0.05 --plot " + plot.string() + " --trace " + plot.string() + ".plot.csv",
      "--trace and --plot's data name one file");
  const fs::path scenario = write("sc.toml", "[[setpoint]]\nt = 0\nvalue = 1\n");
  expect_refused("sil --scenario " + scenario.string() + " --trace " + scenario.string(),
                 "--scenario and --trace name one file");
  const fs::path set = kDir / "set.toml";
  ASSERT_EQ(run_slimo("design --params-out " + set.string()).status, 0);
  expect_refused("params " + set.string() + " --out " + set.string(),
                 "the parameter file and --out name one file");
  const fs::path table = kDir / "t.csv";
  ASSERT_EQ(run_slimo("sweep --plant two-mass --vary T_L=0.006:0.024:0.006 --out " + table.string())
                .status,
            0);
  expect_refused("sweep --merge " + table.string() + " --out " + table.string(),
                 "--out and --merge name one file");
}

TEST(BoundsCli, InputErrorsSayWhatIsWrongAndWhatToDo) {
  fs::create_directories(kDir / "folder");
  const std::string folder = (kDir / "folder").string();
  const std::string is_folder = folder + ": is a folder, not a file";
  expect_refused("sil --scenario " + folder, is_folder);
  expect_refused("sil --params " + folder, is_folder);
  expect_refused("params " + folder, is_folder);
  expect_refused("controller --bus udp:239.0.0.1 --params " + folder, is_folder);
  // A band of 0 or beyond the widest: the bounds in words, never a number dump.
  expect_refused("sil --in-position-band 0", "'0': the band must be > 0 counts, such as 1");
  expect_refused("sil --in-position-band 1e7", "'1e7' is not from 0 to 1e+06");
  // A trace rate needs a trace, is > 0 and at most a row a microsecond; event rows need a rate.
  expect_refused("sil --trace-rate 1000",
                 "--trace-rate 1000: a rate for the trace's rows needs a trace (--trace FILE)");
  expect_refused("sil --trace t.csv --trace-events",
                 "event rows are added to a fixed-rate trace (--trace-rate HZ)");
  expect_refused("sil --trace t.csv --trace-rate 0", "'0': the rate must be > 0 Hz, such as 1000");
  expect_refused("sil --trace t.csv --trace-rate 2e6", "'2e6' is not from 0 to 1e+06");
  expect_refused("sil --trace t.csv --trace-rate inf", "'inf' is not a finite number");
  expect_refused("sweep --merge --out m.csv",
                 "'--out' is a flag, not a shard table: name the tables right after --merge");
  expect_refused(
      "sweep --plant two-mass --scale-gain k_i=0:1:0.5 --out " + (kDir / "k.csv").string(),
      "the factor on k_i must be > 0 over the whole range");
}

TEST(BoundsCli, ScenarioValuesAreReportedAtTheirFileLineAndKey) {
  const auto file = write("values.toml",
                          "[limits]\ni_max = 0.0\n[run]\nmode = \"fast\"\n"
                          "[design]\ngains = { K_z = 2 }\n"
                          "[[setpoint]]\nt = 0\nvalue = 1\n[[setpoint]]\nt = 1e5\nvalue = 2\n");
  const std::string f = file.string();
  const std::string run = "sil --duration 0.05 --scenario " + f;
  expect_refused(run, f + ":4: mode = fast: unknown mode; use one of");
  expect_refused(run + " --mode hybrid-real",
                 f + ":10: [[setpoint]] t = 100000, value = 2: the time 100000 s is beyond");
  const std::string good_steps = run + " --mode hybrid-real --step 1";
  expect_refused(good_steps, f + ":2: i_max = 0: the current limit must be > 0");
  expect_refused(good_steps + " --i-max 1", f + ":6: gains.K_z = 2: K_z is not a gain");
  // A flag replaces the file's value and its origin.
  expect_refused(good_steps + " --i-max 0", "--i-max 0: the current limit must be > 0");
  expect_refused(good_steps + " --i-max 1 --gains K_z=3", "--gains K_z=3: K_z is not a gain");
  // The last entry of a gain applies: a flag's K_z is the one refused, and the file's
  // overridden by a good flag value runs.
  const auto good = write("good_gains.toml",
                          "[limits]\ni_max = 0.0\n[design]\ngains = { K_n = 1e9 }\n"
                          "[[setpoint]]\nt = 0\nvalue = 1\n");
  const auto ok = run_slimo("sil --duration 0.05 --step 1 --scenario " + good.string() +
                            " --i-max 1 --gains K_n=39.9 --json");
  EXPECT_EQ(ok.status, 0) << ok.err;
  // A file's duration, delay and plant value.
  const auto more = write("more.toml",
                          "[plant]\npreset = \"rigid\"\n[run]\ndelay = 1.0\nduration = 7200\n"
                          "[[setpoint]]\nt = 0\nvalue = 1\n");
  expect_refused("sil --scenario " + more.string(),
                 more.string() + ":5: duration = 7200: the duration must be > 0 and");
  expect_refused("sil --duration 0.05 --scenario " + more.string(),
                 more.string() + ":4: delay = 1: the delay must be in [0, T_E");
  const auto rate = write("rate.toml",
                          "[output]\ntrace = \"r.csv\"\ntrace_rate = -5\n"
                          "[[setpoint]]\nt = 0\nvalue = 1\n");
  expect_refused("sil --scenario " + rate.string(),
                 rate.string() + ":3: 'trace_rate' in [output] must be > 0 and at most 1e+06");
  const auto events = write("events.toml",
                            "[output]\ntrace = \"r.csv\"\ntrace_events = 1\n"
                            "[[setpoint]]\nt = 0\nvalue = 1\n");
  expect_refused("sil --scenario " + events.string(),
                 events.string() + ":3: 'trace_events' in [output] must be true or false");
}

}  // namespace
}  // namespace slimo
