// The SLCAN transport (can/slcan_bus.hpp) over a pty and over TCP: a peer on the other
// side that uses the firmware's codec (as the drive in QEMU will), the real python-can 4.x
// `slcan` interface from Debian's python3-can (frames both ways, ids and data exactly), a TCP
// client that waits for a late serial server as QEMU's -serial tcp:..,server=on is, and the
// errors: a refused connection within the bound, a peer that has gone, malformed lines.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <pty.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <future>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "can/bus_factory.hpp"
#include "can/slcan_bus.hpp"
#include "firmware/protocol/slcan.hpp"
#include "tests/support/can_frames.hpp"

namespace slimo {
namespace {

namespace fw = firmware::protocol;
using can::BusFrame;
using namespace std::chrono_literals;

std::int64_t realtime_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

using testing::frame;  // tests/support/can_frames.hpp
using testing::remote;

std::vector<fw::CanFrame> sample_frames() {
  return {frame(0x123, {0x11, 0x22}),
          frame(0x1ABCDEF0, {0xDE, 0xAD, 0xBE, 0xEF, 0, 0xFF, 7, 8}, true),
          remote(0x7FF, 4),
          frame(0x000, {}),
          frame(0x1FFFFFFF, {0x5A}, true),
          remote(0x0, 0, true)};
}

// Both ends of a pty; the slave keeps its default (cooked) settings until someone changes them.
struct Pty {
  Pty() {
    char name[128] = {};
    if (::openpty(&master, &slave, name, nullptr, nullptr) != 0) {
      ADD_FAILURE() << "openpty failed";
    }
    slave_path = name;
  }
  ~Pty() {
    for (const int fd : {master, slave}) {
      if (fd >= 0) {
        ::close(fd);
      }
    }
  }
  int master = -1;
  int slave = -1;
  std::string slave_path;
};

// The other end of the stream, speaking through the firmware's codec as the drive will.
class Peer {
 public:
  explicit Peer(int fd) : fd_(fd) {}

  // The next `count` lines the bus wrote (any kind), within the timeout.
  std::vector<fw::SlcanLine> lines(std::size_t count, std::chrono::milliseconds timeout = 5s) {
    std::vector<fw::SlcanLine> got;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (got.size() < count && std::chrono::steady_clock::now() < deadline) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0 || (p.revents & POLLIN) == 0) {
        continue;
      }
      char c = 0;
      if (::read(fd_, &c, 1) != 1) {
        break;
      }
      if (auto line = decoder_.feed(c)) {
        got.push_back(*line);
      }
    }
    return got;
  }

  void write(const std::string& bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
      if (n < 0 && errno == EAGAIN) {
        pollfd p{fd_, POLLOUT, 0};
        (void)::poll(&p, 1, 100);
        continue;
      }
      ASSERT_GT(n, 0) << std::strerror(errno);
      done += static_cast<std::size_t>(n);
    }
  }

  void send(const fw::CanFrame& f) { write(line(f)); }

  static std::string line(const fw::CanFrame& f) {
    std::array<char, fw::kSlcanMaxLine> out{};
    return {out.data(), fw::encode_slcan(f, out)};
  }

  // Answers a line as a node does (\r, z\r, BEL ...).
  void answer(const fw::SlcanLine& l) {
    std::array<char, 16> out{};
    write(std::string(out.data(), fw::encode_slcan_reply(l, true, {}, out)));
  }

 private:
  int fd_;
  fw::SlcanDecoder decoder_;
};

// The opening sequence: C, S8, O.
void expect_opening(Peer& peer) {
  const auto open = peer.lines(3);
  ASSERT_EQ(open.size(), 3U);
  EXPECT_EQ(open[0].kind, fw::SlcanKind::Command);
  EXPECT_EQ(open[0].command, fw::SlcanCommand::Close);
  EXPECT_EQ(open[1].command, fw::SlcanCommand::Bitrate);
  EXPECT_EQ(open[1].argument, 8U);
  EXPECT_EQ(open[2].command, fw::SlcanCommand::Open);
  for (const auto& l : open) {
    peer.answer(l);
  }
}

// Frames both ways between a bus and a peer that answers like a device and adds noise.
void exchange(can::SlcanBus& bus, Peer& peer) {
  for (const auto& f : sample_frames()) {
    bus.send({0, f});
  }
  const auto sent = peer.lines(sample_frames().size());
  ASSERT_EQ(sent.size(), sample_frames().size());
  for (std::size_t k = 0; k < sent.size(); ++k) {
    ASSERT_EQ(sent[k].kind, fw::SlcanKind::Frame);
    EXPECT_EQ(sent[k].frame, sample_frames()[k]);
    peer.answer(sent[k]);  // z\r or Z\r
  }
  // Back: the frames with their ids changed, among lines that are not frames.
  std::vector<fw::CanFrame> back;
  for (auto f : sample_frames()) {
    f.id ^= 1;
    back.push_back(f);
  }
  const std::int64_t before = realtime_us();
  peer.write("\a");                           // a BEL: skipped
  peer.write("x123\r");                       // malformed: counted
  peer.write("t12\r");                        // malformed
  peer.write(std::string(100, '5') + "\r");   // malformed (too long)
  peer.write(Peer::line(back[0]) + "\n");     // \r\n
  std::array<char, fw::kSlcanMaxLine> out{};  // with a Z1 time stamp
  peer.write(std::string(out.data(), fw::encode_slcan(back[1], 1234, out)));
  for (std::size_t k = 2; k < back.size(); ++k) {
    peer.send(back[k]);
  }
  for (const auto& expected : back) {
    BusFrame got;
    ASSERT_TRUE(bus.receive(got, 2000ms));
    EXPECT_EQ(got.frame, expected);
    EXPECT_GE(got.time_us, before - 1000);  // stamped on arrival, with the host's clock
    EXPECT_LE(got.time_us, realtime_us() + 1000);
  }
  BusFrame none;
  EXPECT_FALSE(bus.receive(none, 50ms));
  EXPECT_EQ(bus.malformed(), 3U);
  EXPECT_EQ(bus.counters().frames, back.size());
  // 3 acks of the opening, a z/Z per frame sent, the BEL.
  EXPECT_EQ(bus.skipped(), 3U + sample_frames().size() + 1U);
}

TEST(SlcanBus, EndpointForms) {
  const auto tcp = can::parse_slcan_endpoint("tcp:127.0.0.1:5555");
  EXPECT_TRUE(tcp.tcp);
  EXPECT_EQ(tcp.host, "127.0.0.1");
  EXPECT_EQ(tcp.port, 5555);
  EXPECT_EQ(can::parse_slcan_endpoint("tcp:localhost:1").host, "localhost");
  const auto v6 = can::parse_slcan_endpoint("tcp:[::1]:6000");
  EXPECT_EQ(v6.host, "::1");
  EXPECT_EQ(v6.port, 6000);
  const auto dev = can::parse_slcan_endpoint("/dev/ttyACM0");
  EXPECT_FALSE(dev.tcp);
  EXPECT_EQ(dev.path, "/dev/ttyACM0");
  EXPECT_EQ(dev.baud, 115200U);
  const auto fast = can::parse_slcan_endpoint("/dev/ttyUSB1@921600");
  EXPECT_EQ(fast.path, "/dev/ttyUSB1");
  EXPECT_EQ(fast.baud, 921600U);
  for (const std::string bad :
       {"tcp:host", "tcp::5000", "tcp:h:0", "tcp:h:65536", "tcp:h:x", "tcp:::1:5000",
        "tcp:[::1]5000", "tcp:[::1]", "", "/dev/ttyUSB0@1234"}) {
    EXPECT_THROW((void)can::parse_slcan_endpoint(bad), std::invalid_argument) << bad;
  }
  try {
    (void)can::open_bus("slcan:");
    ADD_FAILURE() << "slcan: opened";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("slcan:tcp:HOST:PORT"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("slcan:PATH"), std::string::npos) << e.what();
  }
}

TEST(SlcanBus, PtyPeerWithTheFirmwareCodec) {
  Pty pty;
  Peer peer(pty.slave);
  {
    can::SlcanBus bus(::dup(pty.master), "pty");
    // The slave was cooked (echo, CR to LF); the bus made the line raw.
    termios t{};
    ASSERT_EQ(::tcgetattr(pty.slave, &t), 0);
    EXPECT_EQ(t.c_lflag & (ECHO | ICANON), 0U);
    EXPECT_EQ(t.c_iflag & ICRNL, 0U);
    expect_opening(peer);
    exchange(bus, peer);
    fw::CanFrame error;
    error.error = true;
    EXPECT_THROW(bus.send({0, error}), std::invalid_argument);
    EXPECT_THROW(bus.send({0, frame(0x800, {})}), std::invalid_argument);
  }
  const auto close = peer.lines(1);  // the bus closes the channel when it goes
  ASSERT_EQ(close.size(), 1U);
  EXPECT_EQ(close[0].command, fw::SlcanCommand::Close);
}

TEST(SlcanBus, DevicePathThroughOpenBus) {
  Pty pty;
  ::close(pty.slave);  // the bus opens the slave by its name, as slcan:/dev/pts/N
  pty.slave = -1;
  Peer peer(pty.master);
  const auto bus = can::open_bus("slcan:" + pty.slave_path);
  auto* slcan = dynamic_cast<can::SlcanBus*>(bus.get());
  ASSERT_NE(slcan, nullptr);
  EXPECT_EQ(slcan->name(), "slcan:" + pty.slave_path);
  expect_opening(peer);
  exchange(*slcan, peer);
  EXPECT_THROW((void)can::open_bus("slcan:/nonexistent/tty0"), std::system_error);
}

TEST(SlcanBus, BurstsLargerThanThePtyBufferBothWays) {
  Pty pty;
  Peer peer(pty.slave);
  can::SlcanBus bus(::dup(pty.master), "pty");
  ASSERT_EQ(peer.lines(3).size(), 3U);
  constexpr std::uint32_t kFrames = 3000;  // about 80 kB: the pty holds a few kB
  auto reader = std::async(std::launch::async, [&] {
    const auto got = peer.lines(kFrames, 20s);
    std::uint32_t in_order = 0;
    for (std::uint32_t k = 0; k < got.size(); ++k) {
      in_order += got[k].kind == fw::SlcanKind::Frame && got[k].frame.id == k % 0x800 &&
                  got[k].frame.data[7] == static_cast<std::uint8_t>(k);
    }
    return in_order;
  });
  for (std::uint32_t k = 0; k < kFrames; ++k) {
    bus.send({0, frame(k % 0x800, {1, 2, 3, 4, 5, 6, 7, static_cast<std::uint8_t>(k)})});
  }
  EXPECT_EQ(reader.get(), kFrames);
  // The other way: the peer writes everything at once; lines straddle the bus's reads.
  std::string burst;
  for (std::uint32_t k = 0; k < kFrames; ++k) {
    burst += Peer::line(
        frame(k, {static_cast<std::uint8_t>(k >> 8), static_cast<std::uint8_t>(k)}, true));
  }
  auto writer = std::async(std::launch::async, [&] { peer.write(burst); });
  for (std::uint32_t k = 0; k < kFrames; ++k) {
    BusFrame got;
    ASSERT_TRUE(bus.receive(got, 5000ms)) << k;
    ASSERT_EQ(got.frame.id, k);
    ASSERT_EQ(got.frame.data[1], static_cast<std::uint8_t>(k));
  }
  writer.get();
  EXPECT_EQ(bus.malformed(), 0U);
}

TEST(SlcanBus, APeerThatHasGoneIsAnError) {
  Pty pty;
  can::SlcanBus bus(::dup(pty.master), "pty");
  ::close(pty.slave);
  pty.slave = -1;
  BusFrame got;
  EXPECT_THROW((void)bus.receive(got, 1000ms), std::runtime_error);
}

// python-can's slcan interface on the slave side; the peer script is in tests/can.
std::string python(const std::string& args) {
  return "/usr/bin/python3 " + std::string(SLIMO_SOURCE_DIR) + "/tests/can/slcan_peer.py " + args;
}

TEST(SlcanBus, PythonCanReceivesWhatWeSend) {
  Pty pty;
  can::SlcanBus bus(::dup(pty.master), "pty");
  const std::size_t count = sample_frames().size();
  FILE* peer = popen(python(fmt::format("listen {} {} 10", pty.slave_path, count)).c_str(), "r");
  ASSERT_NE(peer, nullptr);
  char line[8192] = {};
  ASSERT_NE(fgets(line, sizeof(line), peer), nullptr);
  ASSERT_EQ(std::string(line), "ready\n") << "python-can's slcan did not start (python3-can, "
                                             "python3-serial: toolchain/setup.sh)";
  for (const auto& f : sample_frames()) {
    bus.send({0, f});
  }
  ASSERT_NE(fgets(line, sizeof(line), peer), nullptr);
  EXPECT_EQ(pclose(peer), 0);
  const auto got = nlohmann::json::parse(line);
  ASSERT_EQ(got.size(), count) << line;
  EXPECT_EQ(got[0], nlohmann::json::parse(
                        R"({"id": 291, "data": "1122", "ext": false, "rtr": false, "dlc": 2})"));
  EXPECT_EQ(got[1], nlohmann::json::parse(R"({"id": 448585456, "data": "DEADBEEF00FF0708",
                                              "ext": true, "rtr": false, "dlc": 8})"));
  EXPECT_EQ(got[2], nlohmann::json::parse(
                        R"({"id": 2047, "data": "", "ext": false, "rtr": true, "dlc": 4})"));
  EXPECT_EQ(got[3], nlohmann::json::parse(
                        R"({"id": 0, "data": "", "ext": false, "rtr": false, "dlc": 0})"));
  EXPECT_EQ(got[4], nlohmann::json::parse(
                        R"({"id": 536870911, "data": "5A", "ext": true, "rtr": false, "dlc": 1})"));
  EXPECT_EQ(got[5],
            nlohmann::json::parse(R"({"id": 0, "data": "", "ext": true, "rtr": true, "dlc": 0})"));
  // python-can opened its end with C, S8, O (4.1: and O again) and closed it with C: lines
  // we skip.
  BusFrame none;
  EXPECT_FALSE(bus.receive(none, 100ms));
  EXPECT_EQ(bus.malformed(), 0U);
  EXPECT_GE(bus.counters().commands, 4U);
}

TEST(SlcanBus, WeReceiveWhatPythonCanSends) {
  Pty pty;
  can::SlcanBus bus(::dup(pty.master), "pty");
  const std::string frames =
      R"('[{"id": 801, "data": "0102", "ext": false, "rtr": false},)"
      R"( {"id": 305419896, "data": "", "ext": true, "rtr": true, "dlc": 2},)"
      R"( {"id": 2047, "data": "FFEEDDCCBBAA9988", "ext": false, "rtr": false},)"
      R"( {"id": 536870911, "data": "", "ext": true, "rtr": false}]')";
  auto sender = std::async(std::launch::async, [&] {
    return std::system(
        python(fmt::format("send {} {} >/dev/null", pty.slave_path, frames)).c_str());
  });
  std::vector<fw::CanFrame> expected = {
      frame(801, {1, 2}), remote(305419896, 2, true),
      frame(0x7FF, {0xFF, 0xEE, 0xDD, 0xCC, 0xBB, 0xAA, 0x99, 0x88}), frame(0x1FFFFFFF, {}, true)};
  for (const auto& f : expected) {
    BusFrame got;
    ASSERT_TRUE(bus.receive(got, 10000ms)) << "python-can sent nothing (python3-can, "
                                              "python3-serial: toolchain/setup.sh)";
    EXPECT_EQ(got.frame, f);
  }
  EXPECT_EQ(sender.get(), 0);
  BusFrame none;
  EXPECT_FALSE(bus.receive(none, 100ms));
  EXPECT_EQ(bus.malformed(), 0U);
  EXPECT_GE(bus.counters().commands, 4U);  // C, S8, O, and C at shutdown
}

// A TCP socket bound to a free loopback port, listening only when told: QEMU's serial server.
struct Server {
  explicit Server(bool ipv6 = false) {
    fd = ::socket(ipv6 ? AF_INET6 : AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (ipv6) {
      sockaddr_in6 a{};
      a.sin6_family = AF_INET6;
      a.sin6_addr = in6addr_loopback;
      bound = ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0;
    } else {
      sockaddr_in a{};
      a.sin_family = AF_INET;
      a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      bound = ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0;
    }
    sockaddr_storage s{};
    socklen_t size = sizeof(s);
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&s), &size);
    port = ntohs(ipv6 ? reinterpret_cast<sockaddr_in6*>(&s)->sin6_port
                      : reinterpret_cast<sockaddr_in*>(&s)->sin_port);
  }
  ~Server() {
    for (const int f : {fd, client}) {
      if (f >= 0) {
        ::close(f);
      }
    }
  }
  // Listens (after a delay) and accepts one client.
  void accept_after(std::chrono::milliseconds delay) {
    std::this_thread::sleep_for(delay);
    ::listen(fd, 1);
    client = ::accept(fd, nullptr, nullptr);
  }
  int fd = -1;
  int client = -1;
  bool bound = false;
  std::uint16_t port = 0;
};

TEST(SlcanBus, TcpClientOfALateServer) {
  Server server;
  ASSERT_TRUE(server.bound);
  auto accepted = std::async(std::launch::async, [&] { server.accept_after(300ms); });
  const auto start = std::chrono::steady_clock::now();
  const auto bus = can::open_bus(fmt::format("slcan:tcp:127.0.0.1:{}", server.port));
  EXPECT_GE(std::chrono::steady_clock::now() - start, 250ms) << "connected before the listen";
  accepted.get();
  ASSERT_GE(server.client, 0);
  auto* slcan = dynamic_cast<can::SlcanBus*>(bus.get());
  ASSERT_NE(slcan, nullptr);
  EXPECT_EQ(slcan->name(), fmt::format("slcan:tcp:127.0.0.1:{}", server.port));
  int nodelay = 0;
  socklen_t size = sizeof(nodelay);
  ASSERT_EQ(::getsockopt(slcan->descriptor(), IPPROTO_TCP, TCP_NODELAY, &nodelay, &size), 0);
  EXPECT_NE(nodelay, 0);
  Peer peer(server.client);
  expect_opening(peer);
  exchange(*slcan, peer);
  // The server closes: an error, not a silent wait.
  ::close(server.client);
  server.client = -1;
  BusFrame got;
  EXPECT_THROW((void)slcan->receive(got, 1000ms), std::runtime_error);
}

TEST(SlcanBus, TcpConnectionRefusedWithinTheBound) {
  Server nobody;  // bound, never listening: every connect is refused
  ASSERT_TRUE(nobody.bound);
  can::SlcanEndpoint e = can::parse_slcan_endpoint(fmt::format("tcp:127.0.0.1:{}", nobody.port));
  can::SlcanOptions o;
  o.connect_timeout = 400ms;
  const auto start = std::chrono::steady_clock::now();
  try {
    can::SlcanBus bus(e, o);
    ADD_FAILURE() << "connected to a port nobody listens on";
  } catch (const std::runtime_error& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find(fmt::format("slcan:tcp:127.0.0.1:{}: cannot connect", nobody.port)),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("within 400 ms"), std::string::npos) << what;
    EXPECT_NE(what.find("Connection refused"), std::string::npos) << what;
  }
  const auto took = std::chrono::steady_clock::now() - start;
  EXPECT_GE(took, 400ms);
  EXPECT_LT(took, 1500ms);
}

TEST(SlcanBus, TcpIpv6Literal) {
  Server server(true);
  if (!server.bound) {
    GTEST_SKIP() << "no IPv6 loopback on this machine";
  }
  auto accepted = std::async(std::launch::async, [&] { server.accept_after(0ms); });
  const auto bus = can::open_bus(fmt::format("slcan:tcp:[::1]:{}", server.port));
  accepted.get();
  ASSERT_GE(server.client, 0);
  auto* slcan = dynamic_cast<can::SlcanBus*>(bus.get());
  ASSERT_NE(slcan, nullptr);
  EXPECT_EQ(slcan->name(), fmt::format("slcan:tcp:[::1]:{}", server.port));
  Peer peer(server.client);
  expect_opening(peer);
  exchange(*slcan, peer);
}

}  // namespace
}  // namespace slimo
