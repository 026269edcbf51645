// Generated from firmware/protocol/protocol.toml by `slimo can tables`: do not edit.
// A test regenerates this file and compares it with the committed one.
// clang-format off
#pragma once

#include <cstdint>

#include "firmware/protocol/protocol_definition.hpp"

namespace slimo::firmware::protocol {

enum class Command : std::uint8_t {
  DriveCommand = 0,
  Heartbeat = 1,
  PositionSetpoint = 2,
  Telemetry = 3,
  ControllerTelemetry = 4,
  ParameterUnlock = 5,
  ParameterWrite = 6,
  ParameterCommit = 7,
  ParameterRead = 8,
  ParameterValue = 9,
  ParameterStatus = 10,
  TelemetryConfig = 11,
  LimiterTelemetry = 12,
  ReferenceTelemetry = 13,
  IntegratorTelemetry = 14,
  SilSample = 16,
  SilDac = 17,
  SilSpeed = 18,
  BoardStatusRequest = 19,
  BoardStatus = 20,
  BoardClock = 21,
};

enum class DriveCommandAction : std::int64_t {
  Enable = 1,
  Disable = 2,
  ClearFaults = 3,
  ControlledStop = 4,
};
inline constexpr ValueName kDriveCommand_action_values[] = {
    {1, "Enable"},
    {2, "Disable"},
    {3, "ClearFaults"},
    {4, "ControlledStop"},
};
inline constexpr SignalDefinition kDriveCommandSignals[] = {
    {"action", 0, 8, false, 1.0F, 0.0F, 1.0F, 1, 4, "1", "0", "1", "4", "", "Requested transition.", kDriveCommand_action_values, 4, false},
};
namespace signal::DriveCommand {
inline constexpr std::uint8_t action = 0;
}  // namespace signal::DriveCommand

enum class HeartbeatState : std::int64_t {
  Disabled = 0,
  Ready = 1,
  Running = 2,
  Stopping = 3,
  Fault = 4,
};
inline constexpr ValueName kHeartbeat_state_values[] = {
    {0, "Disabled"},
    {1, "Ready"},
    {2, "Running"},
    {3, "Stopping"},
    {4, "Fault"},
};
enum class HeartbeatFault : std::int64_t {
  None = 0,
  ControlStepOverrun = 1,
  MotorEncoderJump = 2,
  LoadEncoderJump = 3,
  OverCurrentTrip = 4,
  CommandTimeout = 5,
  InvalidParameters = 6,
  TravelLimit = 7,
  BridgeFrameLoss = 8,
  ProcessorFault = 9,
};
inline constexpr ValueName kHeartbeat_fault_values[] = {
    {0, "None"},
    {1, "ControlStepOverrun"},
    {2, "MotorEncoderJump"},
    {3, "LoadEncoderJump"},
    {4, "OverCurrentTrip"},
    {5, "CommandTimeout"},
    {6, "InvalidParameters"},
    {7, "TravelLimit"},
    {8, "BridgeFrameLoss"},
    {9, "ProcessorFault"},
};
inline constexpr SignalDefinition kHeartbeatSignals[] = {
    {"state", 0, 8, false, 1.0F, 0.0F, 1.0F, 0, 4, "1", "0", "0", "4", "", "Supervisor state (firmware/supervisor.hpp).", kHeartbeat_state_values, 5, false},
    {"fault", 8, 8, false, 1.0F, 0.0F, 1.0F, 0, 255, "1", "0", "0", "255", "", "Latched fault code (stable, append only).", kHeartbeat_fault_values, 10, false},
    {"speed_limited", 16, 1, false, 1.0F, 0.0F, 1.0F, 0, 1, "1", "0", "0", "1", "", "Speed limiter L_n active at the last step.", nullptr, 0, false},
    {"current_limited", 17, 1, false, 1.0F, 0.0F, 1.0F, 0, 1, "1", "0", "0", "1", "", "Current limiter L_1 active at the last step.", nullptr, 0, false},
    {"bridge_enabled", 18, 1, false, 1.0F, 0.0F, 1.0F, 0, 1, "1", "0", "0", "1", "", "Power bridge enabled.", nullptr, 0, false},
    {"parameters_unlocked", 19, 1, false, 1.0F, 0.0F, 1.0F, 0, 1, "1", "0", "0", "1", "", "Parameter writes unlocked.", nullptr, 0, false},
    {"rejected_frames", 24, 16, false, 1.0F, 0.0F, 1.0F, 0, 65535, "1", "0", "0", "65535", "", "Malformed or refused frames since start (wraps).", nullptr, 0, false},
    {"rejected_reasons", 40, 5, false, 1.0F, 0.0F, 1.0F, 0, 31, "1", "0", "0", "31", "", "Why frames were refused since the last heartbeat, one bit each: 1 wrong length, 2 unknown command, 4 value out of range, 8 extended, remote or error frame, 16 command not allowed now.", nullptr, 0, false},
};
namespace signal::Heartbeat {
inline constexpr std::uint8_t state = 0;
inline constexpr std::uint8_t fault = 1;
inline constexpr std::uint8_t speed_limited = 2;
inline constexpr std::uint8_t current_limited = 3;
inline constexpr std::uint8_t bridge_enabled = 4;
inline constexpr std::uint8_t parameters_unlocked = 5;
inline constexpr std::uint8_t rejected_frames = 6;
inline constexpr std::uint8_t rejected_reasons = 7;
}  // namespace signal::Heartbeat

inline constexpr SignalDefinition kPositionSetpointSignals[] = {
    {"setpoint", 0, 32, true, 1e-06F, 0.0F, 1000000.0F, -2000000000, 2000000000, "1e-06", "0", "-2000", "2000", "p.u.", "theta_c in per-unit displacement (or n_c in per-unit speed).", nullptr, 0, false},
};
namespace signal::PositionSetpoint {
inline constexpr std::uint8_t setpoint = 0;
}  // namespace signal::PositionSetpoint

inline constexpr SignalDefinition kTelemetrySignals[] = {
    {"position", 0, 32, true, 1e-06F, 0.0F, 1000000.0F, -2147000000, 2147000000, "1e-06", "0", "-2147", "2147", "p.u.", "Controlled position theta_y.", nullptr, 0, false},
    {"speed", 32, 16, true, 0.0001F, 0.0F, 10000.0F, -32768, 32767, "0.0001", "0", "-3.2768", "3.2767", "p.u.", "Measured speed n (load speed for the two-mass axis).", nullptr, 0, false},
    {"current_reference", 48, 16, true, 0.0001F, 0.0F, 10000.0F, -32768, 32767, "0.0001", "0", "-3.2768", "3.2767", "p.u.", "w_1 sent to the analog current loop.", nullptr, 0, false},
};
namespace signal::Telemetry {
inline constexpr std::uint8_t position = 0;
inline constexpr std::uint8_t speed = 1;
inline constexpr std::uint8_t current_reference = 2;
}  // namespace signal::Telemetry

enum class ControllerTelemetryActiveLimiter : std::int64_t {
  None = 0,
  Speed = 1,
  Current = 2,
  Both = 3,
};
inline constexpr ValueName kControllerTelemetry_active_limiter_values[] = {
    {0, "None"},
    {1, "Speed"},
    {2, "Current"},
    {3, "Both"},
};
inline constexpr SignalDefinition kControllerTelemetrySignals[] = {
    {"error", 0, 32, true, 1e-06F, 0.0F, 1000000.0F, -2147000000, 2147000000, "1e-06", "0", "-2147", "2147", "p.u.", "e = theta_c - theta_y (2.29).", nullptr, 0, false},
    {"active_limiter", 32, 2, false, 1.0F, 0.0F, 1.0F, 0, 3, "1", "0", "0", "3", "", "Limiters in limitation.", kControllerTelemetry_active_limiter_values, 4, false},
    {"step_time", 34, 14, false, 1.0F, 0.0F, 1.0F, 0, 16383, "1", "0", "0", "16383", "us", "Duration of the last control step.", nullptr, 0, true},
};
namespace signal::ControllerTelemetry {
inline constexpr std::uint8_t error = 0;
inline constexpr std::uint8_t active_limiter = 1;
inline constexpr std::uint8_t step_time = 2;
}  // namespace signal::ControllerTelemetry

inline constexpr SignalDefinition kParameterUnlockSignals[] = {
    {"key", 0, 32, false, 1.0F, 0.0F, 1.0F, 0, 4294967295, "1", "0", "0", "4294967295", "", "Must be 0x4F4D4C53 ('SLMO').", nullptr, 0, false},
};
namespace signal::ParameterUnlock {
inline constexpr std::uint8_t key = 0;
}  // namespace signal::ParameterUnlock

inline constexpr SignalDefinition kParameterWriteSignals[] = {
    {"index", 0, 8, false, 1.0F, 0.0F, 1.0F, 0, 255, "1", "0", "0", "255", "", "Word index in the parameter set.", nullptr, 0, false},
    {"word", 8, 32, false, 1.0F, 0.0F, 1.0F, 0, 4294967295, "1", "0", "0", "4294967295", "", "The word, little-endian as stored.", nullptr, 0, false},
};
namespace signal::ParameterWrite {
inline constexpr std::uint8_t index = 0;
inline constexpr std::uint8_t word = 1;
}  // namespace signal::ParameterWrite

inline constexpr SignalDefinition kParameterCommitSignals[] = {
    {"crc", 0, 32, false, 1.0F, 0.0F, 1.0F, 0, 4294967295, "1", "0", "0", "4294967295", "", "CRC-32 of the staged set.", nullptr, 0, false},
};
namespace signal::ParameterCommit {
inline constexpr std::uint8_t crc = 0;
}  // namespace signal::ParameterCommit

inline constexpr SignalDefinition kParameterReadSignals[] = {
    {"index", 0, 8, false, 1.0F, 0.0F, 1.0F, 0, 255, "1", "0", "0", "255", "", "Word index in the parameter set.", nullptr, 0, false},
};
namespace signal::ParameterRead {
inline constexpr std::uint8_t index = 0;
}  // namespace signal::ParameterRead

inline constexpr SignalDefinition kParameterValueSignals[] = {
    {"index", 0, 8, false, 1.0F, 0.0F, 1.0F, 0, 255, "1", "0", "0", "255", "", "Word index in the parameter set.", nullptr, 0, false},
    {"word", 8, 32, false, 1.0F, 0.0F, 1.0F, 0, 4294967295, "1", "0", "0", "4294967295", "", "The word, little-endian as stored.", nullptr, 0, false},
};
namespace signal::ParameterValue {
inline constexpr std::uint8_t index = 0;
inline constexpr std::uint8_t word = 1;
}  // namespace signal::ParameterValue

enum class ParameterStatusResult : std::int64_t {
  Accepted = 0,
  Locked = 1,
  Running = 2,
  BadCrc = 3,
  Invalid = 4,
  BadIndex = 5,
};
inline constexpr ValueName kParameterStatus_result_values[] = {
    {0, "Accepted"},
    {1, "Locked"},
    {2, "Running"},
    {3, "BadCrc"},
    {4, "Invalid"},
    {5, "BadIndex"},
};
inline constexpr SignalDefinition kParameterStatusSignals[] = {
    {"result", 0, 8, false, 1.0F, 0.0F, 1.0F, 0, 5, "1", "0", "0", "5", "", "Outcome.", kParameterStatus_result_values, 6, false},
    {"field", 8, 8, false, 1.0F, 0.0F, 1.0F, 0, 255, "1", "0", "0", "255", "", "Validation field code when Invalid (firmware/parameter_validation.hpp).", nullptr, 0, false},
};
namespace signal::ParameterStatus {
inline constexpr std::uint8_t result = 0;
inline constexpr std::uint8_t field = 1;
}  // namespace signal::ParameterStatus

inline constexpr SignalDefinition kTelemetryConfigSignals[] = {
    {"period", 0, 16, false, 1.0F, 0.0F, 1.0F, 0, 60000, "1", "0", "0", "60000", "ms", "Telemetry period.", nullptr, 0, false},
};
namespace signal::TelemetryConfig {
inline constexpr std::uint8_t period = 0;
}  // namespace signal::TelemetryConfig

inline constexpr SignalDefinition kLimiterTelemetrySignals[] = {
    {"speed_limiter_input", 0, 32, true, 1e-05F, 0.0F, 100000.0F, -2147400000, 2147400000, "1e-05", "0", "-21474", "21474", "p.u.", "e_n (2.3).", nullptr, 0, false},
    {"speed_limiter_output", 32, 32, true, 1e-05F, 0.0F, 100000.0F, -2147400000, 2147400000, "1e-05", "0", "-21474", "21474", "p.u.", "w_n.", nullptr, 0, false},
};
namespace signal::LimiterTelemetry {
inline constexpr std::uint8_t speed_limiter_input = 0;
inline constexpr std::uint8_t speed_limiter_output = 1;
}  // namespace signal::LimiterTelemetry

inline constexpr SignalDefinition kReferenceTelemetrySignals[] = {
    {"current_limiter_input", 0, 32, true, 1e-05F, 0.0F, 100000.0F, -2147400000, 2147400000, "1e-05", "0", "-21474", "21474", "p.u.", "e_1.", nullptr, 0, false},
    {"reference", 32, 32, true, 1e-06F, 0.0F, 1000000.0F, -2147000000, 2147000000, "1e-06", "0", "-2147", "2147", "p.u.", "theta_c (or n_c) in force.", nullptr, 0, false},
};
namespace signal::ReferenceTelemetry {
inline constexpr std::uint8_t current_limiter_input = 0;
inline constexpr std::uint8_t reference = 1;
}  // namespace signal::ReferenceTelemetry

inline constexpr SignalDefinition kIntegratorTelemetrySignals[] = {
    {"integrator", 0, 32, true, 1e-05F, 0.0F, 100000.0F, -2147400000, 2147400000, "1e-05", "0", "-21474", "21474", "p.u.", "x_R (2.22).", nullptr, 0, false},
    {"correction", 32, 32, true, 1e-05F, 0.0F, 100000.0F, -2147400000, 2147400000, "1e-05", "0", "-21474", "21474", "p.u.", "(1/K_R) sum (e_i - w_i) taken at k+1 (2.20-2.22).", nullptr, 0, false},
};
namespace signal::IntegratorTelemetry {
inline constexpr std::uint8_t integrator = 0;
inline constexpr std::uint8_t correction = 1;
}  // namespace signal::IntegratorTelemetry

inline constexpr SignalDefinition kSilSampleSignals[] = {
    {"sequence", 0, 16, false, 1.0F, 0.0F, 1.0F, 0, 65535, "1", "0", "0", "65535", "", "Sample number (wraps); detects lost, repeated or reordered frames.", nullptr, 0, false},
    {"motor_counts", 16, 24, false, 1.0F, 0.0F, 1.0F, 0, 16777215, "1", "0", "0", "16777215", "", "Motor encoder counter, low 24 bits.", nullptr, 0, false},
    {"load_counts", 40, 24, false, 1.0F, 0.0F, 1.0F, 0, 16777215, "1", "0", "0", "16777215", "", "Load encoder counter, low 24 bits.", nullptr, 0, false},
};
namespace signal::SilSample {
inline constexpr std::uint8_t sequence = 0;
inline constexpr std::uint8_t motor_counts = 1;
inline constexpr std::uint8_t load_counts = 2;
}  // namespace signal::SilSample

inline constexpr SignalDefinition kSilDacSignals[] = {
    {"sequence", 0, 16, false, 1.0F, 0.0F, 1.0F, 0, 65535, "1", "0", "0", "65535", "", "Sequence number of the SilSample answered.", nullptr, 0, false},
    {"dac_code", 16, 16, true, 1.0F, 0.0F, 1.0F, -32768, 32767, "1", "0", "-32768", "32767", "", "Signed DAC code of w_1.", nullptr, 0, false},
    {"bridge_enable", 32, 1, false, 1.0F, 0.0F, 1.0F, 0, 1, "1", "0", "0", "1", "", "Power bridge enabled.", nullptr, 0, false},
    {"step_ticks", 40, 24, false, 1.0F, 0.0F, 1.0F, 0, 16777215, "1", "0", "0", "16777215", "", "Duration of the control step in the board timer's ticks (saturates; 0 on the host SIL's virtual timer).", nullptr, 0, true},
};
namespace signal::SilDac {
inline constexpr std::uint8_t sequence = 0;
inline constexpr std::uint8_t dac_code = 1;
inline constexpr std::uint8_t bridge_enable = 2;
inline constexpr std::uint8_t step_ticks = 3;
}  // namespace signal::SilDac

inline constexpr SignalDefinition kSilSpeedSignals[] = {
    {"motor_speed", 0, 32, true, 1e-07F, 0.0F, 10000000.0F, -2140000000, 2140000000, "1e-07", "0", "-214", "214", "p.u.", "n_M as a tachometer would read it.", nullptr, 0, false},
    {"load_speed", 32, 32, true, 1e-07F, 0.0F, 10000000.0F, -2140000000, 2140000000, "1e-07", "0", "-214", "214", "p.u.", "n_L.", nullptr, 0, false},
};
namespace signal::SilSpeed {
inline constexpr std::uint8_t motor_speed = 0;
inline constexpr std::uint8_t load_speed = 1;
}  // namespace signal::SilSpeed

enum class BoardStatusProcessorFault : std::int64_t {
  None = 0,
  HardFault = 1,
  MemManage = 2,
  BusFault = 3,
  UsageFault = 4,
};
inline constexpr ValueName kBoardStatus_processor_fault_values[] = {
    {0, "None"},
    {1, "HardFault"},
    {2, "MemManage"},
    {3, "BusFault"},
    {4, "UsageFault"},
};
inline constexpr SignalDefinition kBoardStatusSignals[] = {
    {"stack_used", 0, 16, false, 1.0F, 0.0F, 1.0F, 0, 65535, "1", "0", "0", "65535", "B", "Deepest stack use since reset, measured on the painted stack.", nullptr, 0, false},
    {"stack_size", 16, 16, false, 1.0F, 0.0F, 1.0F, 0, 65535, "1", "0", "0", "65535", "B", "Size of the stack region.", nullptr, 0, false},
    {"processor_fault", 32, 8, false, 1.0F, 0.0F, 1.0F, 0, 4, "1", "0", "0", "4", "", "The CPU fault exception that last reset the board (latched as fault 9).", kBoardStatus_processor_fault_values, 5, false},
    {"timer_khz", 40, 16, false, 1.0F, 0.0F, 1.0F, 0, 65535, "1", "0", "0", "65535", "kHz", "Rate of the timer that times the control step (SilDac.step_ticks).", nullptr, 0, false},
};
namespace signal::BoardStatus {
inline constexpr std::uint8_t stack_used = 0;
inline constexpr std::uint8_t stack_size = 1;
inline constexpr std::uint8_t processor_fault = 2;
inline constexpr std::uint8_t timer_khz = 3;
}  // namespace signal::BoardStatus

enum class BoardClockSource : std::int64_t {
  SilSamples = 0,
  Timer = 1,
};
inline constexpr ValueName kBoardClock_source_values[] = {
    {0, "SilSamples"},
    {1, "Timer"},
};
inline constexpr SignalDefinition kBoardClockSignals[] = {
    {"source", 0, 8, false, 1.0F, 0.0F, 1.0F, 0, 1, "1", "0", "0", "1", "", "SilSamples: one step per SilSample (lockstep with the plant); Timer: one step per T_E tick of the board's timer.", kBoardClock_source_values, 2, false},
};
namespace signal::BoardClock {
inline constexpr std::uint8_t source = 0;
}  // namespace signal::BoardClock

inline constexpr MessageDefinition kMessages[] = {
    {"DriveCommand", 0, 1, "Host", "Drive", 0, "NMT-like state commands of the drive (supervisor).", kDriveCommandSignals, 1},
    {"Heartbeat", 1, 6, "Drive", "Host", 100, "Drive state, latched fault and limiter flags; cyclic.", kHeartbeatSignals, 8},
    {"PositionSetpoint", 2, 4, "Host", "Drive", 0, "Set point theta_c (or n_c for the speed structure); feeds the command watchdog.", kPositionSetpointSignals, 1},
    {"Telemetry", 3, 8, "Drive", "Host", 0, "Measured state and current reference; rate set by TelemetryConfig (default off).", kTelemetrySignals, 3},
    {"ControllerTelemetry", 4, 6, "Drive", "Host", 0, "Control error, active limiter and step time; same rate as Telemetry.", kControllerTelemetrySignals, 3},
    {"ParameterUnlock", 5, 4, "Host", "Drive", 0, "Unlocks parameter writes while the drive is disabled.", kParameterUnlockSignals, 1},
    {"ParameterWrite", 6, 5, "Host", "Drive", 0, "One 32-bit word of the binary parameter set into the staging copy.", kParameterWriteSignals, 2},
    {"ParameterCommit", 7, 4, "Host", "Drive", 0, "Applies the staged parameter set atomically if its CRC-32 and validation pass.", kParameterCommitSignals, 1},
    {"ParameterRead", 8, 1, "Host", "Drive", 0, "Asks for one word of the running parameter set.", kParameterReadSignals, 1},
    {"ParameterValue", 9, 5, "Drive", "Host", 0, "One word of the running parameter set (answer to ParameterRead; also logged at start).", kParameterValueSignals, 2},
    {"ParameterStatus", 10, 2, "Drive", "Host", 0, "Result of a parameter unlock, write or commit.", kParameterStatusSignals, 2},
    {"TelemetryConfig", 11, 2, "Host", "Drive", 0, "Period of Telemetry and ControllerTelemetry; 0 turns them off (the default).", kTelemetryConfigSignals, 1},
    {"LimiterTelemetry", 12, 8, "Drive", "Host", 0, "The speed limiter's input and output; same rate as Telemetry.", kLimiterTelemetrySignals, 2},
    {"ReferenceTelemetry", 13, 8, "Drive", "Host", 0, "The current limiter's input and the reference in force; same rate as Telemetry.", kReferenceTelemetrySignals, 2},
    {"IntegratorTelemetry", 14, 8, "Drive", "Host", 0, "The integrator and its correction in limitation; same rate as Telemetry.", kIntegratorTelemetrySignals, 2},
    {"SilSample", 16, 8, "Plant", "Drive", 0, "SIL bridge, plant to controller: the encoder counters at a sampling instant.", kSilSampleSignals, 3},
    {"SilDac", 17, 8, "Drive", "Plant", 0, "SIL bridge, controller to plant: the DAC code of w_1, the bridge enable and the cost of the step for a sample.", kSilDacSignals, 4},
    {"SilSpeed", 18, 8, "Plant", "Drive", 0, "SIL bridge, plant to controller: the speed sensors' readings, sent before a SilSample when the controller feeds them back (speed source: sensor).", kSilSpeedSignals, 2},
    {"BoardStatusRequest", 19, 0, "Host", "Drive", 0, "Asks a board for its BoardStatus.", nullptr, 0},
    {"BoardStatus", 20, 7, "Drive", "Host", 0, "The board's health, answering BoardStatusRequest: stack high-water mark (stack painting), the processor fault that last reset it, and its timer's rate.", kBoardStatusSignals, 4},
    {"BoardClock", 21, 1, "Host", "Drive", 0, "What paces a board's control step, accepted while the drive is disabled. A board powers up paced by SIL samples (a PIL run) when it has no encoder hardware.", kBoardClockSignals, 1},
};

inline constexpr std::int8_t kMessageByCommand[kCommandCount] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, -1, 15, 16, 17, 18, 19, 20, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1};

inline constexpr ProtocolDefinition kProtocol{"slimo", 1, 1000000, "Host Drive Plant", kMessages, 21, kMessageByCommand};

}  // namespace slimo::firmware::protocol
