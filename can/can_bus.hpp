// One interface for every CAN transport (inproc, udp, socketcan): a node sends frames to the
// bus and receives the frames the other nodes sent, each stamped with its time in
// microseconds (the SIL's virtual time, or the transport's clock on a bench).
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <vector>

#include "firmware/protocol/can_frame.hpp"

namespace slimo::can {

struct BusFrame {
  std::int64_t time_us = 0;
  firmware::protocol::CanFrame frame;
  bool operator==(const BusFrame&) const = default;
};

class CanBus {
 public:
  CanBus() = default;
  CanBus(const CanBus&) = delete;
  CanBus& operator=(const CanBus&) = delete;
  virtual ~CanBus() = default;

  virtual void send(const BusFrame& f) = 0;
  // The next frame from another node; false when none came within the timeout.
  virtual bool receive(BusFrame& out, std::chrono::milliseconds timeout) = 0;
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
