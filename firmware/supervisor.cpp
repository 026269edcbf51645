#include "firmware/supervisor.hpp"

namespace slimo::firmware {

CommandStatus Supervisor::enable(bool parameters_valid) {
  if (state_ != DriveState::Disabled) {
    return CommandStatus::RejectedState;
  }
  if (!parameters_valid) {
    state_ = DriveState::Fault;
    fault_ = FaultCode::InvalidParameters;
    bridge_ = false;
    return CommandStatus::RejectedParameters;
  }
  state_ = DriveState::Ready;
  bridge_ = true;
  return CommandStatus::Accepted;
}

CommandStatus Supervisor::disable() {
  bridge_ = false;
  if (state_ == DriveState::Fault) {
    return CommandStatus::Accepted;  // the latch stays
  }
  if (pending_ != FaultCode::None) {  // disabled during a fault's controlled stop
    state_ = DriveState::Fault;
    fault_ = pending_;
    pending_ = FaultCode::None;
    return CommandStatus::Accepted;
  }
  state_ = DriveState::Disabled;
  return CommandStatus::Accepted;
}

CommandStatus Supervisor::controlled_stop() {
  if (state_ != DriveState::Ready && state_ != DriveState::Running &&
      state_ != DriveState::Identifying) {
    return CommandStatus::RejectedState;
  }
  state_ = DriveState::Stopping;
  return CommandStatus::Accepted;
}

CommandStatus Supervisor::clear_faults(bool cause_gone) {
  if (state_ != DriveState::Fault) {
    return CommandStatus::RejectedState;
  }
  if (!cause_gone) {
    return CommandStatus::RejectedCauseActive;
  }
  state_ = DriveState::Disabled;
  fault_ = FaultCode::None;
  bridge_ = false;
  return CommandStatus::Accepted;
}

CommandStatus Supervisor::identify() {
  if (state_ != DriveState::Ready) {
    return CommandStatus::RejectedState;
  }
  state_ = DriveState::Identifying;
  return CommandStatus::Accepted;
}

void Supervisor::on_identification_end() {
  if (state_ == DriveState::Identifying) {
    state_ = DriveState::Ready;
  }
}

void Supervisor::on_setpoint() {
  if (state_ == DriveState::Ready) {
    state_ = DriveState::Running;
  }
}

void Supervisor::on_fault(FaultCode code, FaultAction action) {
  if (state_ == DriveState::Disabled || code == FaultCode::None) {
    return;  // nothing runs: nothing to protect
  }
  // Hardware faults, a power stage that never came up, and a board that reset on a processor
  // fault: the drive cannot be trusted to hold a position.
  const bool must_coast = code == FaultCode::OverCurrentTrip ||
                          code == FaultCode::PowerStageNotReady ||
                          code == FaultCode::MotorEncoderJump ||
                          code == FaultCode::LoadEncoderJump || code == FaultCode::ProcessorFault;
  if (state_ == DriveState::Fault) {
    if (must_coast) {
      bridge_ = false;  // a holding drive still coasts on a hardware fault
    }
    return;  // the first fault stays latched
  }
  if (must_coast || action == FaultAction::Coast) {
    state_ = DriveState::Fault;
    fault_ = pending_ != FaultCode::None ? pending_ : code;
    pending_ = FaultCode::None;
    bridge_ = false;
    return;
  }
  if (pending_ == FaultCode::None) {
    pending_ = code;
  }
  state_ = DriveState::Stopping;
}

void Supervisor::on_stop_complete() {
  if (state_ != DriveState::Stopping) {
    return;
  }
  if (pending_ != FaultCode::None) {
    state_ = DriveState::Fault;  // holding, bridge on
    fault_ = pending_;
    pending_ = FaultCode::None;
    return;
  }
  state_ = DriveState::Ready;
}

}  // namespace slimo::firmware
