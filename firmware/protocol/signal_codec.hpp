// Encoding and decoding of the protocol's frames by its tables (protocol_tables.hpp, and
// sil_bridge_tables.hpp for the SIL bridge's): every
// signal a little-endian bit field of a scaled integer (DBC @1). No heap; bounded loops; a
// frame that does not match its definition is refused with the reason, never half-decoded.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/protocol/can_frame.hpp"
#include "firmware/protocol/protocol_definition.hpp"
#include "firmware/protocol/protocol_tables.hpp"

namespace slimo::firmware::protocol {

// Why a frame was refused; the drive counts each reason (stable codes, append only).
enum class FrameStatus : std::uint8_t {
  Accepted = 0,
  NotForThisNode = 1,  // another node's identifier: not an error, not counted
  NotProtocol = 2,     // extended, remote or error frame
  UnknownCommand = 3,  // no message has this command
  WrongLength = 4,     // data length differs from the definition
  OutOfRange = 5,      // a signal outside its [min, max]
};
inline constexpr int kFrameStatusCount = 6;

struct DecodedFrame {
  const MessageDefinition* message = nullptr;
  std::array<std::int64_t, kMaxSignals> raw{};           // the integers on the wire
  [[nodiscard]] float value(std::uint8_t signal) const;  // raw * scale + offset
  [[nodiscard]] std::int64_t integer(std::uint8_t signal) const { return raw[signal]; }
};

// The message with this command in definition p; null when p has none.
[[nodiscard]] const MessageDefinition* message_in(const ProtocolDefinition& p,
                                                  std::uint8_t command);

// The message of command c, in the definition c belongs to (protocol::Command or
// sil_bridge::SilBridgeCommand: the generated definition_of names it).
template <typename C>
requires requires(C c) {
  definition_of(c);
}
[[nodiscard]] const MessageDefinition* message_of(C c) {
  return message_in(definition_of(c), static_cast<std::uint8_t>(c));
}

// Reads frame f addressed to node_id (1..63) by definition p into out; out is only written
// when Accepted. A command p does not have is UnknownCommand.
[[nodiscard]] FrameStatus decode(const ProtocolDefinition& p, const CanFrame& f,
                                 std::uint8_t node_id, DecodedFrame& out);
// The same by the host <-> drive protocol (protocol.toml).
[[nodiscard]] inline FrameStatus decode(const CanFrame& f, std::uint8_t node_id,
                                        DecodedFrame& out) {
  return decode(kProtocol, f, node_id, out);
}

// Builds message m from raw integers (one per signal, in definition order); false when m is
// null or a value is outside its range, and then f is left as it was.
[[nodiscard]] bool encode_raw(const MessageDefinition* m, std::uint8_t node_id,
                              const std::array<std::int64_t, kMaxSignals>& raw, CanFrame& f);
template <typename C>
requires requires(C c) {
  definition_of(c);
}
[[nodiscard]] bool encode_raw(C c, std::uint8_t node_id,
                              const std::array<std::int64_t, kMaxSignals>& raw, CanFrame& f) {
  return encode_raw(message_of(c), node_id, raw, f);
}

// A frame's data as one little-endian word (byte k in bits 8k..8k+7), and the field of `bits`
// (1..64) bits at `start` of it, sign-extended when is_signed: the DBC @1 layout, public for
// the host's decoding by a DBC file (can/log_decoder).
[[nodiscard]] std::uint64_t little_endian(const std::array<std::uint8_t, kMaxDataLength>& data);
[[nodiscard]] std::int64_t field_of(std::uint64_t word, std::uint8_t start, std::uint8_t bits,
                                    bool is_signed);

// The raw integer nearest to a physical value: round((v - offset) / scale).
[[nodiscard]] std::int64_t raw_of(const SignalDefinition& s, float physical);

}  // namespace slimo::firmware::protocol
