// The drive as a node of the CAN protocol (firmware/protocol/protocol.toml): it takes the
// host's commands, set points, telemetry configuration and parameter transfers, and emits the
// heartbeat, the telemetry and the parameter answers. A template over the drive (moteus-style)
// so that the board and the host SIL run the same code. No heap: received frames are handled
// at once, emitted frames wait in a fixed outbox.
//
// Parameters travel as the binary set's 32-bit words: writes go to a staging copy, accepted
// only while the drive is DISABLED and after an unlock frame; a commit applies the staged set
// atomically when its CRC-32 matches and the firmware's validation passes, else nothing
// changes. Every refused frame is counted by reason and the total is in the heartbeat.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>

#include "firmware/identification_set.hpp"
#include "firmware/parameter_set.hpp"
#include "firmware/protocol/signal_codec.hpp"
#include "firmware/step_clock.hpp"
#include "firmware/supervisor.hpp"

namespace slimo::firmware {

inline constexpr std::uint32_t kParameterUnlockKey = 0x4F4D4C53U;  // "SLMO"
inline constexpr std::uint8_t kParameterWords = sizeof(ParameterSet) / 4;
static_assert(sizeof(ParameterSet) % 4 == 0, "the parameter set travels as 32-bit words");

// Frames refused, by reason (protocol::FrameStatus), plus commands the drive refused.
struct RejectedFrames {
  std::array<std::uint32_t, protocol::kFrameStatusCount> by_status{};
  std::uint32_t refused_commands = 0;  // well formed, but not allowed now (state, value)
  [[nodiscard]] std::uint32_t total() const {
    std::uint32_t n = refused_commands;
    for (std::size_t k = 0; k < by_status.size(); ++k) {
      n += k == static_cast<std::size_t>(protocol::FrameStatus::NotForThisNode) ? 0 : by_status[k];
    }
    return n;
  }
};

template <typename Drive>
class DriveCanNode {
 public:
  static constexpr std::size_t kOutboxSize = 24;
  using Raw = std::array<std::int64_t, protocol::kMaxSignals>;
  static constexpr float kHeartbeatPeriod = 0.1F;  // s (Heartbeat.cycle_ms)

  DriveCanNode(Drive& drive, std::uint8_t node_id) : drive_(drive), node_(node_id) {}

  [[nodiscard]] std::uint8_t node_id() const { return node_; }
  [[nodiscard]] const RejectedFrames& rejected() const { return rejected_; }
  // A command of the board's own (handled outside this node) that it refused: counted and
  // reported in the heartbeat like the node's own refusals.
  void count_refused_command() { ++rejected_.refused_commands; }
  // A frame of another definition on the bus (the SIL bridge's) that its handler refused.
  void count_rejected(protocol::FrameStatus status) {
    ++rejected_.by_status[static_cast<std::size_t>(status)];
  }

  // A frame from the bus, handled at once. Returns how it was taken.
  protocol::FrameStatus receive(const protocol::CanFrame& f) {
    protocol::DecodedFrame d;
    const protocol::FrameStatus status = protocol::decode(f, node_, d);
    if (status != protocol::FrameStatus::Accepted) {
      count_rejected(status);
      return status;
    }
    handle(static_cast<protocol::Command>(d.message->command), d);
    return status;
  }

  // After each control step, the controller's clock reading `now` (its steps): the cyclic
  // frames that are due, and a heartbeat at once when the state or the latched fault changed,
  // so that a host learns of a fault at the step that latched it, not up to a period later.
  // The periods become steps of the running set's T_E here, so that a new set's T_E takes
  // effect at the next frame.
  void after_step(StepCount now) {
    const float T_E = drive_.parameters().T_E;
    const auto& t = drive_.telemetry();
    if (now >= next_heartbeat_ || t.state != reported_state_ || t.fault != reported_fault_) {
      emit_heartbeat();
      next_heartbeat_ = now + steps_in(kHeartbeatPeriod, T_E);
    }
    if (telemetry_period_ > 0.0F && now >= next_telemetry_) {
      emit_telemetry();
      next_telemetry_ = now + steps_in(telemetry_period_, T_E);
    }
    if (t.identification_step) {
      emit_identification_sample();
    } else {
      identification_sequence_ = 0;  // the next experiment's first sample is 0
    }
  }

  // The oldest frame waiting to be sent; false when none.
  bool pop(protocol::CanFrame& out) {
    if (count_ == 0) {
      return false;
    }
    out = outbox_[head_];
    head_ = (head_ + 1) % kOutboxSize;
    --count_;
    return true;
  }

  // Word `index` of the running parameter set as a ParameterValue frame (a log's preamble
  // sends them all, serving the outbox between them).
  void emit_parameter_value(std::uint8_t index) {
    std::uint32_t word = 0;
    std::memcpy(
        &word, reinterpret_cast<const std::uint8_t*>(&drive_.parameters()) + std::size_t{4} * index,
        sizeof(word));
    emit(protocol::Command::ParameterValue, Raw{index, word});
  }

 private:
  void handle(protocol::Command c, const protocol::DecodedFrame& d) {
    switch (c) {
      case protocol::Command::DriveCommand:
        count_refusal(command(static_cast<protocol::DriveCommandAction>(d.integer(0))));
        break;
      case protocol::Command::PositionSetpoint:
        count_refusal(drive_.set_setpoint(d.value(protocol::signal::PositionSetpoint::setpoint)));
        break;
      case protocol::Command::TelemetryConfig:
        telemetry_period_ = static_cast<float>(d.integer(0)) * 1e-3F;
        break;
      case protocol::Command::ParameterUnlock:
        answer(unlock(static_cast<std::uint32_t>(d.integer(0))), 0);
        break;
      case protocol::Command::ParameterWrite:
        answer(write(static_cast<std::uint8_t>(d.integer(0)),
                     static_cast<std::uint32_t>(d.integer(1))),
               0);
        break;
      case protocol::Command::ParameterCommit:
        commit(static_cast<std::uint32_t>(d.integer(0)));
        break;
      case protocol::Command::ParameterRead:
        read(static_cast<std::uint8_t>(d.integer(0)));
        break;
      case protocol::Command::IdentificationWrite:
        write_identification(static_cast<std::uint8_t>(d.integer(0)),
                             static_cast<std::uint32_t>(d.integer(1)));
        break;
      case protocol::Command::IdentificationStart:
        start_identification(static_cast<std::uint32_t>(d.integer(0)));
        break;
      default:  // a frame this node sends, or a board's request (hal/) on the host
        ++rejected_.refused_commands;
        break;
    }
  }

  CommandStatus command(protocol::DriveCommandAction action) {
    switch (action) {
      case protocol::DriveCommandAction::Enable:
        return drive_.enable();
      case protocol::DriveCommandAction::Disable:
        return drive_.disable();
      case protocol::DriveCommandAction::ClearFaults:
        return drive_.clear_faults();
      case protocol::DriveCommandAction::ControlledStop:
        break;
    }
    return drive_.controlled_stop();  // the decoder admits no other action
  }

  void count_refusal(CommandStatus s) {
    rejected_.refused_commands += s == CommandStatus::Accepted ? 0U : 1U;
  }

  [[nodiscard]] bool disabled() const { return drive_.state() == DriveState::Disabled; }

  protocol::ParameterStatusResult unlock(std::uint32_t key) {
    if (!disabled()) {
      return protocol::ParameterStatusResult::Running;
    }
    if (key != kParameterUnlockKey) {
      return protocol::ParameterStatusResult::Locked;
    }
    unlocked_ = true;
    std::memcpy(staging_.data(), &drive_.parameters(), sizeof(ParameterSet));
    return protocol::ParameterStatusResult::Accepted;
  }

  protocol::ParameterStatusResult write(std::uint8_t index, std::uint32_t word) {
    if (!disabled()) {
      return protocol::ParameterStatusResult::Running;
    }
    if (!unlocked_) {
      return protocol::ParameterStatusResult::Locked;
    }
    if (index >= kParameterWords) {
      return protocol::ParameterStatusResult::BadIndex;
    }
    staging_[index] = word;
    return protocol::ParameterStatusResult::Accepted;
  }

  void commit(std::uint32_t crc) {
    protocol::ParameterStatusResult result = protocol::ParameterStatusResult::Accepted;
    std::uint8_t field = 0;
    ParameterSet staged{};
    std::memcpy(&staged, staging_.data(), sizeof(ParameterSet));
    if (!disabled()) {
      result = protocol::ParameterStatusResult::Running;
    } else if (!unlocked_) {
      result = protocol::ParameterStatusResult::Locked;
    } else if (staged.crc != crc || compute_crc(staged) != crc) {
      result = protocol::ParameterStatusResult::BadCrc;
    } else {
      const auto load = drive_.load_parameters(staged);  // all or nothing
      result = load.status == CommandStatus::Accepted ? protocol::ParameterStatusResult::Accepted
                                                      : protocol::ParameterStatusResult::Invalid;
      field = static_cast<std::uint8_t>(load.validation.field);
    }
    unlocked_ = result == protocol::ParameterStatusResult::Accepted ? false : unlocked_;
    answer(result, field);
  }

  void read(std::uint8_t index) {
    if (index >= kParameterWords) {
      answer(protocol::ParameterStatusResult::BadIndex, 0);
      return;
    }
    emit_parameter_value(index);
  }

  void answer(protocol::ParameterStatusResult r, std::uint8_t field) {
    if (r != protocol::ParameterStatusResult::Accepted) {
      ++rejected_.refused_commands;
    }
    emit(protocol::Command::ParameterStatus, Raw{static_cast<std::int64_t>(r), field});
  }

  // The identification set is staged word by word in any state; only its start needs READY.
  void write_identification(std::uint8_t index, std::uint32_t word) {
    if (index >= kIdentificationWords) {
      answer_identification(protocol::IdentificationStatusResult::BadIndex, 0);
      return;
    }
    identification_staging_[index] = word;
    answer_identification(protocol::IdentificationStatusResult::Accepted, 0);
  }

  void start_identification(std::uint32_t crc) {
    IdentificationSet staged{};
    std::memcpy(&staged, identification_staging_.data(), sizeof(IdentificationSet));
    if (staged.crc != crc || compute_crc(staged) != crc) {
      answer_identification(protocol::IdentificationStatusResult::BadCrc, 0);
      return;
    }
    const auto start = drive_.identify(staged);
    switch (start.status) {
      case CommandStatus::Accepted:
        answer_identification(protocol::IdentificationStatusResult::Accepted, 0);
        return;
      case CommandStatus::RejectedValue:
        answer_identification(protocol::IdentificationStatusResult::Invalid,
                              static_cast<std::uint8_t>(start.field));
        return;
      default:
        answer_identification(protocol::IdentificationStatusResult::NotReady, 0);
        return;
    }
  }

  void answer_identification(protocol::IdentificationStatusResult r, std::uint8_t field) {
    if (r != protocol::IdentificationStatusResult::Accepted) {
      ++rejected_.refused_commands;
    }
    emit(protocol::Command::IdentificationStatus, Raw{static_cast<std::int64_t>(r), field});
  }

  void emit_identification_sample() {
    const auto& t = drive_.telemetry();
    const auto* m = protocol::message_of(protocol::Command::IdentificationSample);
    const auto low = [&](std::int32_t counts) {
      return static_cast<std::int64_t>(static_cast<std::uint32_t>(counts) &
                                       static_cast<std::uint32_t>(m->signals[1].raw_max));
    };
    emit(protocol::Command::IdentificationSample,
         Raw{identification_sequence_, low(t.motor_counts), low(t.load_counts),
             clamped(m->signals[3], t.w1_output)});
    if (t.current.samples > 0) {  // a board that measures its current: the mean over the T_E
      const auto* c = protocol::message_of(protocol::Command::IdentificationCurrent);
      emit(
          protocol::Command::IdentificationCurrent,
          Raw{identification_sequence_, clamped(c->signals[1], t.current.mean), t.current.samples});
    }
    identification_sequence_ = static_cast<std::uint8_t>(identification_sequence_ + 1U);
  }

  void emit_heartbeat() {
    const auto& t = drive_.telemetry();
    emit(protocol::Command::Heartbeat,
         Raw{static_cast<std::int64_t>(t.state), static_cast<std::int64_t>(t.fault),
             (t.limit_flags & kSpeedLimitActive) != 0 ? 1 : 0,
             (t.limit_flags & kCurrentLimitActive) != 0 ? 1 : 0, drive_.bridge_enabled() ? 1 : 0,
             unlocked_ ? 1 : 0, static_cast<std::int64_t>(rejected_.total() & 0xFFFFU),
             reasons_since(reported_)});
    reported_ = rejected_;
    reported_state_ = t.state;
    reported_fault_ = t.fault;
  }

  // Heartbeat.rejected_reasons: a bit for each reason that refused a frame since `before`.
  [[nodiscard]] std::int64_t reasons_since(const RejectedFrames& before) const {
    const auto seen = [&](protocol::FrameStatus s, std::int64_t bit) -> std::int64_t {
      const auto k = static_cast<std::size_t>(s);
      return rejected_.by_status[k] != before.by_status[k] ? bit : 0;
    };
    return seen(protocol::FrameStatus::WrongLength, 1) |
           seen(protocol::FrameStatus::UnknownCommand, 2) |
           seen(protocol::FrameStatus::OutOfRange, 4) |
           seen(protocol::FrameStatus::NotProtocol, 8) |
           (rejected_.refused_commands != before.refused_commands ? 16 : 0);
  }

  void emit_telemetry() {
    const auto& t = drive_.telemetry();
    const auto* tm = protocol::message_of(protocol::Command::Telemetry);
    // The controlled side's speed, as theta_y is its position: the load's on the two-mass
    // axis, the motor's on the rigid drive (whose n_L is 0).
    const float n_y = is_two_mass(drive_.parameters().structure) ? t.measured.n_L : t.measured.n_M;
    emit(protocol::Command::Telemetry,
         Raw{clamped(tm->signals[0], t.measured.theta_y), clamped(tm->signals[1], n_y),
             clamped(tm->signals[2], t.control.w1)});
    const auto* ct = protocol::message_of(protocol::Command::ControllerTelemetry);
    const int limiter = (t.control.speed.active ? 1 : 0) | (t.control.current.active ? 2 : 0);
    emit(protocol::Command::ControllerTelemetry,
         Raw{clamped(ct->signals[0], t.control.error), limiter,
             std::min<std::int64_t>(ct->signals[2].raw_max, drive_.last_step_us())});
    const auto* it = protocol::message_of(protocol::Command::IntegratorTelemetry);
    emit(protocol::Command::IntegratorTelemetry,
         Raw{clamped(it->signals[0], t.x_R), clamped(it->signals[1], t.control.correction)});
    const auto* lt = protocol::message_of(protocol::Command::LimiterTelemetry);
    emit(protocol::Command::LimiterTelemetry, Raw{clamped(lt->signals[0], t.control.speed.e),
                                                  clamped(lt->signals[1], t.control.speed.w)});
    const auto* rt = protocol::message_of(protocol::Command::ReferenceTelemetry);
    emit(protocol::Command::ReferenceTelemetry,
         Raw{clamped(rt->signals[0], t.control.current.e), clamped(rt->signals[1], t.reference)});
  }

  // A measured value outside its signal's range is sent at the range's end, not refused.
  static std::int64_t clamped(const protocol::SignalDefinition& s, float v) {
    const std::int64_t raw = protocol::raw_of(s, v);
    return raw < s.raw_min ? s.raw_min : raw > s.raw_max ? s.raw_max : raw;
  }

  void emit(protocol::Command c, const Raw& raw) {
    protocol::CanFrame f;
    if (!protocol::encode_raw(c, node_, raw, f)) {
      return;  // cannot happen for in-range values; never a partial frame
    }
    if (count_ == kOutboxSize) {  // the oldest is dropped: the bus is not being served
      head_ = (head_ + 1) % kOutboxSize;
      --count_;
    }
    outbox_[(head_ + count_) % kOutboxSize] = f;
    ++count_;
  }

  Drive& drive_;
  std::uint8_t node_;
  RejectedFrames rejected_;
  RejectedFrames reported_;                           // as the last heartbeat reported them
  DriveState reported_state_ = DriveState::Disabled;  // as the last heartbeat reported them
  FaultCode reported_fault_ = FaultCode::None;
  bool unlocked_ = false;
  std::array<std::uint32_t, kParameterWords> staging_{};
  std::array<std::uint32_t, kIdentificationWords> identification_staging_{};
  std::uint8_t identification_sequence_ = 0;  // IdentificationSample.sequence of the next
  float telemetry_period_ = 0.0F;             // 0: off (TelemetryConfig)
  StepCount next_heartbeat_ = 0;              // controller steps
  StepCount next_telemetry_ = 0;
  std::array<protocol::CanFrame, kOutboxSize> outbox_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
};

}  // namespace slimo::firmware
