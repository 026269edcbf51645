// The CAN bus over UDP multicast in the wire format of python-can's `udp_multicast`
// interface, so that `python3 -m can.logger -i udp_multicast -c 239.74.163.2`, can.viewer and
// can.player see and feed the SIL's bus unchanged: one msgpack map per datagram with exactly
// python-can's keys (timestamp, arbitration_id, is_extended_id, is_remote_frame,
// is_error_frame, channel, dlc, data as bin, is_fd, bitrate_switch, error_state_indicator),
// TTL 1, port 43113 by default, IPv4 or IPv6 groups.
//
// Multicast loops back to the sender: a node drops the datagrams it sent itself (matched by
// content against what it recently sent), as a CAN controller does not receive its own
// frames. A datagram that is not such a map, or holds a frame CAN cannot carry, is counted
// and dropped.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "can/can_bus.hpp"

namespace slimo::can {

inline constexpr std::uint16_t kUdpMulticastPort = 43113;
inline constexpr const char* kUdpMulticastIPv4 = "239.74.163.2";
inline constexpr const char* kUdpMulticastIPv6 = "ff15:7079:7468:6f6e:6465:6d6f:6d63:6173";

struct UdpAddress {
  std::string group;
  std::uint16_t port = kUdpMulticastPort;
  bool ipv6 = false;
};

// "GROUP", "GROUP:PORT" (IPv4), "[GROUP]:PORT" or a bare IPv6 group; throws
// std::invalid_argument naming the problem.
[[nodiscard]] UdpAddress parse_udp_address(const std::string& text);

// The python-can datagram of a frame, and back (false for anything else).
[[nodiscard]] std::vector<std::uint8_t> encode_datagram(const BusFrame& f);
[[nodiscard]] bool decode_datagram(const std::uint8_t* bytes, std::size_t size, BusFrame& out);

class UdpMulticastBus final : public CanBus {
 public:
  explicit UdpMulticastBus(const UdpAddress& address);
  ~UdpMulticastBus() override;

  void send(const BusFrame& f) override;
  bool receive(BusFrame& out, std::chrono::milliseconds timeout) override;
  [[nodiscard]] std::uint64_t malformed() const { return malformed_; }

 private:
  [[nodiscard]] bool own(const std::uint8_t* bytes, std::size_t size);
  int socket_ = -1;
  std::vector<std::uint8_t> destination_;       // sockaddr_in or sockaddr_in6
  std::deque<std::vector<std::uint8_t>> sent_;  // recent datagrams, to recognise our own
  std::uint64_t malformed_ = 0;
};

}  // namespace slimo::can
