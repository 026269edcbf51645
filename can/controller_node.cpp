#include "can/controller_node.hpp"

namespace slimo::can {

namespace {

firmware::RejectedFrames sum(firmware::RejectedFrames a, const firmware::RejectedFrames& b) {
  for (std::size_t k = 0; k < a.by_status.size(); ++k) {
    a.by_status[k] += b.by_status[k];
  }
  a.refused_commands += b.refused_commands;
  return a;
}

BridgeCounters sum(BridgeCounters a, const BridgeCounters& b) {
  a.samples += b.samples;
  a.repeated += b.repeated;
  a.lost += b.lost;
  a.reordered += b.reordered;
  a.foreign += b.foreign;
  a.runs += b.runs;
  a.in_a_row = b.in_a_row;  // the current run's
  return a;
}

}  // namespace

ControllerNode::Firmware::Firmware(const firmware::ParameterSet& parameters,
                                   const ControllerNodeSettings& settings)
    : node(hal, drive, settings.node_id, settings.bridge_fault_after) {
  hal.dac.max = (1 << (settings.dac_bits - 1)) - 1;
  hal.dac.scale = static_cast<float>(settings.dac_full_scale);
  (void)drive.load_parameters(parameters);  // as the board loads its NVM at power-up
}

ControllerNode::ControllerNode(CanBus& bus, const firmware::ParameterSet& parameters,
                               const ControllerNodeSettings& settings)
    : bus_(bus), parameters_(parameters), settings_(settings) {
  firmware_.emplace(parameters_, settings_);
}

// The next run meets the firmware as a board's power-up leaves it: nothing of the last
// run's state (position, faults, set points, the run served) carries over.
void ControllerNode::start_afresh() {
  past_rejected_ = rejected();
  past_bridge_ = bridge();
  firmware_.emplace(parameters_, settings_);
}

int ControllerNode::poll(std::chrono::milliseconds timeout) {
  int handled = 0;
  BusFrame f;
  while (bus_.receive(f, handled == 0 ? timeout : std::chrono::milliseconds(0))) {
    firmware_->node.receive(f.frame);
    BusFrame out{f.time_us, {}};
    while (firmware_->node.pop(out.frame)) {
      bus_.send(out);
    }
    if (settings_.serve && firmware_->node.run_phase() == firmware::RunPhase::Ended) {
      start_afresh();
    }
    ++handled;
  }
  return handled;
}

firmware::RejectedFrames ControllerNode::rejected() const {
  return sum(past_rejected_, firmware_->node.can().rejected());
}

BridgeCounters ControllerNode::bridge() const {
  return sum(past_bridge_, firmware_->node.bridge());
}

}  // namespace slimo::can
