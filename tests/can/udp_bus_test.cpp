// The UDP multicast bus in python-can's wire format: our datagrams decode back exactly, a
// node does not hear itself, two nodes hear each other, malformed datagrams are counted, and
// python-can's udp_multicast interface (the real one, from Debian's python3-can) receives
// what we send and sends what we receive.
#include <unistd.h>

#include <cstdio>
#include <future>
#include <thread>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "can/udp_bus.hpp"

namespace slimo {
namespace {

using can::BusFrame;
using namespace std::chrono_literals;

// A port of its own per test process, so that parallel tests do not hear each other.
std::uint16_t test_port() {
  return static_cast<std::uint16_t>(45000 + getpid() % 5000);
}

std::vector<BusFrame> sample_frames() {
  std::vector<BusFrame> v;
  BusFrame a{1500000, {}};
  a.frame.id = 0x123;
  a.frame.length = 3;
  a.frame.data = {1, 2, 3};
  BusFrame b{2000000, {}};
  b.frame.id = 0x1ABCDEF0;
  b.frame.extended = true;
  b.frame.length = 8;
  b.frame.data = {0xDE, 0xAD, 0xBE, 0xEF, 0, 0xFF, 7, 8};
  BusFrame c{2500000, {}};
  c.frame.id = 0x7FF;
  c.frame.remote = true;
  c.frame.length = 4;
  v = {a, b, c};
  return v;
}

TEST(UdpBus, DatagramsRoundTrip) {
  for (const auto& f : sample_frames()) {
    const auto d = can::encode_datagram(f);
    BusFrame back;
    ASSERT_TRUE(can::decode_datagram(d.data(), d.size(), back));
    EXPECT_EQ(back, f);
  }
  const std::uint8_t junk[] = {0x93, 1, 2, 3};  // a msgpack array, not a map
  BusFrame out;
  EXPECT_FALSE(can::decode_datagram(junk, sizeof(junk), out));
  EXPECT_FALSE(can::decode_datagram(junk, 1, out));
}

TEST(UdpBus, AddressForms) {
  EXPECT_EQ(can::parse_udp_address("").group, "239.74.163.2");
  EXPECT_EQ(can::parse_udp_address("239.1.2.3:5000").port, 5000);
  const auto v6 = can::parse_udp_address("[ff15::1]:6000");
  EXPECT_TRUE(v6.ipv6);
  EXPECT_EQ(v6.port, 6000);
  EXPECT_TRUE(can::parse_udp_address(can::kUdpMulticastIPv6).ipv6);
  EXPECT_THROW((void)can::parse_udp_address("10.0.0.1"), std::invalid_argument);
  EXPECT_THROW((void)can::parse_udp_address("239.1.2.3:70000"), std::invalid_argument);
}

TEST(UdpBus, TwoNodesHearEachOtherNotThemselves) {
  for (const std::string group : {"239.74.163.2", "ff15:7079:7468:6f6e:6465:6d6f:6d63:6173"}) {
    can::UdpAddress a = can::parse_udp_address(group);
    a.port = test_port();
    can::UdpMulticastBus one(a), two(a);
    for (const auto& f : sample_frames()) {
      one.send(f);
    }
    BusFrame got;
    for (const auto& f : sample_frames()) {
      ASSERT_TRUE(two.receive(got, 1000ms)) << group;
      EXPECT_EQ(got, f);
    }
    EXPECT_FALSE(one.receive(got, 100ms)) << "a node heard itself on " << group;
  }
}

std::string python(const std::string& args) {
  return "/usr/bin/python3 " + std::string(SLIMO_SOURCE_DIR) + "/tests/can/udp_peer.py " + args;
}

TEST(UdpBus, PythonCanReceivesWhatWeSend) {
  const auto port = test_port() + 1;
  FILE* peer = popen(python(fmt::format("listen 239.74.163.2 {} 3 10", port)).c_str(), "r");
  ASSERT_NE(peer, nullptr);
  char line[4096] = {};
  ASSERT_NE(fgets(line, sizeof(line), peer), nullptr);  // "ready"
  ASSERT_EQ(std::string(line), "ready\n") << "python-can did not start (python3-can?)";
  can::UdpAddress a = can::parse_udp_address("239.74.163.2");
  a.port = static_cast<std::uint16_t>(port);
  can::UdpMulticastBus bus(a);
  for (const auto& f : sample_frames()) {
    bus.send(f);
  }
  ASSERT_NE(fgets(line, sizeof(line), peer), nullptr);
  EXPECT_EQ(pclose(peer), 0);
  const auto got = nlohmann::json::parse(line);
  ASSERT_EQ(got.size(), 3U) << line;
  EXPECT_EQ(got[0]["id"], 0x123);
  EXPECT_EQ(got[0]["data"], "010203");
  EXPECT_EQ(got[1]["ext"], true);
  EXPECT_EQ(got[1]["data"], "DEADBEEF00FF0708");
  EXPECT_EQ(got[2]["rtr"], true);
  EXPECT_EQ(got[2]["dlc"], 4);
}

TEST(UdpBus, WeReceiveWhatPythonCanSends) {
  const auto port = test_port() + 2;
  can::UdpAddress a = can::parse_udp_address("239.74.163.2");
  a.port = static_cast<std::uint16_t>(port);
  can::UdpMulticastBus bus(a);
  const std::string frames =
      R"('[{"id": 801, "data": "0102", "ext": false, "rtr": false},)"
      R"( {"id": 305419896, "data": "", "ext": true, "rtr": true, "dlc": 2}]')";
  auto sender = std::async(std::launch::async, [&] {
    return std::system(python(fmt::format("send 239.74.163.2 {} {}", port, frames)).c_str());
  });
  BusFrame got;
  ASSERT_TRUE(bus.receive(got, 10000ms));
  EXPECT_EQ(got.frame.id, 801U);
  EXPECT_EQ(got.frame.length, 2);
  EXPECT_EQ(got.frame.data[1], 2);
  ASSERT_TRUE(bus.receive(got, 5000ms));
  EXPECT_TRUE(got.frame.extended);
  EXPECT_TRUE(got.frame.remote);
  EXPECT_EQ(got.frame.id, 305419896U);
  EXPECT_EQ(sender.get(), 0);
}

}  // namespace
}  // namespace slimo
