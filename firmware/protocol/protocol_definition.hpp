// The shape of the CAN protocol's definition as the firmware holds it: constexpr tables of
// messages and their signals, generated from firmware/protocol/protocol.toml into
// protocol_tables.hpp. Identifiers are node_id * 32 + command (11 bits, ODrive-style).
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

struct ValueName {
  std::int64_t value;
  const char* name;
};

// A little-endian bit field (DBC @1) holding a scaled integer:
// physical = raw * scale + offset, accepted when raw_min <= raw <= raw_max.
struct SignalDefinition {
  const char* name;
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
  // The definition's exact text, for the DBC and the documentation.
  const char* scale_text;
  const char* offset_text;
  const char* min_text;
  const char* max_text;
  const char* unit;
  const char* comment;
  const ValueName* values;
  std::uint8_t value_count;
  // A duration the executing processor measures, not a result of the control law: a replay
  // on another processor does not compare it.
  bool processor_timing;
};

struct MessageDefinition {
  const char* name;
  std::uint8_t command;
  std::uint8_t length;  // data bytes; a frame of another length is rejected
  const char* sender;
  const char* receivers;   // space-separated node names
  std::uint16_t cycle_ms;  // 0: sent on event
  const char* comment;
  const SignalDefinition* signals;
  std::uint8_t signal_count;
};

struct ProtocolDefinition {
  const char* name;
  std::uint16_t version;
  std::uint32_t bitrate;
  const char* nodes;  // space-separated node names
  const MessageDefinition* messages;
  std::uint8_t message_count;
  const std::int8_t* message_by_command;  // kCommandCount entries: index or -1
};

}  // namespace slimo::firmware::protocol
