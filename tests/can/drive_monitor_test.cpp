// The live view of `slimo monitor` (can/drive_monitor), fed from an in-process bus: each
// message's latest signals with their units and labels, its frame count and age on the bus's
// clock, and the frames of no definition counted by reason.
#include <chrono>
#include <filesystem>
#include <string>
#include <utility>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "can/can_bus.hpp"
#include "can/drive_monitor.hpp"
#include "firmware/protocol/protocol_definition.hpp"
#include "tests/support/can_frames.hpp"
#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

namespace fw = firmware::protocol;
using testing::frame;

TEST(DriveMonitor, ShowsEachMessagesLatestSignalsAndCountsTheRest) {
  can::InprocBus bus(2);
  can::CanBus& drive = bus.endpoint(0);
  can::CanBus& tool = bus.endpoint(1);
  // Heartbeat: Running with both limiters active, then Fault (CommandTimeout); a Telemetry;
  // a frame of node 5.
  drive.send({1000, frame(fw::frame_id(1, 1), {2, 0, 0x03, 0, 0, 0})});
  drive.send({2000, frame(fw::frame_id(1, 3), {0xB6, 0x02, 0, 0, 0xD2, 0x04, 0xF0, 0xD8})});
  drive.send({2500, frame(fw::frame_id(1, 1), {4, 5, 0, 0, 0, 0})});
  drive.send({2600, frame(fw::frame_id(5, 3), {0, 0, 0, 0, 0, 0, 0, 0})});
  can::DriveMonitor monitor(1);
  can::BusFrame f;
  while (tool.receive(f, std::chrono::milliseconds(1))) {
    monitor.take(f);
  }
  EXPECT_EQ(monitor.frames(), 4U);
  EXPECT_EQ(monitor.unknown(), 1U);
  const std::string view = monitor.render("slimo monitor: node 1 on inproc", 3000, {});
  for (const char* line :
       {"slimo monitor: node 1 on inproc: 4 frames, 1 unknown\n",
        "  Heartbeat                  2 frames, 0.001 s ago:  state=4 (Fault)  fault=5 "
        "(CommandTimeout)  speed_limited=0  current_limited=0",
        "  Telemetry                  1 frames, 0.001 s ago:  position=0.000694 p.u.  "
        "speed=0.1234 p.u.  current_reference=-1 p.u.\n",
        "  unknown: the id of node 5, not of node 1 (--node) (1 frames)\n"}) {
    EXPECT_NE(view.find(line), std::string::npos) << line << "\n" << view;
  }
  EXPECT_EQ(view.find("refused by the transport"), std::string::npos);  // inproc refuses none
  // The Telemetry kept for the live plot: its time and theta, n, w_1.
  ASSERT_EQ(monitor.telemetry().size(), 1U);
  EXPECT_EQ(monitor.telemetry()[0].time_us, 2000);
  EXPECT_EQ(monitor.telemetry()[0].theta, 0.000694);
  EXPECT_EQ(monitor.telemetry()[0].n, 0.1234);
  EXPECT_EQ(monitor.telemetry()[0].w1, -1.0);
  const std::string empty = can::DriveMonitor(1).render("t", 0, {{"not msgpack", 2}});
  EXPECT_NE(empty.find("  no frame of the drive yet\n"), std::string::npos) << empty;
  EXPECT_NE(empty.find("refused by the transport: "), std::string::npos) << empty;
}

// `slimo monitor` refuses what it cannot do at once, with exit 2, never after running on: a
// live figure in a missing folder (before the bus opens), a view it cannot write (stdout
// closed or full: it stops, as at Ctrl-C, but failed), bad numbers.
constexpr const char* kQuietBus = "--bus udp:239.74.163.211:43199";

testing::CommandRun monitor(const std::string& args) {
  return testing::run_slimo(std::string("monitor ") + kQuietBus + " " + args);
}

TEST(MonitorCli, ALiveFigureInAMissingFolderIsRefusedBeforeTheBusOpens) {
  const auto r = monitor("--duration 5 --plot-live /nonexistent/folder/live.png");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err,
            "slimo monitor: error: cannot write /nonexistent/folder/live.live.csv: No such file or "
            "directory\n");
  EXPECT_TRUE(r.out.empty()) << "not one view: " << r.out;
}

TEST(MonitorCli, AViewItCannotWriteEndsTheRunWithExit2) {
  for (const char* output : {"> /dev/full", ">&-"}) {
    const auto start = std::chrono::steady_clock::now();
    const auto r = testing::run_command(
        fmt::format("sh -c '{} monitor {} --duration 30 {}'", SLIMO_BINARY, kQuietBus, output));
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10)) << output;
    EXPECT_EQ(r.status, 2) << output;
    EXPECT_EQ(r.err,
              "slimo monitor: error: cannot write the output to standard output (a full disk?)\n")
        << output;
  }
}

TEST(MonitorCli, BadNumbersAreRefused) {
  for (const auto& [flag, says] :
       {std::pair{"--duration nan", "'nan' is not a finite number"},
        std::pair{"--duration inf", "'inf' is not a finite number"},
        std::pair{"--refresh nan", "--refresh"}, std::pair{"--refresh 1e12", "--refresh"},
        std::pair{"--node 0", "--node"}, std::pair{"--node 64", "--node"}}) {
    const auto r = monitor(flag);
    EXPECT_EQ(r.status, 2) << flag;
    EXPECT_NE(r.err.find(says), std::string::npos) << flag << ": " << r.err;
  }
}

}  // namespace
}  // namespace slimo
