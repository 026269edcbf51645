// A protocol definition as a Markdown reference for people: the message table (ids, command,
// direction, period) and each message's signals (start bit, length, scale, offset, range,
// unit, value names), written from the same definition as the firmware tables and the DBC.
#pragma once

#include <cstdint>
#include <string>

#include "can/protocol_source.hpp"

namespace slimo::can {

// The reference of definition p, identifiers given for the drive at node_id.
[[nodiscard]] std::string markdown_reference(const ProtocolSource& p, std::uint8_t node_id);

}  // namespace slimo::can
