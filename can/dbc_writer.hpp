// The protocol as a DBC file (Vector's CAN database format), written from the firmware's
// tables so that the DBC, the firmware and the host tools cannot disagree: can-utils,
// SavvyCAN, cantools or canmatrix decode slimo's traffic with it.
#pragma once

#include <cstdint>
#include <string>

namespace slimo::can {

// The DBC for the drive at node_id (identifiers node_id * 32 + command).
[[nodiscard]] std::string dbc_text(std::uint8_t node_id);

}  // namespace slimo::can
