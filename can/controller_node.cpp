#include "can/controller_node.hpp"

namespace slimo::can {

ControllerNode::ControllerNode(CanBus& bus, const firmware::ParameterSet& parameters,
                               const ControllerNodeSettings& settings)
    : bus_(bus), node_(hal_, drive_, settings.node_id, settings.bridge_fault_after) {
  hal_.dac.max = (1 << (settings.dac_bits - 1)) - 1;
  hal_.dac.scale = static_cast<float>(settings.dac_full_scale);
  (void)drive_.load_parameters(parameters);  // as the board loads its NVM at power-up
}

int ControllerNode::poll(std::chrono::milliseconds timeout) {
  int handled = 0;
  BusFrame f;
  while (bus_.receive(f, handled == 0 ? timeout : std::chrono::milliseconds(0))) {
    node_.receive(f.frame);
    BusFrame out{f.time_us, {}};
    while (node_.pop(out.frame)) {
      bus_.send(out);
    }
    ++handled;
  }
  return handled;
}

}  // namespace slimo::can
