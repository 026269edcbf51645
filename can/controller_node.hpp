// The controller as a node on a CAN bus: the unmodified firmware (DriveController<HostHal>)
// with its CAN interface and the SIL bridge (firmware/sil_bridge_node.hpp), served from a
// CanBus: the frames that arrive are handed to the node and its answers sent with the time
// stamp of the frame that caused them.
#pragma once

#include <chrono>
#include <cstdint>

#include "can/can_bus.hpp"
#include "firmware/drive_controller.hpp"
#include "firmware/sil_bridge_node.hpp"
#include "hal/host/host_hal.hpp"

namespace slimo::can {

struct ControllerNodeSettings {
  std::uint8_t node_id = 1;
  int dac_bits = 12;             // signed codes -(2^(bits-1)-1) .. 2^(bits-1)-1
  double dac_full_scale = 1.25;  // w_1 at the largest code
  // On a bench: fault (BridgeFrameLoss) after this many lost or repeated samples in a row;
  // 0: never (the lockstep SIL, whose master retransmits).
  int bridge_fault_after = 0;
};

using firmware::BridgeCounters;

class ControllerNode {
 public:
  using Drive = firmware::DriveController<hal::host::HostHal>;

  ControllerNode(CanBus& bus, const firmware::ParameterSet& parameters,
                 const ControllerNodeSettings& settings);

  // Handles the frames that arrive within the timeout (for the in-process bus: those
  // waiting); returns how many.
  int poll(std::chrono::milliseconds timeout);

  [[nodiscard]] const Drive& drive() const { return drive_; }
  [[nodiscard]] const firmware::RejectedFrames& rejected() const { return node_.can().rejected(); }
  [[nodiscard]] const BridgeCounters& bridge() const { return node_.bridge(); }

 private:
  CanBus& bus_;
  hal::host::HostHal hal_;
  Drive drive_{hal_};
  firmware::SilBridgeNode<hal::host::HostHal> node_;
};

}  // namespace slimo::can
