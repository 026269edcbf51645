// The drive node of a SIL or PIL run: the drive's CAN interface (DriveCanNode) plus the SIL
// bridge that stands in for its encoders, speed sensors and DAC (hal/sil_bridge_io.hpp).
// A SilSample frame sets the encoder counters (SilSpeed the speed sensors), runs one control
// step and is answered by a SilDac of the same sequence number with the DAC code, the bridge
// enable and the step's duration in timer ticks. The host (can/controller_node) and the
// QEMU board (hal/mps2_an386) run this same code. No heap: answers wait in the outboxes.
//
// Lockstep: the plant is the time master; the controller steps once per new sample. A
// repeated sample (the master retransmits when a SilDac was lost) is answered again without
// stepping; a gap in the sequence is counted as lost samples, and a sample older than the
// last one (reordered) is dropped.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/drive_can_node.hpp"
#include "firmware/drive_controller.hpp"
#include "firmware/protocol/sil_bridge_tables.hpp"
#include "hal/sil_bridge_io.hpp"

namespace slimo::firmware {

struct BridgeCounters {
  std::uint64_t samples = 0;    // control steps run
  std::uint64_t repeated = 0;   // retransmitted samples answered again
  std::uint64_t lost = 0;       // sequence numbers skipped
  std::uint64_t reordered = 0;  // samples older than the last one, dropped
  std::uint64_t in_a_row = 0;   // anomalies (lost or repeated) since the last good sample
};

namespace bridge = protocol::sil_bridge;

template <hal::sil_bridge::BridgedHal Hal>
class SilBridgeNode {
 public:
  using Drive = DriveController<Hal>;
  using Raw = std::array<std::int64_t, protocol::kMaxSignals>;

  // bridge_fault_after: on a bench, fault (BridgeFrameLoss) after this many lost or repeated
  // samples in a row; 0: never (the lockstep SIL, whose master retransmits).
  SilBridgeNode(Hal& hal, Drive& drive, std::uint8_t node_id, int bridge_fault_after)
      : hal_(hal), drive_(drive), can_(drive, node_id), bridge_fault_after_(bridge_fault_after) {}

  // A frame from the bus, handled at once; the answers wait for pop(). The bridge's own
  // frames (sil_bridge.toml) are taken here, the host's by the drive's node; a bridge frame
  // the bridge does not take is counted by the node like its own refusals.
  void receive(const protocol::CanFrame& f) {
    protocol::DecodedFrame d;
    const protocol::FrameStatus status = protocol::decode(bridge::kProtocol, f, can_.node_id(), d);
    if (status == protocol::FrameStatus::Accepted) {
      take(static_cast<bridge::SilBridgeCommand>(d.message->command), d);
    } else if (status == protocol::FrameStatus::WrongLength ||
               status == protocol::FrameStatus::OutOfRange) {
      can_.count_rejected(status);
    } else {
      (void)can_.receive(f);  // the host's frames, or a refused one (counted)
    }
  }

  // The next frame to send: the drive's frames first, then the SilDac that closes a step.
  bool pop(protocol::CanFrame& out) {
    if (can_.pop(out)) {
      return true;
    }
    if (!dac_due_) {
      return false;
    }
    dac_due_ = false;
    out = dac_frame_;
    return true;
  }

  [[nodiscard]] const DriveCanNode<Drive>& can() const { return can_; }
  [[nodiscard]] DriveCanNode<Drive>& can() { return can_; }
  [[nodiscard]] const BridgeCounters& bridge() const { return bridge_; }

 private:
  // The frame carries the counter's low 24 bits: the step since the last sample is their
  // difference modulo 2^24, far larger than any step max_speed allows.
  [[nodiscard]] static std::uint32_t unwrap(std::uint32_t previous, std::int64_t low24) {
    constexpr std::uint32_t kMask = 0xFFFFFFU;
    std::uint32_t step = (static_cast<std::uint32_t>(low24) - previous) & kMask;
    if ((step & 0x800000U) != 0) {
      step |= ~kMask;  // negative
    }
    return previous + step;  // the first sample counts from the power-up reading, 0
  }

  void take(bridge::SilBridgeCommand c, const protocol::DecodedFrame& d) {
    switch (c) {
      case bridge::SilBridgeCommand::SilSpeed:  // the HAL's speed sensors (SpeedSource::Sensor)
        hal_.motor_speed.speed = d.value(bridge::signal::SilSpeed::motor_speed);
        hal_.load_speed.speed = d.value(bridge::signal::SilSpeed::load_speed);
        return;
      case bridge::SilBridgeCommand::SilSample:
        on_sample(d);
        return;
      default:  // a frame the bridge sends, or the board's (hal/): not this node's to take
        can_.count_refused_command();
        return;
    }
  }

  void on_sample(const protocol::DecodedFrame& d) {
    const auto sequence =
        static_cast<std::uint16_t>(d.integer(bridge::signal::SilSample::sequence));
    if (!first_sample_ && sequence == sequence_) {
      ++bridge_.repeated;  // our answer was lost: answer again, do not step twice
      count_anomalies(1);
      dac_due_ = true;
      return;
    }
    if (!first_sample_) {
      const auto ahead = static_cast<std::uint16_t>(sequence - sequence_);
      if (ahead >= 0x8000U) {  // behind the last one (modulo 2^16): late, reordered
        ++bridge_.reordered;
        count_anomalies(1);
        return;  // stale: stepping on it would go back in time
      }
      const auto skipped = static_cast<std::uint16_t>(ahead - 1U);
      bridge_.lost += skipped;
      count_anomalies(skipped);
    }
    hal_.motor.counts =
        unwrap(hal_.motor.counts, d.integer(bridge::signal::SilSample::motor_counts));
    hal_.load.counts = unwrap(hal_.load.counts, d.integer(bridge::signal::SilSample::load_counts));
    first_sample_ = false;
    sequence_ = sequence;
    drive_.step();
    can_.after_step(drive_.telemetry().step);
    ++bridge_.samples;
    prepare_dac();
  }

  void count_anomalies(std::uint64_t n) {
    bridge_.in_a_row = n == 0 ? 0 : bridge_.in_a_row + n;
    if (bridge_fault_after_ > 0 &&
        bridge_.in_a_row > static_cast<std::uint64_t>(bridge_fault_after_)) {
      drive_.report_fault(FaultCode::BridgeFrameLoss);
    }
  }

  void prepare_dac() {
    const auto* m = protocol::message_of(bridge::SilBridgeCommand::SilDac);
    const std::int64_t ticks = drive_.telemetry().timing.last_ticks;
    const std::int64_t ticks_max = m->signals[bridge::signal::SilDac::step_ticks].raw_max;
    (void)protocol::encode_raw(
        m, can_.node_id(),
        Raw{sequence_, hal_.dac.code, hal_.power.on ? 1 : 0, ticks < ticks_max ? ticks : ticks_max},
        dac_frame_);
    dac_due_ = true;
  }

  Hal& hal_;
  Drive& drive_;
  DriveCanNode<Drive> can_;
  BridgeCounters bridge_;
  bool first_sample_ = true;
  std::uint16_t sequence_ = 0;  // of the last sample stepped
  int bridge_fault_after_ = 0;
  protocol::CanFrame dac_frame_{};
  bool dac_due_ = false;
};

}  // namespace slimo::firmware
