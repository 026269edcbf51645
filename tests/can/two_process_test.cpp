// Controller and plant as separate processes on the UDP multicast bus: the same trace and log
// as in-process, bit for bit; `slimo controller` + `slimo plant` started by hand; python-can
// (the real udp_multicast interface) watching the SIL's bus; a plant whose parameter set is
// not the controller's is refused. One run, one plant, one controller: a stale controller of
// an earlier run and a second plant on the group stop the run with what to do; a child
// controller never outlives `slimo sil`, and no temporary file is left; `slimo controller`
// exits when its run ends unless it serves more, and prints its statistics on a signal.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/child_process.hpp"
#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

using testing::await_child;
using testing::await_text;
using testing::running;
using testing::spawn;
using testing::wait_exit;

const std::filesystem::path kOut = SLIMO_TEST_OUTPUT_DIR;

// Each test (a process of its own under ctest -j) its own ports: one run must not meet
// another test's controller or plant on its group.
std::string udp_bus(int offset) {
  constexpr int kPortsPerTest = 16;  // offsets 0..15
  return fmt::format("udp:239.74.163.2:{}", 40000 + getpid() % 1500 * kPortsPerTest + offset);
}

TEST(TwoProcesses, SilOverUdpGivesTheInprocTraceAndLogBitForBit) {
  const std::string run =
      "sil --plant two-mass --structure two-mass-partial --step 0.05 "
      "--duration 0.2 --friction 0.1 --json --run-id 0x5EED01";  // one id: the logs compare
  const auto udp =
      testing::run_slimo(run + " --bus " + udp_bus(0) + " --trace " + (kOut / "udp.csv").string() +
                         " --candump " + (kOut / "udp.log").string());
  ASSERT_EQ(udp.status, 0) << udp.err;
  const auto inproc =
      testing::run_slimo(run + " --bus inproc --trace " + (kOut / "inproc.csv").string() +
                         " --candump " + (kOut / "inproc.log").string());
  ASSERT_EQ(inproc.status, 0) << inproc.err;
  EXPECT_EQ(testing::slurp(kOut / "udp.csv"), testing::slurp(kOut / "inproc.csv"));
  EXPECT_EQ(testing::slurp(kOut / "udp.log"), testing::slurp(kOut / "inproc.log"));
  EXPECT_EQ(udp.json()["overshoot_pct"], inproc.json()["overshoot_pct"]);
  EXPECT_EQ(udp.json()["run_id"], "0x005EED01");
  EXPECT_EQ(udp.json()["foreign_frames"], 0);
}

pid_t start_controller(const std::string& bus, const std::string& params,
                       const std::filesystem::path& err_file = {},
                       const std::vector<std::string>& more = {}) {
  std::vector<std::string> args = {"controller", "--bus", bus, "--params", params};
  args.insert(args.end(), more.begin(), more.end());
  return spawn(args, err_file);
}

// The number a controller's statistics give before `what` (e.g. "foreign frames").
long statistic(const std::string& err, const std::string& what) {
  std::smatch m;
  if (!std::regex_search(err, m, std::regex("([0-9]+) " + what))) {
    return -1;
  }
  return std::stol(m[1]);
}

std::filesystem::path params_file() {
  auto params = kOut / "two_process_runs.toml";
  if (!std::filesystem::exists(params)) {
    EXPECT_EQ(testing::run_slimo("design --params-out " + params.string()).status, 0);
  }
  return params;
}

int stop(pid_t pid) {
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(TwoProcesses, ControllerAndPlantStartedByHandWatchedByPythonCan) {
  const auto params = kOut / "two_process.toml";
  ASSERT_EQ(testing::run_slimo("design --params-out " + params.string()).status, 0);
  const std::string bus = udp_bus(1);
  const std::string group_port = bus.substr(4);
  const auto colon = group_port.find(':');
  FILE* watcher =
      popen(fmt::format("/usr/bin/python3 {}/tests/can/udp_peer.py listen {} {} 200 20",
                        SLIMO_SOURCE_DIR, group_port.substr(0, colon), group_port.substr(colon + 1))
                .c_str(),
            "r");
  ASSERT_NE(watcher, nullptr);
  char line[1 << 16] = {};
  ASSERT_NE(fgets(line, sizeof(line), watcher), nullptr);  // "ready"
  const pid_t controller = start_controller(bus, params.string());
  const auto plant = testing::run_slimo("plant --bus " + bus + " --params " + params.string() +
                                        " --duration 0.3 --json");
  EXPECT_EQ(stop(controller), 0);
  ASSERT_EQ(plant.status, 0) << plant.err;
  const auto inproc =
      testing::run_slimo("sil --params " + params.string() + " --duration 0.3 --json");
  EXPECT_EQ(plant.json()["rise_time_s"], inproc.json()["rise_time_s"]);
  EXPECT_EQ(plant.json()["peak_current"], inproc.json()["peak_current"]);
  ASSERT_NE(fgets(line, sizeof(line), watcher), nullptr);
  pclose(watcher);
  const auto seen = nlohmann::json::parse(line);
  ASSERT_EQ(seen.size(), 200U) << "python-can saw " << line;
  int samples = 0;
  for (const auto& f : seen) {
    samples += f["id"].get<int>() == 32 + 16 ? 1 : 0;  // SilSample of node 1
  }
  EXPECT_GT(samples, 0);
}

// Another sender's junk on the group (python-can datagrams with dlc = 255, a dlc that is not
// the data's length, is_fd; bytes that are no msgpack): the run goes on, and both sides count
// every such datagram by reason -- the plant in its result, the controller in its statistics.
TEST(TwoProcesses, JunkDatagramsAreCountedByReasonOnBothSides) {
  const auto params = kOut / "junk.toml";
  ASSERT_EQ(testing::run_slimo("design --params-out " + params.string()).status, 0);
  const std::string bus = udp_bus(11);
  const std::string group_port = bus.substr(4);
  const auto colon = group_port.find(':');
  FILE* junk =
      popen(fmt::format("/usr/bin/python3 {}/tests/can/udp_peer.py junk {} {} 2 "
                        "'{{\"dlc\": 255}}' '{{\"dlc\": 3}}' '{{\"is_fd\": true}}' hex:c1",
                        SLIMO_SOURCE_DIR, group_port.substr(0, colon), group_port.substr(colon + 1))
                .c_str(),
            "r");
  ASSERT_NE(junk, nullptr);
  char line[256] = {};
  ASSERT_NE(fgets(line, sizeof(line), junk), nullptr);  // "ready": the junk is on the bus
  const auto statistics = kOut / "junk_controller.txt";
  const pid_t controller = start_controller(bus, params.string(), statistics);
  const auto plant = testing::run_slimo("plant --bus " + bus + " --params " + params.string() +
                                        " --duration 0.3 --json");
  EXPECT_EQ(stop(controller), 0);
  ASSERT_NE(fgets(line, sizeof(line), junk), nullptr);  // how many it sent
  pclose(junk);
  ASSERT_EQ(plant.status, 0) << plant.err;
  const auto refused = plant.json()["refused_datagrams"];
  for (const char* reason : {"dlc_above_8", "dlc_not_data_length", "is_fd", "not_msgpack"}) {
    EXPECT_GT(refused[reason].get<int>(), 0) << reason << " in " << refused;
  }
  EXPECT_EQ(refused["wrong_type"], 0);
  const std::string stats = testing::slurp(statistics);
  EXPECT_NE(stats.find(" dlc_above_8"), std::string::npos) << stats;
  EXPECT_NE(stats.find(" is_fd"), std::string::npos) << stats;
  EXPECT_NE(stats.find("datagrams refused ("), std::string::npos) << stats;
  // Without junk the text report says so too.
  const auto clean = testing::run_slimo("sil --bus " + udp_bus(12) + " --duration 0.05");
  ASSERT_EQ(clean.status, 0) << clean.err;
  EXPECT_NE(clean.out.find("  0 datagrams refused\n"), std::string::npos) << clean.out;
}

TEST(TwoProcesses, APlantWithAnotherParameterSetIsRefused) {
  const auto a = kOut / "set_a.toml";
  const auto b = kOut / "set_b.toml";
  ASSERT_EQ(testing::run_slimo("design --params-out " + a.string()).status, 0);
  ASSERT_EQ(testing::run_slimo("design --kw 9 --params-out " + b.string()).status, 0);
  const std::string bus = udp_bus(2);
  const pid_t controller = start_controller(bus, a.string());
  const auto plant =
      testing::run_slimo("plant --bus " + bus + " --params " + b.string() + " --duration 0.1");
  stop(controller);
  EXPECT_EQ(plant.status, 2);
  EXPECT_NE(plant.err.find("runs another parameter set"), std::string::npos) << plant.err;
  const auto alone = testing::run_slimo("plant --bus inproc --duration 0.1");
  EXPECT_EQ(alone.status, 2);
  EXPECT_NE(alone.err.find("give --bus udp:"), std::string::npos) << alone.err;
}

TEST(TwoProcesses, AStaleControllerOfAnEarlierRunRefusesTheNextAndSaysSo) {
  const std::string bus = udp_bus(3);
  const auto params = params_file().string();
  const auto err = kOut / "stale_controller.err";
  const pid_t controller = start_controller(bus, params, err);
  // A long run, killed while it runs: the controller still serves it.
  const auto earlier_err = kOut / "stale_earlier_plant.err";
  const pid_t earlier = spawn(
      {"plant", "--bus", bus, "--params", params, "--duration", "20", "--pace", "1"}, earlier_err);
  ASSERT_TRUE(await_text(err, "serving run 0x", 20)) << testing::slurp(err);
  // Its first progress line (after 2 s of wall time): samples have crossed the bus.
  ASSERT_TRUE(await_text(earlier_err, "% (", 20)) << testing::slurp(earlier_err);
  kill(earlier, SIGKILL);
  waitpid(earlier, nullptr, 0);
  const auto plant =
      testing::run_slimo("plant --bus " + bus + " --params " + params + " --duration 0.2");
  EXPECT_NE(plant.status, 0);
  EXPECT_NE(plant.err.find("serves run 0x"), std::string::npos) << plant.err;
  EXPECT_NE(plant.err.find("stale controller"), std::string::npos) << plant.err;
  // slimo sil starts its own controller: the stale one on the group is still seen.
  const auto sil = testing::run_slimo("sil --bus " + bus + " --duration 0.2");
  EXPECT_NE(sil.status, 0);
  EXPECT_NE(sil.err.find("of another plant"), std::string::npos) << sil.err;
  EXPECT_EQ(stop(controller), 0);
  const std::string stats = testing::slurp(err);
  EXPECT_GT(statistic(stats, "samples"), 0) << stats;
  EXPECT_GE(statistic(stats, "foreign frames"), 2) << stats;  // the two refused SilOpen
}

TEST(TwoProcesses, TwoPlantsOnOneGroupBothStopAndSaySo) {
  const std::string bus = udp_bus(4);
  const auto params = params_file().string();
  const auto err = kOut / "two_plants_controller.err";
  const pid_t controller = start_controller(bus, params, err);
  const auto first_err = kOut / "first_plant.err";
  const pid_t first = spawn(
      {"plant", "--bus", bus, "--params", params, "--duration", "20", "--pace", "1"}, first_err);
  ASSERT_TRUE(await_text(err, "serving run 0x", 20)) << testing::slurp(err);
  const auto second =
      testing::run_slimo("plant --bus " + bus + " --params " + params + " --duration 0.2");
  const int first_status = wait_exit(first, 10);
  stop(controller);
  EXPECT_NE(second.status, 0);
  EXPECT_NE(second.err.find("another plant"), std::string::npos) << second.err;
  EXPECT_NE(first_status, 0);
  EXPECT_NE(first_status, -2) << "the first plant runs on";
  const std::string first_message = testing::slurp(first_err);
  EXPECT_NE(first_message.find("another plant (a second time master)"), std::string::npos)
      << first_message;
}

TEST(TwoProcesses, TwoControllersAnsweringAsOneNodeStopTheRun) {
  const std::string bus = udp_bus(10);
  const auto params = params_file().string();
  const auto a_err = kOut / "controller_a.err";
  const auto b_err = kOut / "controller_b.err";
  const pid_t a = start_controller(bus, params, a_err);
  const pid_t b = start_controller(bus, params, b_err);
  ASSERT_TRUE(await_text(a_err, "serving one run", 10));  // both on the group
  ASSERT_TRUE(await_text(b_err, "serving one run", 10));
  const auto plant =
      testing::run_slimo("plant --bus " + bus + " --params " + params + " --duration 0.5");
  stop(a);
  stop(b);
  EXPECT_NE(plant.status, 0);
  EXPECT_NE(plant.err.find("two controllers answer as node 1"), std::string::npos) << plant.err;
}

// A controller killed while it serves a run: the plant ends the run with what ran, the verdict
// "aborted" and the reason (exit 3), not an error that loses the result.
TEST(TwoProcesses, AControllerKilledMidRunAbortsTheRunWithItsResult) {
  const std::string bus = udp_bus(11);
  const auto params = params_file().string();
  const auto err = kOut / "killed_controller.err";
  const pid_t controller = start_controller(bus, params, err);
  const auto plant_err = kOut / "killed_controller_plant.err";
  const auto plant_out = kOut / "killed_controller_plant.json";
  const pid_t plant = spawn(
      {"plant", "--bus", bus, "--params", params, "--duration", "20", "--pace", "1", "--json"},
      plant_err, plant_out);
  ASSERT_TRUE(await_text(err, "serving run 0x", 20)) << testing::slurp(err);
  ASSERT_TRUE(await_text(plant_err, "% (", 20)) << testing::slurp(plant_err);  // samples crossed
  kill(controller, SIGKILL);
  waitpid(controller, nullptr, 0);
  EXPECT_EQ(wait_exit(plant, 20), 3) << testing::slurp(plant_err);
  const auto j = nlohmann::json::parse(testing::slurp(plant_out));
  EXPECT_EQ(j["outcome"], "aborted");
  EXPECT_NE(j["abort_reason"].get<std::string>().find("the link to controller node 1 failed"),
            std::string::npos)
      << j["abort_reason"];
  EXPECT_GT(j["sim_seconds"].get<double>(), 1.0);  // what ran before is in the result
}

// The controller child of `slimo sil --bus udp:` dies with it, whatever the signal.
void expect_no_orphan(int signal, int offset) {
  const pid_t sil = spawn({"sil", "--bus", udp_bus(offset), "--duration", "20", "--pace", "1"});
  const pid_t controller = await_child(sil, 10);
  ASSERT_GT(controller, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the run under way
  const auto old_temp_file =
      std::filesystem::temp_directory_path() / fmt::format("slimo-controller-{}.bin", sil);
  kill(sil, signal);
  waitpid(sil, nullptr, 0);
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (running(controller) && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_FALSE(running(controller)) << "signal " << signal << ": the controller outlives slimo sil";
  EXPECT_FALSE(std::filesystem::exists(old_temp_file)) << old_temp_file;
}

TEST(TwoProcesses, KillingSilLeavesNoControllerAndNoTemporaryFile) {
  expect_no_orphan(SIGKILL, 5);
  expect_no_orphan(SIGTERM, 6);
  expect_no_orphan(SIGINT, 7);
}

TEST(TwoProcesses, AControllerExitsWhenItsRunEndsAndServesMoreWhenTold) {
  const std::string bus = udp_bus(8);
  const auto params = params_file().string();
  const std::string plant = "plant --bus " + bus + " --params " + params + " --duration 0.1";
  const auto once_err = kOut / "controller_once.err";
  const pid_t once = start_controller(bus, params, once_err);
  ASSERT_EQ(testing::run_slimo(plant).status, 0);
  EXPECT_EQ(wait_exit(once, 5), 0) << "the controller does not exit after its run";
  const std::string once_stats = testing::slurp(once_err);
  EXPECT_NE(once_stats.find("stopped (its run is over) after 1 run(s)"), std::string::npos)
      << once_stats;

  const auto serve_err = kOut / "controller_serve.err";
  const pid_t serve = start_controller(bus, params, serve_err, {"--serve"});
  const auto first = testing::run_slimo(plant + " --json");
  const auto second = testing::run_slimo(plant + " --json");
  ASSERT_EQ(first.status, 0) << first.err;
  ASSERT_EQ(second.status, 0) << second.err;
  EXPECT_EQ(first.json()["overshoot_pct"], second.json()["overshoot_pct"]);  // afresh: the same run
  EXPECT_EQ(first.json()["peak_current"], second.json()["peak_current"]);
  EXPECT_TRUE(running(serve));
  EXPECT_EQ(stop(serve), 0);
  const std::string serve_stats = testing::slurp(serve_err);
  EXPECT_NE(serve_stats.find("stopped (signal) after 2 run(s)"), std::string::npos) << serve_stats;
}

TEST(TwoProcesses, AControllerPrintsItsStatisticsOnSigtermAndSigint) {
  const auto params = params_file().string();
  for (const int signal : {SIGTERM, SIGINT}) {
    const auto err = kOut / fmt::format("controller_signal_{}.err", signal);
    const pid_t controller = start_controller(udp_bus(9), params, err);
    ASSERT_TRUE(await_text(err, "serving one run", 10)) << testing::slurp(err);
    kill(controller, signal);
    EXPECT_EQ(wait_exit(controller, 5), 0);
    const std::string stats = testing::slurp(err);
    EXPECT_NE(stats.find("stopped (signal) after 0 run(s), 0 samples"), std::string::npos) << stats;
  }
}

// `slimo monitor` on the group of a SIL run over UDP sees the drive's messages: its state,
// the telemetry, the host's and the bridge's frames; with nothing on its group it exits 1.
TEST(TwoProcesses, AMonitorOnTheGroupSeesTheDriveOfARun) {
  const std::string bus = udp_bus(13);
  const std::filesystem::path live = kOut / "monitor_live.png";
  std::filesystem::remove(live);
  FILE* monitor =
      popen(fmt::format("{} monitor --bus {} --duration 3 --plain --refresh 5000 --plot-live {}",
                        SLIMO_BINARY, bus, live.string())
                .c_str(),
            "r");
  ASSERT_NE(monitor, nullptr);
  char line[1 << 12] = {};
  ASSERT_NE(fgets(line, sizeof(line), monitor), nullptr);  // the first view: listening
  EXPECT_EQ(std::string(line).find("slimo monitor: node 1 on " + bus + ": 0 frames"), 0U) << line;
  const auto run = testing::run_slimo("sil --bus " + bus + " --duration 0.2 --json");
  ASSERT_EQ(run.status, 0) << run.err;
  std::string views;
  while (fgets(line, sizeof(line), monitor) != nullptr) {
    views += line;
  }
  EXPECT_EQ(WEXITSTATUS(pclose(monitor)), 0);
  const std::string last = views.substr(views.rfind("slimo monitor: node 1"));
  for (const char* seen : {"Heartbeat", "state=2 (Running)", "Telemetry",
                           "position=", "current_reference=", "DriveCommand", "action=1 (Enable)",
                           "SilSample", "refused by the transport: 0 datagrams refused"}) {
    EXPECT_NE(last.find(seen), std::string::npos) << seen << "\n" << last;
  }
  // The live figure of the telemetry: a PNG, its data the run's Telemetry rows (of the 80
  // the run sends, those the monitor received: a slow listener on a flooded UDP group, as
  // under the sanitizers, misses datagrams the kernel drops).
  EXPECT_EQ(testing::slurp(live).substr(0, 4), "\x89PNG");
  const std::string rows = testing::slurp(kOut / "monitor_live.live.csv");
  EXPECT_EQ(rows.rfind("t_s,theta,n,w1\n", 0), 0U) << rows.substr(0, 100);
  EXPECT_GT(std::count(rows.begin(), rows.end(), '\n'), 10) << rows.substr(0, 200);
  const auto nobody = testing::run_slimo("monitor --bus " + udp_bus(14) + " --duration 0.2");
  EXPECT_EQ(nobody.status, 1);
  EXPECT_NE(nobody.err.find("slimo monitor: no frame of node 1 on " + udp_bus(14)),
            std::string::npos)
      << nobody.err;
}

}  // namespace
}  // namespace slimo
