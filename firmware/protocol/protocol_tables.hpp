// Generated from firmware/protocol/protocol.toml by slimo-protocol-gen: do not edit.
// A test regenerates this file and compares it with the committed one.
// clang-format off
#pragma once

#include <cstdint>

#include "firmware/protocol/protocol_definition.hpp"
#include "firmware/supervisor.hpp"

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
  IdentificationWrite = 15,
  BoardStatusRequest = 19,
  BoardStatus = 20,
  IdentificationStart = 25,
  IdentificationStatus = 26,
  IdentificationSample = 27,
  IdentificationCurrent = 28,
};

enum class DriveCommandAction : std::int64_t {
  Enable = 1,
  Disable = 2,
  ClearFaults = 3,
  ControlledStop = 4,
};
inline constexpr SignalDefinition kDriveCommandSignals[] = {
    {0, 8, false, 1.0F, 0.0F, 1.0F, 1, 4},
};
namespace signal::DriveCommand {
inline constexpr std::uint8_t action = 0;
}  // namespace signal::DriveCommand

// Heartbeat.state carries firmware::DriveState (firmware/supervisor.hpp): the same names and values.
static_assert(static_cast<std::int64_t>(firmware::DriveState::Disabled) == 0);
static_assert(static_cast<std::int64_t>(firmware::DriveState::Ready) == 1);
static_assert(static_cast<std::int64_t>(firmware::DriveState::Running) == 2);
static_assert(static_cast<std::int64_t>(firmware::DriveState::Stopping) == 3);
static_assert(static_cast<std::int64_t>(firmware::DriveState::Fault) == 4);
static_assert(static_cast<std::int64_t>(firmware::DriveState::Identifying) == 5);
// Heartbeat.fault carries firmware::FaultCode (firmware/supervisor.hpp): the same names and values.
static_assert(static_cast<std::int64_t>(firmware::FaultCode::None) == 0);
static_assert(static_cast<std::int64_t>(firmware::FaultCode::ControlStepOverrun) == 1);
static_assert(static_cast<std::int64_t>(firmware::FaultCode::MotorEncoderJump) == 2);
static_assert(static_cast<std::int64_t>(firmware::FaultCode::LoadEncoderJump) == 3);
static_assert(static_cast<std::int64_t>(firmware::FaultCode::OverCurrentTrip) == 4);
static_assert(static_cast<std::int64_t>(firmware::FaultCode::CommandTimeout) == 5);
static_assert(static_cast<std::int64_t>(firmware::FaultCode::InvalidParameters) == 6);
static_assert(static_cast<std::int64_t>(firmware::FaultCode::TravelLimit) == 7);
static_assert(static_cast<std::int64_t>(firmware::FaultCode::BridgeFrameLoss) == 8);
static_assert(static_cast<std::int64_t>(firmware::FaultCode::ProcessorFault) == 9);
static_assert(static_cast<std::int64_t>(firmware::FaultCode::IdentificationTravel) == 10);
static_assert(static_cast<std::int64_t>(firmware::FaultCode::IdentificationSpeed) == 11);
static_assert(static_cast<std::int64_t>(firmware::FaultCode::PowerStageNotReady) == 12);
inline constexpr SignalDefinition kHeartbeatSignals[] = {
    {0, 8, false, 1.0F, 0.0F, 1.0F, 0, 5},
    {8, 8, false, 1.0F, 0.0F, 1.0F, 0, 255},
    {16, 1, false, 1.0F, 0.0F, 1.0F, 0, 1},
    {17, 1, false, 1.0F, 0.0F, 1.0F, 0, 1},
    {18, 1, false, 1.0F, 0.0F, 1.0F, 0, 1},
    {19, 1, false, 1.0F, 0.0F, 1.0F, 0, 1},
    {24, 16, false, 1.0F, 0.0F, 1.0F, 0, 65535},
    {40, 5, false, 1.0F, 0.0F, 1.0F, 0, 31},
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
    {0, 32, true, 1e-06F, 0.0F, 1000000.0F, -2000000000, 2000000000},
};
namespace signal::PositionSetpoint {
inline constexpr std::uint8_t setpoint = 0;
}  // namespace signal::PositionSetpoint

inline constexpr SignalDefinition kTelemetrySignals[] = {
    {0, 32, true, 1e-06F, 0.0F, 1000000.0F, -2147000000, 2147000000},
    {32, 16, true, 0.0001F, 0.0F, 10000.0F, -32768, 32767},
    {48, 16, true, 0.0001F, 0.0F, 10000.0F, -32768, 32767},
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
inline constexpr SignalDefinition kControllerTelemetrySignals[] = {
    {0, 32, true, 1e-06F, 0.0F, 1000000.0F, -2147000000, 2147000000},
    {32, 2, false, 1.0F, 0.0F, 1.0F, 0, 3},
    {34, 14, false, 1.0F, 0.0F, 1.0F, 0, 16383},
};
namespace signal::ControllerTelemetry {
inline constexpr std::uint8_t error = 0;
inline constexpr std::uint8_t active_limiter = 1;
inline constexpr std::uint8_t step_time = 2;
}  // namespace signal::ControllerTelemetry

inline constexpr SignalDefinition kParameterUnlockSignals[] = {
    {0, 32, false, 1.0F, 0.0F, 1.0F, 0, 4294967295},
};
namespace signal::ParameterUnlock {
inline constexpr std::uint8_t key = 0;
}  // namespace signal::ParameterUnlock

inline constexpr SignalDefinition kParameterWriteSignals[] = {
    {0, 8, false, 1.0F, 0.0F, 1.0F, 0, 255},
    {8, 32, false, 1.0F, 0.0F, 1.0F, 0, 4294967295},
};
namespace signal::ParameterWrite {
inline constexpr std::uint8_t index = 0;
inline constexpr std::uint8_t word = 1;
}  // namespace signal::ParameterWrite

inline constexpr SignalDefinition kParameterCommitSignals[] = {
    {0, 32, false, 1.0F, 0.0F, 1.0F, 0, 4294967295},
};
namespace signal::ParameterCommit {
inline constexpr std::uint8_t crc = 0;
}  // namespace signal::ParameterCommit

inline constexpr SignalDefinition kParameterReadSignals[] = {
    {0, 8, false, 1.0F, 0.0F, 1.0F, 0, 255},
};
namespace signal::ParameterRead {
inline constexpr std::uint8_t index = 0;
}  // namespace signal::ParameterRead

inline constexpr SignalDefinition kParameterValueSignals[] = {
    {0, 8, false, 1.0F, 0.0F, 1.0F, 0, 255},
    {8, 32, false, 1.0F, 0.0F, 1.0F, 0, 4294967295},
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
inline constexpr SignalDefinition kParameterStatusSignals[] = {
    {0, 8, false, 1.0F, 0.0F, 1.0F, 0, 5},
    {8, 8, false, 1.0F, 0.0F, 1.0F, 0, 255},
};
namespace signal::ParameterStatus {
inline constexpr std::uint8_t result = 0;
inline constexpr std::uint8_t field = 1;
}  // namespace signal::ParameterStatus

inline constexpr SignalDefinition kTelemetryConfigSignals[] = {
    {0, 16, false, 1.0F, 0.0F, 1.0F, 0, 60000},
};
namespace signal::TelemetryConfig {
inline constexpr std::uint8_t period = 0;
}  // namespace signal::TelemetryConfig

inline constexpr SignalDefinition kLimiterTelemetrySignals[] = {
    {0, 32, true, 1e-05F, 0.0F, 100000.0F, -2147400000, 2147400000},
    {32, 32, true, 1e-05F, 0.0F, 100000.0F, -2147400000, 2147400000},
};
namespace signal::LimiterTelemetry {
inline constexpr std::uint8_t speed_limiter_input = 0;
inline constexpr std::uint8_t speed_limiter_output = 1;
}  // namespace signal::LimiterTelemetry

inline constexpr SignalDefinition kReferenceTelemetrySignals[] = {
    {0, 32, true, 1e-05F, 0.0F, 100000.0F, -2147400000, 2147400000},
    {32, 32, true, 1e-06F, 0.0F, 1000000.0F, -2147000000, 2147000000},
};
namespace signal::ReferenceTelemetry {
inline constexpr std::uint8_t current_limiter_input = 0;
inline constexpr std::uint8_t reference = 1;
}  // namespace signal::ReferenceTelemetry

inline constexpr SignalDefinition kIntegratorTelemetrySignals[] = {
    {0, 32, true, 1e-05F, 0.0F, 100000.0F, -2147400000, 2147400000},
    {32, 32, true, 1e-05F, 0.0F, 100000.0F, -2147400000, 2147400000},
};
namespace signal::IntegratorTelemetry {
inline constexpr std::uint8_t integrator = 0;
inline constexpr std::uint8_t correction = 1;
}  // namespace signal::IntegratorTelemetry

inline constexpr SignalDefinition kIdentificationWriteSignals[] = {
    {0, 8, false, 1.0F, 0.0F, 1.0F, 0, 255},
    {8, 32, false, 1.0F, 0.0F, 1.0F, 0, 4294967295},
};
namespace signal::IdentificationWrite {
inline constexpr std::uint8_t index = 0;
inline constexpr std::uint8_t word = 1;
}  // namespace signal::IdentificationWrite

enum class BoardStatusProcessorFault : std::int64_t {
  None = 0,
  HardFault = 1,
  MemManage = 2,
  BusFault = 3,
  UsageFault = 4,
};
inline constexpr SignalDefinition kBoardStatusSignals[] = {
    {0, 16, false, 1.0F, 0.0F, 1.0F, 0, 65535},
    {16, 16, false, 1.0F, 0.0F, 1.0F, 0, 65535},
    {32, 8, false, 1.0F, 0.0F, 1.0F, 0, 4},
    {40, 16, false, 1.0F, 0.0F, 1.0F, 0, 65535},
};
namespace signal::BoardStatus {
inline constexpr std::uint8_t stack_used = 0;
inline constexpr std::uint8_t stack_size = 1;
inline constexpr std::uint8_t processor_fault = 2;
inline constexpr std::uint8_t timer_khz = 3;
}  // namespace signal::BoardStatus

inline constexpr SignalDefinition kIdentificationStartSignals[] = {
    {0, 32, false, 1.0F, 0.0F, 1.0F, 0, 4294967295},
};
namespace signal::IdentificationStart {
inline constexpr std::uint8_t crc = 0;
}  // namespace signal::IdentificationStart

enum class IdentificationStatusResult : std::int64_t {
  Accepted = 0,
  NotReady = 1,
  BadCrc = 2,
  Invalid = 3,
  BadIndex = 4,
};
inline constexpr SignalDefinition kIdentificationStatusSignals[] = {
    {0, 8, false, 1.0F, 0.0F, 1.0F, 0, 4},
    {8, 8, false, 1.0F, 0.0F, 1.0F, 0, 255},
};
namespace signal::IdentificationStatus {
inline constexpr std::uint8_t result = 0;
inline constexpr std::uint8_t field = 1;
}  // namespace signal::IdentificationStatus

inline constexpr SignalDefinition kIdentificationSampleSignals[] = {
    {0, 8, false, 1.0F, 0.0F, 1.0F, 0, 255},
    {8, 20, false, 1.0F, 0.0F, 1.0F, 0, 1048575},
    {28, 20, false, 1.0F, 0.0F, 1.0F, 0, 1048575},
    {48, 16, true, 0.0001F, 0.0F, 10000.0F, -32768, 32767},
};
namespace signal::IdentificationSample {
inline constexpr std::uint8_t sequence = 0;
inline constexpr std::uint8_t motor_counts = 1;
inline constexpr std::uint8_t load_counts = 2;
inline constexpr std::uint8_t current_reference = 3;
}  // namespace signal::IdentificationSample

inline constexpr SignalDefinition kIdentificationCurrentSignals[] = {
    {0, 8, false, 1.0F, 0.0F, 1.0F, 0, 255},
    {8, 16, true, 0.0002F, 0.0F, 5000.0F, -32768, 32767},
    {24, 16, false, 1.0F, 0.0F, 1.0F, 1, 65535},
};
namespace signal::IdentificationCurrent {
inline constexpr std::uint8_t sequence = 0;
inline constexpr std::uint8_t measured_current = 1;
inline constexpr std::uint8_t samples = 2;
}  // namespace signal::IdentificationCurrent

inline constexpr MessageDefinition kMessages[] = {
    {0, 1, kDriveCommandSignals, 1},  // DriveCommand
    {1, 6, kHeartbeatSignals, 8},  // Heartbeat
    {2, 4, kPositionSetpointSignals, 1},  // PositionSetpoint
    {3, 8, kTelemetrySignals, 3},  // Telemetry
    {4, 6, kControllerTelemetrySignals, 3},  // ControllerTelemetry
    {5, 4, kParameterUnlockSignals, 1},  // ParameterUnlock
    {6, 5, kParameterWriteSignals, 2},  // ParameterWrite
    {7, 4, kParameterCommitSignals, 1},  // ParameterCommit
    {8, 1, kParameterReadSignals, 1},  // ParameterRead
    {9, 5, kParameterValueSignals, 2},  // ParameterValue
    {10, 2, kParameterStatusSignals, 2},  // ParameterStatus
    {11, 2, kTelemetryConfigSignals, 1},  // TelemetryConfig
    {12, 8, kLimiterTelemetrySignals, 2},  // LimiterTelemetry
    {13, 8, kReferenceTelemetrySignals, 2},  // ReferenceTelemetry
    {14, 8, kIntegratorTelemetrySignals, 2},  // IntegratorTelemetry
    {15, 5, kIdentificationWriteSignals, 2},  // IdentificationWrite
    {19, 0, nullptr, 0},  // BoardStatusRequest
    {20, 7, kBoardStatusSignals, 4},  // BoardStatus
    {25, 4, kIdentificationStartSignals, 1},  // IdentificationStart
    {26, 2, kIdentificationStatusSignals, 2},  // IdentificationStatus
    {27, 8, kIdentificationSampleSignals, 4},  // IdentificationSample
    {28, 5, kIdentificationCurrentSignals, 3},  // IdentificationCurrent
};

inline constexpr std::int8_t kMessageByCommand[kCommandCount] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, -1, -1, -1, 16, 17, -1, -1, -1, -1, 18, 19, 20, 21, -1, -1, -1};

inline constexpr ProtocolDefinition kProtocol{kMessages, 22, kMessageByCommand};
// The definition a command belongs to (message_of and encode_raw find it by the type).
[[nodiscard]] constexpr const ProtocolDefinition& definition_of(Command) {
  return kProtocol;
}

}  // namespace slimo::firmware::protocol
