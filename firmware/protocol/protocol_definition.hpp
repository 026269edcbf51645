// The shape of the CAN protocol's definition as the firmware holds it: constexpr tables of
// messages and their signals, generated from firmware/protocol/protocol.toml into
// protocol_tables.hpp (and from sil_bridge.toml into sil_bridge_tables.hpp). Identifiers are
// node_id * 32 + command (11 bits, ODrive-style).
#pragma once

#include <cstdint>

namespace slimo::firmware::protocol {

inline constexpr std::uint32_t kCommandBits = 5;
inline constexpr std::uint32_t kCommandCount = 1U << kCommandBits;  // commands 0..31
inline constexpr std::uint8_t kMaxNodeId = 63;                      // node ids 1..63
inline constexpr int kMaxSignals = 8;                               // signals per message

[[nodiscard]] constexpr std::uint32_t frame_id(std::uint8_t node_id, std::uint8_t command) {
  return (static_cast<std::uint32_t>(node_id) << kCommandBits) | command;
}
[[nodiscard]] constexpr std::uint8_t node_of(std::uint32_t id) {
  return static_cast<std::uint8_t>(id >> kCommandBits);
}
[[nodiscard]] constexpr std::uint8_t command_of(std::uint32_t id) {
  return static_cast<std::uint8_t>(id & (kCommandCount - 1U));
}

// A little-endian bit field (DBC @1) holding a scaled integer:
// physical = raw * scale + offset, accepted when raw_min <= raw <= raw_max. Only what the
// codec needs: names, units and descriptions stay on the host (can/protocol_catalog.hpp).
struct SignalDefinition {
  std::uint8_t start;
  std::uint8_t bits;
  bool is_signed;
  float scale;
  float offset;
  // 1/scale when it is a whole number (10^k for decimal scales), else 0: raw / inverse is
  // the float nearest the decimal value, as the host's float(value) is.
  float inverse_scale;
  std::int64_t raw_min;
  std::int64_t raw_max;
};

struct MessageDefinition {
  std::uint8_t command;
  std::uint8_t length;  // data bytes; a frame of another length is rejected
  const SignalDefinition* signals;
  std::uint8_t signal_count;
};

// One definition's messages (protocol.toml: host <-> drive; sil_bridge.toml: the SIL bridge).
// The bus carries both; their commands are disjoint (a test).
struct ProtocolDefinition {
  const MessageDefinition* messages;
  std::uint8_t message_count;
  const std::int8_t* message_by_command;  // kCommandCount entries: index or -1
};

}  // namespace slimo::firmware::protocol
