#include "sil/can/bus_factory.hpp"

#include <stdexcept>

#include <fmt/format.h>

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
  if (spec == "inproc") {
    return std::make_unique<LoneInprocNode>();
  }
  throw std::invalid_argument(fmt::format("unknown --bus '{}' (inproc)", spec));
}

}  // namespace slimo::can
