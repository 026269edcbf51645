// The protocol definitions slimo was built with (firmware/protocol/protocol.toml and
// sil_bridge.toml, built in), for the host tools: the names, senders, units, comments and
// processor-timing marks that the firmware's codec tables do not carry. The bus carries both
// definitions; a frame is decoded by the one that has its command.
#pragma once

#include <cstdint>

#include "can/protocol_source.hpp"
#include "firmware/protocol/signal_codec.hpp"

namespace slimo::can {

[[nodiscard]] const ProtocolSource& drive_protocol();       // host <-> drive
[[nodiscard]] const ProtocolSource& sil_bridge_protocol();  // the SIL bridge

// A frame of the bus, decoded by the host <-> drive tables or else by the SIL bridge's.
[[nodiscard]] firmware::protocol::FrameStatus decode_bus(const firmware::protocol::CanFrame& f,
                                                         std::uint8_t node_id,
                                                         firmware::protocol::DecodedFrame& out);

// The definition of a message of the firmware's tables (of either definition).
[[nodiscard]] const MessageSource& source_of(const firmware::protocol::MessageDefinition& m);

}  // namespace slimo::can
