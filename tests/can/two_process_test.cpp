// Controller and plant as separate processes on the UDP multicast bus: the same trace and log
// as in-process, bit for bit; `slimo controller` + `slimo plant` started by hand; python-can
// (the real udp_multicast interface) watching the SIL's bus; a plant whose parameter set is
// not the controller's is refused.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

const std::filesystem::path kOut = SLIMO_TEST_OUTPUT_DIR;

std::string udp_bus(int offset) {
  return fmt::format("udp:239.74.163.2:{}", 40000 + getpid() % 5000 + offset);
}

TEST(TwoProcesses, SilOverUdpGivesTheInprocTraceAndLogBitForBit) {
  const std::string run =
      "sil --plant two-mass --structure two-mass-partial --step 0.05 "
      "--duration 0.2 --friction 0.1 --json";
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
}

// `log`: where its stderr (the statistics) goes; empty: inherited.
pid_t start_controller(const std::string& bus, const std::string& params,
                       const std::filesystem::path& log = {}) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (!log.empty() && freopen(log.c_str(), "w", stderr) == nullptr) {
      _exit(126);
    }
    execl(SLIMO_BINARY, SLIMO_BINARY, "controller", "--bus", bus.c_str(), "--params",
          params.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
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
  const std::string bus = udp_bus(3);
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
  const auto clean = testing::run_slimo("sil --bus " + udp_bus(4) + " --duration 0.05");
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

}  // namespace
}  // namespace slimo
