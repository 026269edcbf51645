// The controller as a node on a CAN bus: the unmodified firmware (DriveController<HostHal>)
// with its CAN interface (DriveCanNode), and the SIL bridge in its HAL: a SilSample frame sets
// the encoder counters (SilSpeed the speed sensors), runs one control step and answers with
// the DAC code and the bridge enable in a SilDac frame of the same sequence number.
//
// Lockstep: the plant is the time master; the controller steps once per new sample. A
// repeated sample (the master retransmits when a SilDac was lost) is answered again without
// stepping; a gap in the sequence is counted as lost samples, and a sample older than the
// last one (reordered) is dropped.
#pragma once

#include <chrono>
#include <cstdint>

#include "firmware/drive_can_node.hpp"
#include "firmware/drive_controller.hpp"
#include "hal/host/host_hal.hpp"
#include "sil/can/can_bus.hpp"

namespace slimo::can {

struct ControllerNodeSettings {
  std::uint8_t node_id = 1;
  int dac_bits = 12;             // signed codes -(2^(bits-1)-1) .. 2^(bits-1)-1
  double dac_full_scale = 1.25;  // w_1 at the largest code
  // On a bench: fault (BridgeFrameLoss) after this many lost or repeated samples in a row;
  // 0: never (the lockstep SIL, whose master retransmits).
  int bridge_fault_after = 0;
};

struct BridgeCounters {
  std::uint64_t samples = 0;    // control steps run
  std::uint64_t repeated = 0;   // retransmitted samples answered again
  std::uint64_t lost = 0;       // sequence numbers skipped
  std::uint64_t reordered = 0;  // samples older than the last one, dropped
  std::uint64_t in_a_row = 0;   // anomalies (lost or repeated) since the last good sample
};

class ControllerNode {
 public:
  using Drive = firmware::DriveController<hal::host::HostHal>;

  ControllerNode(CanBus& bus, const firmware::ParameterSet& parameters,
                 const ControllerNodeSettings& settings);

  // Handles the frames that arrive within the timeout (for the in-process bus: those
  // waiting); returns how many.
  int poll(std::chrono::milliseconds timeout);

  [[nodiscard]] const Drive& drive() const { return drive_; }
  [[nodiscard]] const firmware::RejectedFrames& rejected() const { return can_.rejected(); }
  [[nodiscard]] const BridgeCounters& bridge() const { return bridge_; }

 private:
  void on_frame(const BusFrame& f);
  void on_sample(const firmware::protocol::DecodedFrame& d, std::int64_t time_us);
  void send_dac(std::int64_t time_us);
  void count_anomalies(std::uint64_t n);
  void flush(std::int64_t time_us);
  [[nodiscard]] static std::uint32_t unwrap(std::uint32_t previous, std::int64_t low24);

  CanBus& bus_;
  hal::host::HostHal hal_;
  Drive drive_{hal_};
  firmware::DriveCanNode<Drive> can_;
  BridgeCounters bridge_;
  bool first_sample_ = true;
  std::uint16_t sequence_ = 0;  // of the last sample stepped
  int bridge_fault_after_ = 0;
};

}  // namespace slimo::can
