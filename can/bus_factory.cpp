#include "can/bus_factory.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "can/slcan_bus.hpp"
#include "can/socketcan_bus.hpp"
#include "can/udp_bus.hpp"

namespace slimo::can {

namespace {

// A node alone on an in-process bus: what it sends nobody receives.
class LoneInprocNode final : public CanBus {
 public:
  void send(const BusFrame& /*f*/) override {}
  bool receive(BusFrame& /*out*/, std::chrono::milliseconds /*timeout*/) override { return false; }
};

}  // namespace

std::unique_ptr<CanBus> open_bus(const std::string& spec) {
  if (spec == kInprocBus) {
    return std::make_unique<LoneInprocNode>();
  }
  if (spec.rfind("udp:", 0) == 0 || spec == "udp") {
    return std::make_unique<UdpMulticastBus>(
        parse_udp_address(spec.size() > 4 ? spec.substr(4) : ""));
  }
  if (spec.rfind("socketcan:", 0) == 0 && spec.size() > 10) {
    return std::make_unique<SocketCanBus>(spec.substr(10));
  }
  if (spec.rfind("slcan:", 0) == 0 && spec.size() > 6) {
    return std::make_unique<SlcanBus>(parse_slcan_endpoint(spec.substr(6)));
  }
  throw std::invalid_argument(fmt::format(
      "unknown --bus '{}' (inproc, udp:GROUP[:PORT], udp:[IPV6-GROUP]:PORT, socketcan:IFACE, "
      "slcan:tcp:HOST:PORT, slcan:tcp:[IPV6]:PORT, slcan:PATH[@BAUD])",
      spec));
}

}  // namespace slimo::can
