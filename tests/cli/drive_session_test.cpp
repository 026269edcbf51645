// A host's session with a drive on its own axis (cli/drive_session.hpp) on a shared bus: the
// drive's frames are taken, and a request another host sends the drive ends the session's
// run with what happened (a result it could disturb is no result). A scripted drive and a
// second host on a UDP multicast group, in this process: each endpoint receives the others'
// datagrams, as nodes on one CAN bus.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "can/bus_factory.hpp"
#include "can/udp_bus.hpp"
#include "cli/drive_session.hpp"
#include "cli/identification_run.hpp"
#include "firmware/protocol/signal_codec.hpp"

namespace slimo::cli {
namespace {

namespace fw = firmware::protocol;
constexpr std::uint8_t kNode = 1;

// Each test process its own port: a run must not meet another test's drive on the group.
std::string udp_bus(int offset) {
  return fmt::format("udp:239.74.163.3:{}", 42000 + getpid() % 1000 * 4 + offset);
}

can::BusFrame frame(fw::Command c, const std::array<std::int64_t, fw::kMaxSignals>& raw) {
  can::BusFrame f;
  EXPECT_TRUE(fw::encode_raw(c, kNode, raw, f.frame));
  return f;
}

// A drive that answers parameter reads (word 0) and sends a heartbeat (READY, no fault) every
// 10 ms, until stopped.
class ScriptedDrive {
 public:
  explicit ScriptedDrive(const std::string& bus)
      : bus_(can::open_bus(bus)), thread_([this] { serve(); }) {}
  ~ScriptedDrive() {
    stop_ = true;
    thread_.join();
  }
  ScriptedDrive(const ScriptedDrive&) = delete;
  ScriptedDrive& operator=(const ScriptedDrive&) = delete;

 private:
  void serve() {
    auto beat = std::chrono::steady_clock::now();
    while (!stop_) {
      can::BusFrame f;
      fw::DecodedFrame d;
      if (bus_->receive(f, std::chrono::milliseconds(2)) &&
          fw::decode(f.frame, kNode, d) == fw::FrameStatus::Accepted &&
          d.message->command == static_cast<std::uint8_t>(fw::Command::ParameterRead)) {
        bus_->send(frame(fw::Command::ParameterValue,
                         {d.integer(fw::signal::ParameterRead::index), 0x1234}));
      }
      if (std::chrono::steady_clock::now() >= beat) {
        bus_->send(frame(fw::Command::Heartbeat,
                         {static_cast<std::int64_t>(firmware::DriveState::Ready), 0}));
        beat += std::chrono::milliseconds(10);
      }
    }
  }
  std::unique_ptr<can::CanBus> bus_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST(DriveSession, TakesTheDrivesFramesAndAnotherDrivesAsNone) {
  const std::string bus = udp_bus(0);
  ScriptedDrive drive(bus);
  DriveSession session(bus, kNode, "");
  const auto other_node = can::open_bus(bus);
  can::BusFrame theirs;
  ASSERT_TRUE(fw::encode_raw(fw::Command::PositionSetpoint, kNode + 1, {0}, theirs.frame));
  other_node->send(theirs);  // a host commanding another drive: not this run's business
  for (int k = 0; k < 5; ++k) {
    const fw::DecodedFrame d = session.next(std::chrono::milliseconds(500), "in the test");
    EXPECT_EQ(d.message->command, static_cast<std::uint8_t>(fw::Command::Heartbeat));
  }
  const auto s = session.status();
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->state, firmware::DriveState::Ready);
}

TEST(DriveSession, ARequestFromAnotherHostToTheDriveEndsTheRunSayingSo) {
  const std::string bus = udp_bus(1);
  ScriptedDrive drive(bus);
  DriveSession session(bus, kNode, "");
  const auto second_host = can::open_bus(bus);
  second_host->send(frame(fw::Command::DriveCommand,
                          {static_cast<std::int64_t>(fw::DriveCommandAction::Disable)}));
  try {
    for (int k = 0; k < 100; ++k) {
      (void)session.next(std::chrono::milliseconds(500), "during the experiment");
    }
    FAIL() << "another host's DriveCommand went unnoticed";
  } catch (const ExperimentFailed& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("another host on " + bus +
                        " sent the drive (node 1) a DriveCommand "
                        "frame during the experiment"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("stop the other host"), std::string::npos) << what;
  }
}

TEST(DriveSession, ADriveThatFallsSilentEndsTheRunSayingWhen) {
  const std::string bus = udp_bus(2);
  std::optional<ScriptedDrive> drive(std::in_place, bus);
  DriveSession session(bus, kNode, "");
  drive.reset();
  try {
    for (int k = 0; k < 100; ++k) {
      (void)session.next(std::chrono::milliseconds(200), "3 s into the step");
    }
    FAIL() << "the silence went unnoticed";
  } catch (const ExperimentFailed& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "the drive fell silent 3 s into the step (200 ms without a frame)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace slimo::cli
