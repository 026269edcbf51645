// The drive's state machine and its faults.
//
//   DISABLED --enable (valid parameters)--> READY --set point--> RUNNING
//   READY or RUNNING --controlled_stop--> STOPPING --standstill--> READY
//   READY --identify (a valid identification set)--> IDENTIFYING --its duration--> READY
//   IDENTIFYING --controlled_stop, or leaving its window (fault)--> STOPPING
//   any active state --fault, action Coast--> FAULT (bridge inhibited)
//   any active state --fault, action ControlledStop--> STOPPING --standstill--> FAULT (holding)
//   FAULT --clear_faults, once the cause is gone--> DISABLED
//   disable: from READY/RUNNING/IDENTIFYING/STOPPING to DISABLED (bridge inhibited); in FAULT it
//   only inhibits the bridge. A fault latches its code; only clear_faults leaves FAULT, and only
//   once its cause is gone.
//
// Fault action (parameter): Coast inhibits the bridge at once; ControlledStop ramps the speed
// limit to zero, then holds the position with the bridge on, and latches. An over-current
// trip and an encoder jump always coast: the power stage or the measurement is not to be
// trusted.
#pragma once

#include <cstdint>

#include "firmware/enum_names.hpp"
#include "firmware/parameter_set.hpp"

namespace slimo::firmware {

enum class DriveState : std::uint8_t {
  Disabled = 0,
  Ready = 1,
  Running = 2,
  Stopping = 3,
  Fault = 4,
  Identifying = 5,  // an identification experiment (identification_set.hpp) drives w_1
};

// Stable fault codes (README fault table). Append only.
enum class FaultCode : std::uint8_t {
  None = 0,
  ControlStepOverrun = 1,  // the step took longer than T_E
  MotorEncoderJump = 2,    // motor encoder moved more than max_speed allows in one step
  LoadEncoderJump = 3,
  OverCurrentTrip = 4,        // the power stage's over-current input
  CommandTimeout = 5,         // no valid set point for command_timeout while RUNNING
  InvalidParameters = 6,      // enable without a valid parameter set
  TravelLimit = 7,            // theta_y outside [travel_min, travel_max]
  BridgeFrameLoss = 8,        // SIL bridge samples lost or repeated too many times in a row
  ProcessorFault = 9,         // a CPU fault exception reset the board: latched at the next enable
  IdentificationTravel = 10,  // an identification left its window theta_0 +- travel
  IdentificationSpeed = 11,   // an identification exceeded its speed limit
  PowerStageNotReady = 12,    // the board's power stage never came up (hal: its gate driver)
};

// Limit-active conditions are flags, not faults.
enum LimitFlag : std::uint8_t { kCurrentLimitActive = 1U << 0U, kSpeedLimitActive = 1U << 1U };

enum class CommandStatus : std::uint8_t {
  Accepted = 0,
  RejectedState = 1,        // not allowed in the current state
  RejectedParameters = 2,   // the parameter set is invalid
  RejectedCauseActive = 3,  // clear_faults while the fault's cause persists
  RejectedValue = 4,        // a set point that is not finite or outside the travel
  RejectedQueueFull = 5,
};

class Supervisor {
 public:
  [[nodiscard]] DriveState state() const { return state_; }
  [[nodiscard]] FaultCode fault() const { return fault_; }
  [[nodiscard]] bool bridge_enabled() const { return bridge_; }
  // True while the speed limit ramps down (STOPPING) or after a stop (holding).
  [[nodiscard]] bool stop_requested() const { return state_ == DriveState::Stopping; }
  // A controlled stop ended in FAULT: the drive holds its position with the bridge on.
  [[nodiscard]] bool holding_in_fault() const { return state_ == DriveState::Fault && bridge_; }
  // The loop runs (computes w_1) whenever the bridge is on.
  [[nodiscard]] bool controlling() const { return bridge_; }
  // An identification experiment, not the control law, computes w_1.
  [[nodiscard]] bool identifying() const { return state_ == DriveState::Identifying; }

  CommandStatus enable(bool parameters_valid);
  CommandStatus disable();
  CommandStatus controlled_stop();
  CommandStatus clear_faults(bool cause_gone);
  // READY -> IDENTIFYING (the set has been validated by the caller).
  CommandStatus identify();
  // The experiment has run its duration: IDENTIFYING -> READY.
  void on_identification_end();
  // A valid set point arrived: READY -> RUNNING.
  void on_setpoint();
  // A fault was detected during a step (the first one latches).
  void on_fault(FaultCode code, FaultAction action);
  // The controlled stop has reached standstill.
  void on_stop_complete();

 private:
  DriveState state_ = DriveState::Disabled;
  FaultCode fault_ = FaultCode::None;
  FaultCode pending_ = FaultCode::None;  // fault waiting for the end of a controlled stop
  bool bridge_ = false;
};

}  // namespace slimo::firmware

// The printed names of the states and faults (name_of).
namespace slimo {

template <>
struct EnumNames<firmware::DriveState> {
  static constexpr std::array entries{
      EnumName{firmware::DriveState::Disabled, "DISABLED"},
      EnumName{firmware::DriveState::Ready, "READY"},
      EnumName{firmware::DriveState::Running, "RUNNING"},
      EnumName{firmware::DriveState::Stopping, "STOPPING"},
      EnumName{firmware::DriveState::Fault, "FAULT"},
      EnumName{firmware::DriveState::Identifying, "IDENTIFYING"},
  };
};

template <>
struct EnumNames<firmware::FaultCode> {
  static constexpr std::array entries{
      EnumName{firmware::FaultCode::None, "none"},
      EnumName{firmware::FaultCode::ControlStepOverrun, "control-step overrun"},
      EnumName{firmware::FaultCode::MotorEncoderJump, "motor encoder jump"},
      EnumName{firmware::FaultCode::LoadEncoderJump, "load encoder jump"},
      EnumName{firmware::FaultCode::OverCurrentTrip, "over-current trip"},
      EnumName{firmware::FaultCode::CommandTimeout, "command timeout"},
      EnumName{firmware::FaultCode::InvalidParameters, "invalid parameters"},
      EnumName{firmware::FaultCode::TravelLimit, "position outside the travel"},
      EnumName{firmware::FaultCode::BridgeFrameLoss, "bridge frames lost"},
      EnumName{firmware::FaultCode::ProcessorFault, "processor fault exception"},
      EnumName{firmware::FaultCode::IdentificationTravel, "identification left its travel"},
      EnumName{firmware::FaultCode::IdentificationSpeed, "identification exceeded its speed"},
      EnumName{firmware::FaultCode::PowerStageNotReady, "power stage not ready"},
  };
};

}  // namespace slimo
