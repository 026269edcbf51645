// Managing a SocketCAN interface through libsocketcan (the kernel's CAN netlink): bit rate,
// automatic bus-off restart, start and stop, the controller's state, error counters and
// statistics. A virtual interface (vcan) has no controller: it can be started and stopped,
// and the calls about bit timing, state and counters fail; the errors say so.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "firmware/enum_names.hpp"

namespace slimo::can {

// linux/can/netlink.h enum can_state, in its order.
enum class CanControllerState {
  ErrorActive,
  ErrorWarning,
  ErrorPassive,
  BusOff,
  Stopped,
  Sleeping
};

struct ErrorCounters {
  std::uint16_t tx = 0;
  std::uint16_t rx = 0;
};

struct DeviceStats {  // struct can_device_stats
  std::uint32_t bus_error = 0;
  std::uint32_t error_warning = 0;
  std::uint32_t error_passive = 0;
  std::uint32_t bus_off = 0;
  std::uint32_t arbitration_lost = 0;
  std::uint32_t restarts = 0;
};

struct InterfaceStatus {
  std::string name;
  bool up = false;        // IFF_UP
  bool virtual_ = false;  // no controller (vcan, vxcan)
  // Empty where the interface cannot tell (a virtual one); `unavailable` says why.
  std::optional<CanControllerState> state;
  std::optional<ErrorCounters> counters;
  std::optional<DeviceStats> stats;
  std::string unavailable;
  std::uint64_t rx_frames = 0;
  std::uint64_t tx_frames = 0;
};

struct UpOptions {
  std::optional<std::uint32_t> bitrate;     // bit/s
  std::optional<std::uint32_t> restart_ms;  // automatic restart after bus-off, 0 = off
};

// Each throws std::runtime_error naming the interface and the failed step: no such
// interface, not a CAN interface, a virtual one without the setting, no permission.
// interface_up on a running controller that is bus-off restarts it.
void interface_up(const std::string& name, const UpOptions& options = {});
void interface_down(const std::string& name);
[[nodiscard]] InterfaceStatus interface_status(const std::string& name);
// Bus-off: the controller stopped taking part in the bus (TEC > 255).
[[nodiscard]] bool is_bus_off(const InterfaceStatus& s);
// Restarts a controller that is bus-off (can_do_restart); with restart-ms set the kernel
// does this by itself.
void recover_from_bus_off(const std::string& name);

[[nodiscard]] std::string status_text(const InterfaceStatus& s);
[[nodiscard]] nlohmann::json status_json(const InterfaceStatus& s);

}  // namespace slimo::can

namespace slimo {

// The names `ip -details link show` prints.
template <>
struct EnumNames<can::CanControllerState> {
  static constexpr std::array entries{
      EnumName{can::CanControllerState::ErrorActive, "ERROR-ACTIVE"},
      EnumName{can::CanControllerState::ErrorWarning, "ERROR-WARNING"},
      EnumName{can::CanControllerState::ErrorPassive, "ERROR-PASSIVE"},
      EnumName{can::CanControllerState::BusOff, "BUS-OFF"},
      EnumName{can::CanControllerState::Stopped, "STOPPED"},
      EnumName{can::CanControllerState::Sleeping, "SLEEPING"},
  };
};

}  // namespace slimo
