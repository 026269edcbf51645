// The transports behind --bus: inproc (an in-process bus no other process sees),
// udp:GROUP (python-can's udp_multicast), socketcan:IFACE (the kernel's CAN), and
// slcan:tcp:HOST:PORT / slcan:PATH (SLCAN over a TCP serial port or a serial device).
#pragma once

#include <memory>
#include <string>

#include "can/can_bus.hpp"

namespace slimo::can {

// The spec of the in-process bus: one process, no other listener.
inline constexpr const char* kInprocBus = "inproc";

// Opens one node's connection to the bus named by spec; throws std::invalid_argument with
// the accepted forms when spec names no transport.
[[nodiscard]] std::unique_ptr<CanBus> open_bus(const std::string& spec);

}  // namespace slimo::can
