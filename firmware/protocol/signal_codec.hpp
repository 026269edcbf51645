// Encoding and decoding of the protocol's frames by its tables (protocol_tables.hpp): every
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

[[nodiscard]] const MessageDefinition* message_of(Command c);

// Reads frame f addressed to node_id (1..63) into out; out is only written when Accepted.
[[nodiscard]] FrameStatus decode(const CanFrame& f, std::uint8_t node_id, DecodedFrame& out);

// Builds message c from raw integers (one per signal, in definition order); false when one
// is outside its range, and then f is left as it was.
[[nodiscard]] bool encode_raw(Command c, std::uint8_t node_id,
                              const std::array<std::int64_t, kMaxSignals>& raw, CanFrame& f);

// The raw integer nearest to a physical value: round((v - offset) / scale).
[[nodiscard]] std::int64_t raw_of(const SignalDefinition& s, float physical);

// The bit field of `bits` bits at `start` of little-endian data, sign-extended if signed.
[[nodiscard]] std::int64_t field(const std::array<std::uint8_t, kMaxDataLength>& data,
                                 std::uint8_t start, std::uint8_t bits, bool is_signed);
void set_field(std::array<std::uint8_t, kMaxDataLength>& data, std::uint8_t start,
               std::uint8_t bits, std::int64_t raw);

}  // namespace slimo::firmware::protocol
