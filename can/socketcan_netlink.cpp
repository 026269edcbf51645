#include "can/socketcan_netlink.hpp"

#include <libsocketcan.h>
#include <linux/if_arp.h>  // ARPHRD_CAN, and IFF_UP from linux/if.h

#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

namespace slimo::can {

namespace {

namespace fs = std::filesystem;

// What sysfs says about the interface: libsocketcan's -1 does not tell a missing interface
// from a missing capability, so these are checked first.
struct Link {
  bool up = false;
  bool virtual_ = false;
};

unsigned long sysfs_number(const fs::path& file, int base) {
  std::ifstream in(file);
  std::string text;
  in >> text;
  return text.empty() ? 0 : std::stoul(text, nullptr, base);
}

Link can_link(const std::string& name) {
  const fs::path dir = fs::path("/sys/class/net") / name;
  std::error_code ec;
  if (name.empty() || !fs::exists(dir, ec)) {
    throw std::runtime_error(fmt::format(
        "{}: no such network interface (a virtual one: ip link add dev {} type vcan; without "
        "it the kernel may lack CAN support, or /sys is not mounted)",
        name, name));
  }
  if (sysfs_number(dir / "type", 10) != ARPHRD_CAN) {
    throw std::runtime_error(fmt::format("{}: not a CAN interface", name));
  }
  // Virtual devices live under /sys/devices/virtual; a controller under its bus (USB, SPI...).
  const std::string device = fs::canonical(dir, ec).string();
  return {(sysfs_number(dir / "flags", 16) & IFF_UP) != 0,
          device.find("/devices/virtual/") != std::string::npos};
}

// Why a libsocketcan call failed, as far as errno and the interface tell.
std::string failure(const std::string& name, const char* call, int error, bool virtual_) {
  std::string text = fmt::format("{}: {} failed", name, call);
  if (error != 0) {
    text += fmt::format(" ({})", std::strerror(error));
  }
  if (error == EPERM || error == EACCES) {
    text += "; changing an interface needs CAP_NET_ADMIN (root)";
  }
  if (virtual_) {
    text += fmt::format(
        "; {} is a virtual CAN interface (vcan): it has no controller, hence no bit timing, "
        "restart-ms, state or error counters",
        name);
  }
  return text;
}

template <typename Call>
void checked(const std::string& name, const char* what, bool virtual_, Call&& call) {
  errno = 0;
  if (call() != 0) {
    throw std::runtime_error(failure(name, what, errno, virtual_));
  }
}

}  // namespace

void interface_up(const std::string& name, const UpOptions& options) {
  const Link link = can_link(name);
  const char* n = name.c_str();
  int state = 0;
  if (link.up && !options.bitrate && !options.restart_ms && can_get_state(n, &state) == 0 &&
      state == CAN_STATE_BUS_OFF) {
    recover_from_bus_off(name);  // `up` on a running controller that went bus-off
    return;
  }
  // The bit timing and restart-ms can only change while the controller is stopped.
  if ((options.bitrate || options.restart_ms) && link.up) {
    checked(name, "can_do_stop", link.virtual_, [&] { return can_do_stop(n); });
  }
  if (options.bitrate) {
    checked(name, "can_set_bitrate", link.virtual_,
            [&] { return can_set_bitrate(n, *options.bitrate); });
  }
  if (options.restart_ms) {
    checked(name, "can_set_restart_ms", link.virtual_,
            [&] { return can_set_restart_ms(n, *options.restart_ms); });
  }
  checked(name, "can_do_start", link.virtual_, [&] { return can_do_start(n); });
}

void interface_down(const std::string& name) {
  const Link link = can_link(name);
  checked(name, "can_do_stop", link.virtual_, [&] { return can_do_stop(name.c_str()); });
}

InterfaceStatus interface_status(const std::string& name) {
  const Link link = can_link(name);
  const char* n = name.c_str();
  InterfaceStatus s;
  s.name = name;
  s.up = link.up;
  s.virtual_ = link.virtual_;
  rtnl_link_stats64 link_stats{};
  if (can_get_link_stats(n, &link_stats) == 0) {
    s.rx_frames = link_stats.rx_packets;
    s.tx_frames = link_stats.tx_packets;
  }
  int state = 0;
  errno = 0;
  if (can_get_state(n, &state) != 0 || state < 0 || state >= CAN_STATE_MAX) {
    s.unavailable = failure(name, "can_get_state", errno, link.virtual_);
    return s;  // no controller netlink data: the counters are not there either
  }
  s.state = static_cast<CanControllerState>(state);
  can_berr_counter berr{};
  if (can_get_berr_counter(n, &berr) == 0) {  // not every driver counts
    s.counters = ErrorCounters{berr.txerr, berr.rxerr};
  }
  can_device_stats stats{};
  if (can_get_device_stats(n, &stats) == 0) {
    s.stats = DeviceStats{stats.bus_error, stats.error_warning,    stats.error_passive,
                          stats.bus_off,   stats.arbitration_lost, stats.restarts};
  }
  return s;
}

bool is_bus_off(const InterfaceStatus& s) {
  return s.state == CanControllerState::BusOff;
}

void recover_from_bus_off(const std::string& name) {
  const Link link = can_link(name);
  checked(name, "can_do_restart", link.virtual_, [&] { return can_do_restart(name.c_str()); });
}

std::string status_text(const InterfaceStatus& s) {
  std::string text = fmt::format("{}: {}{}, rx {} tx {} frames\n", s.name, s.up ? "up" : "down",
                                 s.virtual_ ? " (virtual)" : "", s.rx_frames, s.tx_frames);
  if (!s.state) {
    return text + fmt::format("  state: unavailable: {}\n", s.unavailable);
  }
  text +=
      fmt::format("  state: {}{}\n", name_of(*s.state),
                  is_bus_off(s) ? " (bus-off: slimo can up restarts it, or set --restart-ms)" : "");
  if (s.counters) {
    text += fmt::format("  error counters: tx {} rx {}\n", s.counters->tx, s.counters->rx);
  }
  if (s.stats) {
    const DeviceStats& d = *s.stats;
    text += fmt::format(
        "  bus-error {} error-warning {} error-passive {} bus-off {} arbitration-lost {} "
        "restarts {}\n",
        d.bus_error, d.error_warning, d.error_passive, d.bus_off, d.arbitration_lost, d.restarts);
  }
  return text;
}

nlohmann::json status_json(const InterfaceStatus& s) {
  nlohmann::json j{{"interface", s.name},      {"up", s.up},
                   {"virtual", s.virtual_},    {"bus_off", is_bus_off(s)},
                   {"rx_frames", s.rx_frames}, {"tx_frames", s.tx_frames},
                   {"state", nullptr},         {"berr_counter", nullptr},
                   {"device_stats", nullptr}};
  if (s.state) {
    j["state"] = name_of(*s.state);
  } else {
    j["unavailable"] = s.unavailable;
  }
  if (s.counters) {
    j["berr_counter"] = {{"tx", s.counters->tx}, {"rx", s.counters->rx}};
  }
  if (s.stats) {
    const DeviceStats& d = *s.stats;
    j["device_stats"] = {{"bus_error", d.bus_error},
                         {"error_warning", d.error_warning},
                         {"error_passive", d.error_passive},
                         {"bus_off", d.bus_off},
                         {"arbitration_lost", d.arbitration_lost},
                         {"restarts", d.restarts}};
  }
  return j;
}

}  // namespace slimo::can
