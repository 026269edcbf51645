// The controller as a node on a CAN bus: the unmodified firmware (DriveController<HostHal>)
// with its CAN interface and the SIL bridge (firmware/sil_bridge_node.hpp), served from a
// CanBus: the frames that arrive are handed to the node and its answers sent with the time
// stamp of the frame that caused them. A node serves one run (the bridge's SilOpen ..
// SilClose); told to serve more, it starts afresh after each, as a board powered up again.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>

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
  // After a run: start afresh for the next one (true), or serve no more (its SilOpen is
  // answered "Ended").
  bool serve = false;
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

  // The run served is over and the node serves no more.
  [[nodiscard]] bool done() const {
    return !settings_.serve && firmware_->node.run_phase() == firmware::RunPhase::Ended;
  }

  [[nodiscard]] const Drive& drive() const { return firmware_->drive; }
  // The run served (0: none since the firmware started).
  [[nodiscard]] std::uint32_t run_id() const { return firmware_->node.run_id(); }
  // Since the node started, over every run served.
  [[nodiscard]] firmware::RejectedFrames rejected() const;
  [[nodiscard]] BridgeCounters bridge() const;

 private:
  // The firmware of one run: what a board's power-up initialises.
  struct Firmware {
    Firmware(const firmware::ParameterSet& parameters, const ControllerNodeSettings& settings);
    hal::host::HostHal hal;
    Drive drive{hal};
    firmware::SilBridgeNode<hal::host::HostHal> node;
  };
  void start_afresh();

  CanBus& bus_;
  firmware::ParameterSet parameters_;
  ControllerNodeSettings settings_;
  std::optional<Firmware> firmware_;
  // The runs served before the current firmware's.
  firmware::RejectedFrames past_rejected_{};
  BridgeCounters past_bridge_{};
};

}  // namespace slimo::can
