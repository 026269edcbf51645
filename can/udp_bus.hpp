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
// by reason (DatagramStatus) and dropped: datagram-level refusals, before any frame exists
// (the firmware node counts the frames it refuses on its own).
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "can/can_bus.hpp"
#include "firmware/enum_names.hpp"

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

// How a received datagram was taken: a frame, or why not.
enum class DatagramStatus : std::uint8_t {
  Accepted = 0,
  TooLong,          // longer than any python-can frame's datagram
  NotMsgpack,       // not one msgpack object
  NotMap,           // msgpack, but not a map
  MissingKey,       // arbitration_id, dlc, data or a flag absent
  WrongType,        // a key holding a value of another type (a negative or text id, say)
  FdFrame,          // is_fd: a CAN FD frame, which a classic CAN bus cannot carry
  DlcTooLarge,      // dlc above 8 (dlc = 255)
  DataTooLong,      // more than 8 data bytes
  DlcDataMismatch,  // a data frame whose dlc differs from its data's length
  IdOutOfRange,     // an identifier wider than 29 bits, or than 11 for a standard frame
};
inline constexpr std::size_t kDatagramStatusCount = 11;

// The datagrams a node refused, by reason (index: DatagramStatus; Accepted stays 0).
struct RefusedDatagrams {
  std::array<std::uint64_t, kDatagramStatusCount> by_status{};
  [[nodiscard]] std::uint64_t total() const;
  [[nodiscard]] std::vector<TransportRefusal> by_reason() const;  // every reason, in order
};

// The python-can datagram of a frame, and back (out untouched unless Accepted).
[[nodiscard]] std::vector<std::uint8_t> encode_datagram(const BusFrame& f);
[[nodiscard]] DatagramStatus decode_datagram(const std::uint8_t* bytes, std::size_t size,
                                             BusFrame& out);

class UdpMulticastBus final : public CanBus {
 public:
  explicit UdpMulticastBus(const UdpAddress& address);
  ~UdpMulticastBus() override;

  void send(const BusFrame& f) override;
  bool receive(BusFrame& out, std::chrono::milliseconds timeout) override;
  [[nodiscard]] std::vector<TransportRefusal> refusals() const override {
    return refused_.by_reason();
  }
  [[nodiscard]] const RefusedDatagrams& refused() const { return refused_; }

 private:
  [[nodiscard]] bool own(const std::uint8_t* bytes, std::size_t size);
  int socket_ = -1;
  std::vector<std::uint8_t> destination_;       // sockaddr_in or sockaddr_in6
  std::deque<std::vector<std::uint8_t>> sent_;  // recent datagrams, to recognise our own
  RefusedDatagrams refused_;
};

}  // namespace slimo::can

// The reasons' names, as the statistics and the result JSON print them.
namespace slimo {

template <>
struct EnumNames<can::DatagramStatus> {
  static constexpr std::array entries{
      EnumName{can::DatagramStatus::Accepted, "accepted"},
      EnumName{can::DatagramStatus::TooLong, "too_long"},
      EnumName{can::DatagramStatus::NotMsgpack, "not_msgpack"},
      EnumName{can::DatagramStatus::NotMap, "not_a_map"},
      EnumName{can::DatagramStatus::MissingKey, "missing_key"},
      EnumName{can::DatagramStatus::WrongType, "wrong_type"},
      EnumName{can::DatagramStatus::FdFrame, "is_fd"},
      EnumName{can::DatagramStatus::DlcTooLarge, "dlc_above_8"},
      EnumName{can::DatagramStatus::DataTooLong, "data_above_8_bytes"},
      EnumName{can::DatagramStatus::DlcDataMismatch, "dlc_not_data_length"},
      EnumName{can::DatagramStatus::IdOutOfRange, "id_out_of_range"},
  };
};
static_assert(EnumNames<can::DatagramStatus>::entries.size() == can::kDatagramStatusCount);

}  // namespace slimo
