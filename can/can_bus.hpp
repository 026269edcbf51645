// One interface for every CAN transport (inproc, udp, socketcan): a node sends frames to the
// bus and receives the frames the other nodes sent, each stamped with its time in
// microseconds (the SIL's virtual time, or the transport's clock on a bench).
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "firmware/protocol/can_frame.hpp"

namespace slimo::can {

struct BusFrame {
  std::int64_t time_us = 0;
  firmware::protocol::CanFrame frame;
  bool operator==(const BusFrame&) const = default;
};

// What a transport dropped before it was a frame (a UDP datagram that is no python-can
// frame), for one reason: the statistics show every reason a transport has.
struct TransportRefusal {
  std::string_view reason;
  std::uint64_t count = 0;
};

// "N datagrams refused" and, when N > 0, the reasons that refused some: "(2 is_fd, 1
// dlc_above_8)".
[[nodiscard]] std::string refusals_text(const std::vector<TransportRefusal>& refusals);

class CanBus {
 public:
  CanBus() = default;
  CanBus(const CanBus&) = delete;
  CanBus& operator=(const CanBus&) = delete;
  virtual ~CanBus() = default;

  virtual void send(const BusFrame& f) = 0;
  // The next frame from another node; false when none came within the timeout.
  virtual bool receive(BusFrame& out, std::chrono::milliseconds timeout) = 0;
  // What it refused below the frames, by reason; empty for a transport that refuses nothing
  // there (inproc, SocketCAN: the kernel hands over frames only).
  [[nodiscard]] virtual std::vector<TransportRefusal> refusals() const { return {}; }
};

// The deterministic in-process bus: every endpoint receives, in order, what the others
// sent; nothing is lost, nothing waits. A tap sees every frame once (logging).
class InprocBus {
 public:
  using Tap = std::function<void(const BusFrame&)>;

  explicit InprocBus(int endpoints);
  ~InprocBus();
  [[nodiscard]] CanBus& endpoint(int k);
  void set_tap(Tap tap) { tap_ = std::move(tap); }

 private:
  class Endpoint;
  void deliver(const Endpoint& from, const BusFrame& f);
  std::vector<std::unique_ptr<Endpoint>> endpoints_;
  Tap tap_;
};

}  // namespace slimo::can
