// The UDP multicast bus in python-can's wire format: our datagrams decode back exactly, a
// node does not hear itself, two nodes hear each other, refused datagrams are counted by
// reason (dlc = 255, dlc not the data's length, is_fd, not msgpack, wrong types, too long), and
// python-can's udp_multicast interface (the real one, from Debian's python3-can) receives
// what we send and sends what we receive.
#include <unistd.h>

#include <cstdio>
#include <functional>
#include <future>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <msgpack.hpp>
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
    ASSERT_EQ(can::decode_datagram(d.data(), d.size(), back), can::DatagramStatus::Accepted);
    EXPECT_EQ(back, f);
  }
}

using Packer = msgpack::packer<msgpack::sbuffer>;

// python-can's datagram of the data frame 0x123#0102, with `key`'s value packed by `value`
// instead, or the key left out when `value` is empty.
std::vector<std::uint8_t> datagram_with(const std::string& key,
                                        const std::function<void(Packer&)>& value) {
  const std::vector<std::pair<std::string, std::function<void(Packer&)>>> fields = {
      {"timestamp", [](Packer& p) { p.pack_double(1.5); }},
      {"arbitration_id", [](Packer& p) { p.pack(0x123U); }},
      {"is_extended_id", [](Packer& p) { p.pack(false); }},
      {"is_remote_frame", [](Packer& p) { p.pack(false); }},
      {"is_error_frame", [](Packer& p) { p.pack(false); }},
      {"channel", [](Packer& p) { p.pack_nil(); }},
      {"dlc", [](Packer& p) { p.pack(2U); }},
      {"data", [](Packer& p) { p.pack_bin(2), p.pack_bin_body("\x01\x02", 2); }},
      {"is_fd", [](Packer& p) { p.pack(false); }},
      {"bitrate_switch", [](Packer& p) { p.pack(false); }},
      {"error_state_indicator", [](Packer& p) { p.pack(false); }}};
  msgpack::sbuffer buffer;
  Packer p(buffer);
  p.pack_map(static_cast<std::uint32_t>(fields.size() - (value ? 0 : 1)));
  for (const auto& [name, pack] : fields) {
    if (name == key && !value) {
      continue;
    }
    p.pack(name);
    (name == key ? value : pack)(p);
  }
  return {buffer.data(), buffer.data() + buffer.size()};
}

struct Junk {
  std::string what;
  std::vector<std::uint8_t> datagram;
  can::DatagramStatus status;
};

std::vector<Junk> junk() {
  using S = can::DatagramStatus;
  const auto bytes = [](std::size_t n) {
    return [n](Packer& p) {
      const std::string b(n, '\x07');
      p.pack_bin(static_cast<std::uint32_t>(n)),
          p.pack_bin_body(b.data(), static_cast<std::uint32_t>(n));
    };
  };
  return {
      {"a valid frame", datagram_with("", {}), S::Accepted},
      {"dlc = 255", datagram_with("dlc", [](Packer& p) { p.pack(255U); }), S::DlcTooLarge},
      {"dlc 3, 2 bytes", datagram_with("dlc", [](Packer& p) { p.pack(3U); }), S::DlcDataMismatch},
      {"9 data bytes", datagram_with("data", bytes(9)), S::DataTooLong},
      {"is_fd", datagram_with("is_fd", [](Packer& p) { p.pack(true); }), S::FdFrame},
      {"is_fd a number", datagram_with("is_fd", [](Packer& p) { p.pack(1); }), S::WrongType},
      {"no dlc", datagram_with("dlc", {}), S::MissingKey},
      {"no is_remote_frame", datagram_with("is_remote_frame", {}), S::MissingKey},
      {"negative id", datagram_with("arbitration_id", [](Packer& p) { p.pack(-5); }), S::WrongType},
      {"id as text", datagram_with("arbitration_id", [](Packer& p) { p.pack("0x123"); }),
       S::WrongType},
      {"data as text", datagram_with("data", [](Packer& p) { p.pack("\x01\x02"); }), S::WrongType},
      {"standard id 0x800", datagram_with("arbitration_id", [](Packer& p) { p.pack(0x800U); }),
       S::IdOutOfRange},
      {"id of 30 bits", datagram_with("arbitration_id", [](Packer& p) { p.pack(0x20000000U); }),
       S::IdOutOfRange},
      {"a msgpack array", {0x93, 1, 2, 3}, S::NotMap},
      {"a cut array", {0x93}, S::NotMsgpack},
      {"a reserved byte", {0xC1}, S::NotMsgpack},
      {"600 bytes", std::vector<std::uint8_t>(600, 0x80), S::TooLong},
  };
}

TEST(UdpBus, EveryRefusedDatagramHasItsReason) {
  for (const auto& j : junk()) {
    BusFrame out;
    out.time_us = -1;
    EXPECT_EQ(can::decode_datagram(j.datagram.data(), j.datagram.size(), out), j.status) << j.what;
    EXPECT_EQ(out.time_us, j.status == can::DatagramStatus::Accepted ? 1500000 : -1) << j.what;
  }
  // Every reason has its name, and the statistics' line shows the reasons that refused some.
  can::RefusedDatagrams r;
  r.by_status[static_cast<std::size_t>(can::DatagramStatus::FdFrame)] = 2;
  r.by_status[static_cast<std::size_t>(can::DatagramStatus::DlcTooLarge)] = 1;
  EXPECT_EQ(r.by_reason().size(), can::kDatagramStatusCount - 1);
  EXPECT_EQ(can::refusals_text(r.by_reason()), "3 datagrams refused (2 is_fd, 1 dlc_above_8)");
  EXPECT_EQ(can::refusals_text(can::RefusedDatagrams{}.by_reason()), "0 datagrams refused");
}

std::string python(const std::string& args) {
  return "/usr/bin/python3 " + std::string(SLIMO_SOURCE_DIR) + "/tests/can/udp_peer.py " + args;
}

std::string hex(const std::vector<std::uint8_t>& bytes) {
  std::string h;
  for (const auto b : bytes) {
    h += fmt::format("{:02x}", b);
  }
  return h;
}

// Junk from another sender on the group: each datagram counted under its reason, every one
// counted, and the valid frames among them still received.
TEST(UdpBus, ABusCountsWhatItRefusesByReason) {
  can::UdpAddress a = can::parse_udp_address("239.74.163.2");
  a.port = static_cast<std::uint16_t>(35000 + getpid() % 5000);  // no other test's range: junk
  can::UdpMulticastBus bus(a);
  std::string datagrams;
  for (const auto& j : junk()) {
    datagrams.append(" hex:");
    datagrams.append(hex(j.datagram));
  }
  FILE* sender =
      popen(python(fmt::format("junk 239.74.163.2 {} 0.4{}", a.port, datagrams)).c_str(), "r");
  ASSERT_NE(sender, nullptr);
  char line[64] = {};
  ASSERT_NE(fgets(line, sizeof(line), sender), nullptr);  // "ready"
  std::uint64_t frames = 0;
  BusFrame got;
  while (bus.receive(got, 1000ms)) {
    ++frames;
    EXPECT_EQ(got.frame.id, 0x123U);
  }
  ASSERT_NE(fgets(line, sizeof(line), sender), nullptr);
  EXPECT_EQ(pclose(sender), 0);
  const std::uint64_t sent = std::stoull(line);
  const std::uint64_t kinds = junk().size();
  ASSERT_GE(sent, 2 * kinds) << "the sender sent too few for every reason twice";
  EXPECT_EQ(frames + bus.refused().total(), sent);
  for (const auto& j : junk()) {
    if (j.status != can::DatagramStatus::Accepted) {
      EXPECT_GE(bus.refused().by_status[static_cast<std::size_t>(j.status)], 1U) << j.what;
    }
  }
  EXPECT_EQ(bus.refused().by_status[0], 0U);
  EXPECT_GE(frames, 1U);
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
