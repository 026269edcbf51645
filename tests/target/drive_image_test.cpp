// The plain drive image (slimo-mps2-an386-drive.elf, hal/mps2_an386/drive_main.cpp) in QEMU:
// the drive's CAN node on the board's own T_E tick, no SIL bridge. A host tool talks to it
// over SLCAN as it would to a real board: a parameter read and the board's status, a
// parameter download, an enable and a set point; the board answers with the heartbeat at the
// protocol's period and the telemetry, paced by its timer in QEMU's virtual time (read from
// QEMU's monitor).
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "can/bus_factory.hpp"
#include "can/drive_requests.hpp"
#include "can/protocol_catalog.hpp"
#include "firmware/protocol/signal_codec.hpp"
#include "firmware/supervisor.hpp"
#include "identification/steps_experiment.hpp"
#include "sil/pil/qemu_target.hpp"
#include "tests/support/firmware_sets.hpp"

namespace slimo {
namespace {

namespace fw = firmware::protocol;
using Clock = std::chrono::steady_clock;
using Raw = can::RawSignals;

const std::filesystem::path kImage =
    std::filesystem::path(SLIMO_TARGET_IMAGE_DIR) / "slimo-mps2-an386-drive.elf";

// QEMU's human monitor on a unix socket: stops and continues the virtual machine and reads
// its virtual clock from the 100 Hz counter of the AN386's FPGA registers (FPGAIO CLK100HZ at
// 0x4002_8014, which QEMU derives from the virtual clock). With -icount sleep=off
// (QemuTarget) the virtual clock
// jumps to the next timer deadline while the board sleeps: the host's clock says nothing
// about the board's time, this counter does.
class Monitor {
 public:
  explicit Monitor(const std::filesystem::path& socket) {
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::strncpy(a.sun_path, socket.c_str(), sizeof(a.sun_path) - 1);
    for (int attempt = 0; attempt < 50 && fd_ < 0; ++attempt) {  // QEMU may still be starting
      fd_ = ::socket(AF_UNIX, SOCK_STREAM, 0);
      if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0) {
        ::close(fd_);
        fd_ = -1;
        ::usleep(100'000);
      }
    }
    if (fd_ < 0) {
      throw std::runtime_error("no QEMU monitor at " + socket.string());
    }
    (void)until_prompt();  // the banner
  }
  Monitor(const Monitor&) = delete;
  Monitor& operator=(const Monitor&) = delete;
  ~Monitor() { ::close(fd_); }

  void stop() { (void)command("stop"); }
  void cont() { (void)command("cont"); }

  // The 100 Hz counter: virtual time in hundredths of a second, modulo 2^32.
  std::uint32_t hundredths() {
    const std::string out = command("xp /1wx 0x40028014");  // FPGAIO CLK100HZ
    const std::string value = "0000000040028014: 0x";
    const auto at = out.find(value);
    if (at == std::string::npos) {
      throw std::runtime_error("the QEMU monitor did not read the 100 Hz counter: " + out);
    }
    return static_cast<std::uint32_t>(std::stoul(out.substr(at + value.size(), 8), nullptr, 16));
  }

 private:
  std::string command(const std::string& line) {
    const std::string text = line + "\n";
    if (::write(fd_, text.data(), text.size()) != static_cast<ssize_t>(text.size())) {
      throw std::runtime_error("cannot write to the QEMU monitor");
    }
    return until_prompt();
  }

  // The monitor's output up to its next prompt (the echo of a command has none).
  std::string until_prompt() {
    std::string out;
    char c = 0;
    while (out.find("(qemu) ") == std::string::npos && ::read(fd_, &c, 1) == 1) {
      out += c;
    }
    return out;
  }

  int fd_ = -1;
};

// QEMU with the drive image, its monitor, and the host's bus to the board.
struct DriveBoard {
  std::filesystem::path socket = std::filesystem::temp_directory_path() /
                                 ("slimo-drive-monitor-" + std::to_string(::getpid()) + ".sock");
  pil::QemuTarget target{settings(socket)};
  std::unique_ptr<can::CanBus> bus = can::open_bus(target.bus());
  Monitor monitor{socket};
  can::RequestSettings requests;

  DriveBoard() { can::await_controller(*bus, requests); }
  DriveBoard(const DriveBoard&) = delete;
  DriveBoard& operator=(const DriveBoard&) = delete;
  ~DriveBoard() {
    std::error_code ignored;
    std::filesystem::remove(socket, ignored);
  }

  static pil::QemuSettings settings(const std::filesystem::path& monitor) {
    pil::QemuSettings q;
    q.image = kImage;
    q.extra_args = {"-monitor", "unix:" + monitor.string() + ",server=on,wait=off"};
    return q;
  }
};

// The node's frames of command c, appended to `out` until there are `count` or none has come
// for `quiet` (the board stopped, or sends no more), at most 10 s.
void collect(can::CanBus& bus, std::uint8_t node, fw::Command c, std::size_t count,
             std::chrono::milliseconds quiet, std::vector<fw::DecodedFrame>& out) {
  const auto until = Clock::now() + std::chrono::seconds(10);
  can::BusFrame f;
  while (out.size() < count && Clock::now() < until && bus.receive(f, quiet)) {
    fw::DecodedFrame d;
    if (fw::decode(f.frame, node, d) == fw::FrameStatus::Accepted &&
        d.message->command == static_cast<std::uint8_t>(c)) {
      out.push_back(d);
    }
  }
}

// The frames of command c the board sends over a stretch of its virtual time (at least
// `count` of them), from one stop of the virtual machine to the next: the frames sent before
// each stop are read while it is stopped.
struct Stretch {
  std::vector<fw::DecodedFrame> frames;
  double seconds = 0.0;  // of virtual time
};

Stretch frames_over_virtual_time(DriveBoard& b, fw::Command c, std::size_t count) {
  constexpr std::chrono::milliseconds kQuiet(300);
  std::vector<fw::DecodedFrame> before;
  b.monitor.stop();
  collect(*b.bus, b.requests.node_id, c, SIZE_MAX, kQuiet, before);
  const std::uint32_t start = b.monitor.hundredths();
  b.monitor.cont();
  Stretch s;
  collect(*b.bus, b.requests.node_id, c, count, std::chrono::seconds(2), s.frames);
  b.monitor.stop();
  collect(*b.bus, b.requests.node_id, c, SIZE_MAX, kQuiet, s.frames);
  s.seconds = static_cast<double>(b.monitor.hundredths() - start) / 100.0;  // wraps
  b.monitor.cont();
  return s;
}

void send(DriveBoard& b, fw::Command c, const Raw& raw) {
  can::send_request(*b.bus, b.requests.node_id, c, raw, 0);
}

TEST(DriveImage, AnswersAParameterReadAndItsBoardStatus) {
  DriveBoard b;
  const auto word = can::ask(*b.bus, b.requests, fw::Command::ParameterRead, Raw{0},
                             fw::Command::ParameterValue, 0, {});
  ASSERT_TRUE(word);
  EXPECT_EQ(word->integer(fw::signal::ParameterValue::index), 0);
  EXPECT_EQ(word->integer(fw::signal::ParameterValue::word), 0) << "no set on a fresh board";
  const auto status = can::ask(*b.bus, b.requests, fw::Command::BoardStatusRequest, {},
                               fw::Command::BoardStatus, 0, {});
  ASSERT_TRUE(status);
  EXPECT_EQ(status->integer(fw::signal::BoardStatus::stack_size), 4096);
  EXPECT_GT(status->integer(fw::signal::BoardStatus::stack_used), 0);
  EXPECT_EQ(status->integer(fw::signal::BoardStatus::processor_fault), 0);
  EXPECT_EQ(status->integer(fw::signal::BoardStatus::timer_khz), 25000);
  // Without a set there is no T_E: the drive does not step, so no heartbeat comes however
  // much virtual time passes.
  const Stretch idle = frames_over_virtual_time(b, fw::Command::Heartbeat, 1);
  EXPECT_TRUE(idle.frames.empty());
  EXPECT_GT(idle.seconds, 1.0);
}

// The heartbeat is due every cycle_ms of the drive's time (steps x T_E): that many of them
// over a stretch of virtual time only when the T_E tick paces the steps (within one at each
// end of the stretch).
TEST(DriveImage, TakesASetAndAnEnableAndHeartbeatsAtTheProtocolsPeriod) {
  DriveBoard b;
  const auto set = testing::firmware_set(testing::bench_spec());
  can::download_parameters(*b.bus, b.requests, set, {});
  const firmware::ParameterSet back = can::read_parameters(*b.bus, b.requests, 0, {});
  EXPECT_EQ(std::memcmp(&back, &set, sizeof(set)), 0) << "the set read back is the one sent";
  const auto enabled = can::ask(
      *b.bus, b.requests, fw::Command::DriveCommand,
      Raw{static_cast<std::int64_t>(fw::DriveCommandAction::Enable)}, fw::Command::Heartbeat, 0, {},
      [](const fw::DecodedFrame& d) { return d.integer(fw::signal::Heartbeat::state) != 0; });
  ASSERT_TRUE(enabled);

  const Stretch beats = frames_over_virtual_time(b, fw::Command::Heartbeat, 20);
  ASSERT_GE(beats.frames.size(), 20U);
  for (const auto& d : beats.frames) {
    EXPECT_EQ(d.integer(fw::signal::Heartbeat::state),
              static_cast<std::int64_t>(firmware::DriveState::Ready));
    EXPECT_EQ(d.integer(fw::signal::Heartbeat::fault), 0);
    EXPECT_EQ(d.integer(fw::signal::Heartbeat::bridge_enabled), 1);
  }
  const double period = 1e-3 * can::source_of(*fw::message_of(fw::Command::Heartbeat)).cycle_ms;
  EXPECT_NEAR(static_cast<double>(beats.frames.size()), beats.seconds / period, 1.5)
      << beats.seconds << " s of virtual time";
}

// A set point runs the drive: each tick it reads the board's encoders (at rest), runs the
// control step and writes its DAC; the telemetry shows the position it read and the current
// reference it wrote, at the configured period of virtual time.
TEST(DriveImage, RunsToASetPointOnItsTick) {
  DriveBoard b;
  can::download_parameters(*b.bus, b.requests, testing::firmware_set(testing::bench_spec()), {});
  send(b, fw::Command::DriveCommand,
       Raw{static_cast<std::int64_t>(fw::DriveCommandAction::Enable)});
  const auto* sp = fw::message_of(fw::Command::PositionSetpoint);
  send(b, fw::Command::PositionSetpoint,
       Raw{fw::raw_of(sp->signals[fw::signal::PositionSetpoint::setpoint], 0.04F)});
  const auto running = can::ask(*b.bus, b.requests, fw::Command::TelemetryConfig, Raw{10},
                                fw::Command::Heartbeat, 0, {}, [](const fw::DecodedFrame& d) {
                                  return d.integer(fw::signal::Heartbeat::state) ==
                                         static_cast<std::int64_t>(firmware::DriveState::Running);
                                });
  ASSERT_TRUE(running) << "the set point did not start the drive";

  const Stretch t = frames_over_virtual_time(b, fw::Command::Telemetry, 50);
  ASSERT_GE(t.frames.size(), 50U);
  for (const auto& d : t.frames) {
    EXPECT_EQ(d.value(fw::signal::Telemetry::position), 0.0F) << "the encoders at rest";
    EXPECT_GT(d.value(fw::signal::Telemetry::current_reference), 0.0F) << "toward the set point";
  }
  // The 100 Hz counter reads each end of the stretch to within one 10 ms telemetry period,
  // and a frame may be in flight on the UART when the machine stops: within 3 frames of 64
  // (a tick at half speed would be 32 off).
  EXPECT_NEAR(static_cast<double>(t.frames.size()), t.seconds / 0.010, 3.0)
      << t.seconds << " s of virtual time";
}

// An identification on the board's tick: staged and started by frames as a host tool does
// it, the square wave of current steps written to its DAC at every T_E (the encoders at rest,
// so the centring adds nothing) and streamed step by step; then READY again.
TEST(DriveImage, RunsAnIdentificationOnItsTickAndStreamsEveryStep) {
  DriveBoard b;
  can::download_parameters(*b.bus, b.requests, testing::firmware_set(testing::bench_spec()), {});
  const auto ready = can::ask(*b.bus, b.requests, fw::Command::DriveCommand,
                              Raw{static_cast<std::int64_t>(fw::DriveCommandAction::Enable)},
                              fw::Command::Heartbeat, 0, {}, [](const fw::DecodedFrame& d) {
                                return d.integer(fw::signal::Heartbeat::state) ==
                                       static_cast<std::int64_t>(firmware::DriveState::Ready);
                              });
  ASSERT_TRUE(ready);
  // 300 steps, the sign changing every 10.
  const firmware::IdentificationSet set = identification::steps_experiment({.amplitude = 0.25F,
                                                                            .duration = 0.75F,
                                                                            .travel = 0.1F,
                                                                            .speed_limit = 0.5F,
                                                                            .period = 0.05F,
                                                                            .k_p = 5.0F,
                                                                            .k_d = 0.0F});
  can::start_identification(*b.bus, b.requests, set, {});
  std::vector<fw::DecodedFrame> samples;
  collect(*b.bus, b.requests.node_id, fw::Command::IdentificationSample, 300,
          std::chrono::seconds(2), samples);
  ASSERT_EQ(samples.size(), 300U);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    EXPECT_EQ(samples[k].integer(fw::signal::IdentificationSample::sequence),
              static_cast<std::int64_t>(k % 256))
        << "one sample per step, none lost";
    EXPECT_EQ(samples[k].integer(fw::signal::IdentificationSample::motor_counts), 0);
    EXPECT_NEAR(samples[k].value(fw::signal::IdentificationSample::current_reference),
                (k / 10) % 2 == 0 ? 0.25F : -0.25F, 1e-3F)
        << k;
  }
  std::vector<fw::DecodedFrame> beats;
  collect(*b.bus, b.requests.node_id, fw::Command::Heartbeat, 1, std::chrono::seconds(2), beats);
  ASSERT_EQ(beats.size(), 1U);
  EXPECT_EQ(beats[0].integer(fw::signal::Heartbeat::state),
            static_cast<std::int64_t>(firmware::DriveState::Ready));
  EXPECT_EQ(beats[0].integer(fw::signal::Heartbeat::fault), 0);
}

}  // namespace
}  // namespace slimo
