// A protocol definition as a DBC file (Vector's CAN database format), written from the same
// definition the firmware's tables are generated from, so that the DBC, the firmware and the
// host tools cannot disagree: can-utils, SavvyCAN, cantools or canmatrix decode slimo's
// traffic with it (slimo.dbc and sil_bridge.dbc together: the bus carries both).
#pragma once

#include <cstdint>
#include <string>

#include "can/protocol_source.hpp"

namespace slimo::can {

// The DBC of definition p for the drive at node_id (identifiers node_id * 32 + command).
[[nodiscard]] std::string dbc_text(const ProtocolSource& p, std::uint8_t node_id);

}  // namespace slimo::can
