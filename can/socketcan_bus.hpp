// The CAN bus of the Linux kernel: a raw CAN_RAW socket bound to one interface (can0 on a
// bench, vcan0 for tests). Receive is non-blocking behind poll() with a timeout; every frame
// carries the kernel's receive timestamp (SO_TIMESTAMPNS, CLOCK_REALTIME) as time_us; the
// controller's error frames (bus-off, passive, ...) are delivered as CanFrame.error with the
// CAN_ERR_* class bits in id. As on a real controller, a socket does not receive the frames
// it sent itself; other sockets on the same interface do.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "can/can_bus.hpp"

namespace slimo::can {

// A frame passes when (frame id & mask) == (id & mask) and its format matches `extended`.
struct IdFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
  bool extended = false;
};

// The error frame reports that the controller went bus-off (CAN_ERR_BUSOFF).
[[nodiscard]] bool reports_bus_off(const firmware::protocol::CanFrame& f);

class SocketCanBus final : public CanBus {
 public:
  // Throws std::system_error naming the interface (and, when the socket family is missing,
  // that this kernel lacks AF_CAN). No filters: every data and error frame.
  explicit SocketCanBus(const std::string& interface, const std::vector<IdFilter>& filters = {});

  void send(const BusFrame& f) override;
  bool receive(BusFrame& out, std::chrono::milliseconds timeout) override;

  // Replaces the id filters (CAN_RAW_FILTER); an empty list passes every frame again.
  void set_filters(const std::vector<IdFilter>& filters);
  // Whether the controller's error frames are delivered (CAN_RAW_ERR_FILTER); on by default.
  void set_error_frames(bool on);
  [[nodiscard]] const std::string& interface() const { return interface_; }

 private:
  struct Socket {  // closed also when the constructor throws
    ~Socket();
    int fd = -1;
  };
  [[nodiscard]] bool wait(short events, std::chrono::milliseconds timeout) const;
  std::string interface_;
  Socket socket_;
};

}  // namespace slimo::can
