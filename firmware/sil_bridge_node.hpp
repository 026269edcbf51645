// The drive node of a SIL or PIL run: the drive's CAN interface (DriveCanNode) plus the SIL
// bridge that stands in for its encoders, speed sensors and DAC (hal/sil_bridge_io.hpp).
// A SilSample frame sets the encoder counters (SilSpeed the speed sensors, SilCurrent the
// current sense), runs one control step and is answered by a SilDac of the same sequence number
// with the DAC code, the bridge enable and the step's duration in timer ticks. The host
// (can/controller_node) and the QEMU board (hal/mps2_an386) run this same code. No heap: answers
// wait in the outboxes.
//
// Lockstep: the plant is the time master; the controller steps once per new sample. A
// repeated sample (the master retransmits when a SilDac was lost) is answered again without
// stepping; a gap in the sequence is counted as lost samples, and a sample older than the
// last one (reordered) is dropped.
//
// One run, one plant: a run opens with SilOpen (the plant's run identifier) before anything
// else of the bridge; the node serves that run alone, until SilClose ends it. It steps only
// on the samples tagged with the run's low byte: the frames of another run, or of none (a
// stale plant, a second plant on the bus), are refused and counted as foreign. A node that
// served its run answers every later SilOpen "Ended": the host's node starts afresh for the
// next run (`slimo controller --serve`), a board restarts itself at that SilOpen
// (hal/mps2_an386/sil_bridge_main.cpp) and answers its next attempt.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/drive_can_node.hpp"
#include "firmware/drive_controller.hpp"
#include "firmware/measurement.hpp"
#include "firmware/protocol/sil_bridge_tables.hpp"
#include "hal/sil_bridge_io.hpp"

namespace slimo::firmware {

struct BridgeCounters {
  std::uint64_t samples = 0;    // control steps run
  std::uint64_t repeated = 0;   // retransmitted samples answered again
  std::uint64_t lost = 0;       // sequence numbers skipped
  std::uint64_t reordered = 0;  // samples older than the last one, dropped
  std::uint64_t in_a_row = 0;   // anomalies (lost or repeated) since the last good sample
  std::uint64_t foreign = 0;    // bridge frames of another run, or of none: refused
  std::uint64_t runs = 0;       // runs opened
};

// The node's run: none at power-up, one opened (SilOpen), then over (SilClose).
enum class RunPhase : std::uint8_t { Idle, Open, Ended };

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

  // The next frame to send: the drive's frames first, then the answer to SilOpen or SilClose,
  // then the SilDac that closes a step.
  bool pop(protocol::CanFrame& out) {
    if (can_.pop(out)) {
      return true;
    }
    if (run_due_) {
      run_due_ = false;
      out = run_frame_;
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
  [[nodiscard]] RunPhase run_phase() const { return phase_; }
  [[nodiscard]] std::uint32_t run_id() const { return run_id_; }  // 0 before the first run

 private:
  // The frame carries the counter's low bits (20): the step since the last sample is their
  // difference modulo 2^20, far larger than any step max_speed allows.
  [[nodiscard]] static std::uint32_t unwrap(std::uint32_t previous, std::int64_t low) {
    constexpr auto kMask = static_cast<std::uint32_t>(
        bridge::kSilSampleSignals[bridge::signal::SilSample::motor_counts].raw_max);
    // The first sample counts from the power-up reading, 0.
    return previous + static_cast<std::uint32_t>(
                          counter_step(previous, static_cast<std::uint32_t>(low), kMask));
  }

  void take(bridge::SilBridgeCommand c, const protocol::DecodedFrame& d) {
    switch (c) {
      case bridge::SilBridgeCommand::SilOpen:
        on_open(d);
        return;
      case bridge::SilBridgeCommand::SilClose:
        on_close(static_cast<std::uint32_t>(d.integer(bridge::signal::SilClose::run_id)));
        return;
      case bridge::SilBridgeCommand::SilSpeed:  // the HAL's speed sensors (SpeedSource::Sensor)
        if (phase_ != RunPhase::Open) {
          ++bridge_.foreign;  // no run to take them for (the tag is in the sample)
          return;
        }
        hal_.motor_speed.speed = d.value(bridge::signal::SilSpeed::motor_speed);
        hal_.load_speed.speed = d.value(bridge::signal::SilSpeed::load_speed);
        return;
      case bridge::SilBridgeCommand::SilCurrent:  // the current sense's mean, for the next step
        if (phase_ != RunPhase::Open) {
          ++bridge_.foreign;
          return;
        }
        hal_.current.latest = {
            d.value(bridge::signal::SilCurrent::mean_current),
            static_cast<std::uint16_t>(d.integer(bridge::signal::SilCurrent::samples))};
        return;
      case bridge::SilBridgeCommand::SilSample:
        if (phase_ != RunPhase::Open ||
            d.integer(bridge::signal::SilSample::run_tag) != (run_id_ & 0xFFU)) {
          ++bridge_.foreign;  // another run's sample: stepping on it would mix two plants
          return;
        }
        on_sample(d);
        return;
      default:  // a frame the bridge sends, or the board's (hal/): not this node's to take
        can_.count_refused_command();
        return;
    }
  }

  // The first SilOpen opens the run; the same run's again (its answer was lost) is answered
  // again; another run's is refused with the run this node serves or served.
  void on_open(const protocol::DecodedFrame& d) {
    const auto id = static_cast<std::uint32_t>(d.integer(bridge::signal::SilOpen::run_id));
    if (phase_ == RunPhase::Idle) {
      phase_ = RunPhase::Open;
      run_id_ = id;
      ++bridge_.runs;
    }
    bridge::SilRunState state = bridge::SilRunState::Opened;
    if (phase_ == RunPhase::Ended) {
      state = bridge::SilRunState::Ended;
    } else if (id != run_id_) {
      state = bridge::SilRunState::Busy;
    }
    if (state != bridge::SilRunState::Opened) {
      ++bridge_.foreign;
    }
    answer_run(state, d.integer(bridge::signal::SilOpen::attempt));
  }

  void on_close(std::uint32_t id) {
    if (phase_ == RunPhase::Idle || id != run_id_) {
      ++bridge_.foreign;  // not the run served: it is not its plant's to close
      return;
    }
    phase_ = RunPhase::Ended;
    answer_run(bridge::SilRunState::Closed, 0);
  }

  void answer_run(bridge::SilRunState state, std::int64_t attempt) {
    const auto* m = protocol::message_of(bridge::SilBridgeCommand::SilRun);
    const auto most =
        static_cast<std::uint64_t>(m->signals[bridge::signal::SilRun::foreign].raw_max);
    const auto foreign = static_cast<std::int64_t>(bridge_.foreign < most ? bridge_.foreign : most);
    (void)protocol::encode_raw(m, can_.node_id(),
                               Raw{run_id_, attempt, static_cast<std::int64_t>(state), foreign},
                               run_frame_);
    run_due_ = true;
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
  RunPhase phase_ = RunPhase::Idle;
  std::uint32_t run_id_ = 0;  // the run served (0: none yet)
  protocol::CanFrame run_frame_{};
  bool run_due_ = false;
};

}  // namespace slimo::firmware
