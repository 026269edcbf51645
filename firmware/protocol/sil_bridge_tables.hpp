// Generated from firmware/protocol/sil_bridge.toml by slimo-protocol-gen: do not edit.
// A test regenerates this file and compares it with the committed one.
// clang-format off
#pragma once

#include <cstdint>

#include "firmware/protocol/protocol_definition.hpp"

namespace slimo::firmware::protocol::sil_bridge {

enum class SilBridgeCommand : std::uint8_t {
  SilSample = 16,
  SilDac = 17,
  SilSpeed = 18,
  BoardClock = 21,
  SilOpen = 22,
  SilRun = 23,
  SilClose = 24,
  SilCurrent = 29,
};

inline constexpr SignalDefinition kSilSampleSignals[] = {
    {0, 16, false, 1.0F, 0.0F, 1.0F, 0, 65535},
    {16, 20, false, 1.0F, 0.0F, 1.0F, 0, 1048575},
    {36, 20, false, 1.0F, 0.0F, 1.0F, 0, 1048575},
    {56, 8, false, 1.0F, 0.0F, 1.0F, 1, 255},
};
namespace signal::SilSample {
inline constexpr std::uint8_t sequence = 0;
inline constexpr std::uint8_t motor_counts = 1;
inline constexpr std::uint8_t load_counts = 2;
inline constexpr std::uint8_t run_tag = 3;
}  // namespace signal::SilSample

inline constexpr SignalDefinition kSilDacSignals[] = {
    {0, 16, false, 1.0F, 0.0F, 1.0F, 0, 65535},
    {16, 16, true, 1.0F, 0.0F, 1.0F, -32768, 32767},
    {32, 1, false, 1.0F, 0.0F, 1.0F, 0, 1},
    {40, 24, false, 1.0F, 0.0F, 1.0F, 0, 16777215},
};
namespace signal::SilDac {
inline constexpr std::uint8_t sequence = 0;
inline constexpr std::uint8_t dac_code = 1;
inline constexpr std::uint8_t bridge_enable = 2;
inline constexpr std::uint8_t step_ticks = 3;
}  // namespace signal::SilDac

inline constexpr SignalDefinition kSilSpeedSignals[] = {
    {0, 32, true, 1e-07F, 0.0F, 10000000.0F, -2140000000, 2140000000},
    {32, 32, true, 1e-07F, 0.0F, 10000000.0F, -2140000000, 2140000000},
};
namespace signal::SilSpeed {
inline constexpr std::uint8_t motor_speed = 0;
inline constexpr std::uint8_t load_speed = 1;
}  // namespace signal::SilSpeed

enum class BoardClockSource : std::int64_t {
  SilSamples = 0,
  Timer = 1,
};
inline constexpr SignalDefinition kBoardClockSignals[] = {
    {0, 8, false, 1.0F, 0.0F, 1.0F, 0, 1},
};
namespace signal::BoardClock {
inline constexpr std::uint8_t source = 0;
}  // namespace signal::BoardClock

inline constexpr SignalDefinition kSilOpenSignals[] = {
    {0, 32, false, 1.0F, 0.0F, 1.0F, 1, 4294967295},
    {32, 8, false, 1.0F, 0.0F, 1.0F, 0, 255},
};
namespace signal::SilOpen {
inline constexpr std::uint8_t run_id = 0;
inline constexpr std::uint8_t attempt = 1;
}  // namespace signal::SilOpen

enum class SilRunState : std::int64_t {
  Opened = 0,
  Busy = 1,
  Ended = 2,
  Closed = 3,
};
inline constexpr SignalDefinition kSilRunSignals[] = {
    {0, 32, false, 1.0F, 0.0F, 1.0F, 0, 4294967295},
    {32, 8, false, 1.0F, 0.0F, 1.0F, 0, 255},
    {40, 8, false, 1.0F, 0.0F, 1.0F, 0, 3},
    {48, 16, false, 1.0F, 0.0F, 1.0F, 0, 65535},
};
namespace signal::SilRun {
inline constexpr std::uint8_t run_id = 0;
inline constexpr std::uint8_t attempt = 1;
inline constexpr std::uint8_t state = 2;
inline constexpr std::uint8_t foreign = 3;
}  // namespace signal::SilRun

inline constexpr SignalDefinition kSilCloseSignals[] = {
    {0, 32, false, 1.0F, 0.0F, 1.0F, 1, 4294967295},
};
namespace signal::SilClose {
inline constexpr std::uint8_t run_id = 0;
}  // namespace signal::SilClose

inline constexpr SignalDefinition kSilCurrentSignals[] = {
    {0, 32, true, 1e-07F, 0.0F, 10000000.0F, -2140000000, 2140000000},
    {32, 16, false, 1.0F, 0.0F, 1.0F, 1, 65535},
};
namespace signal::SilCurrent {
inline constexpr std::uint8_t mean_current = 0;
inline constexpr std::uint8_t samples = 1;
}  // namespace signal::SilCurrent

inline constexpr MessageDefinition kMessages[] = {
    {16, 8, kSilSampleSignals, 4},  // SilSample
    {17, 8, kSilDacSignals, 4},  // SilDac
    {18, 8, kSilSpeedSignals, 2},  // SilSpeed
    {21, 1, kBoardClockSignals, 1},  // BoardClock
    {22, 5, kSilOpenSignals, 2},  // SilOpen
    {23, 8, kSilRunSignals, 4},  // SilRun
    {24, 4, kSilCloseSignals, 1},  // SilClose
    {29, 6, kSilCurrentSignals, 2},  // SilCurrent
};

inline constexpr std::int8_t kMessageByCommand[kCommandCount] = {-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, 0, 1, 2, -1, -1, 3, 4, 5, 6, -1, -1, -1, -1, 7, -1, -1};

inline constexpr ProtocolDefinition kProtocol{kMessages, 8, kMessageByCommand};
// The definition a command belongs to (message_of and encode_raw find it by the type).
[[nodiscard]] constexpr const ProtocolDefinition& definition_of(SilBridgeCommand) {
  return kProtocol;
}

}  // namespace slimo::firmware::protocol::sil_bridge
