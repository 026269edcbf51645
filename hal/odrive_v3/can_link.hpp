// The drive image's link to the host: real CAN frames on the board's bxCAN (bxcan.hpp) at
// 1 Mbit/s, as the super-loop polls a link (hal/cortex_m/slcan_link.hpp's FrameLink). Where the
// QEMU images tunnel frames over SLCAN, this one takes them from FIFO 0 and sends them through
// the transmit mailboxes; the controller's filter passes only the node's identifiers. A start
// the controller did not acknowledge (no transceiver, a bus held dominant) leaves the link
// mute, reported by started(): the drive then never hears an enable.
#pragma once

#include <cstdint>

#include "firmware/protocol/can_frame.hpp"
#include "hal/cortex_m/register_block.hpp"
#include "hal/odrive_v3/bxcan.hpp"

namespace slimo::hal::odrive_v3 {

template <cortex_m::RegisterBlock R>
class CanLink {
 public:
  static constexpr std::uint8_t kNodeId = 1;  // the board's (hal/cortex_m/board.hpp)

  CanLink() : CanLink(R{bxcan::kCan1}) {}
  explicit CanLink(R regs) : can_(regs) {}

  void start() { started_ = can_.start(kNodeId) == CanStart::Started; }
  [[nodiscard]] bool started() const { return started_; }

  // Takes the oldest received frame, if any, to on_frame.
  template <class OnFrame>
  bool receive(OnFrame&& on_frame) {
    firmware::protocol::CanFrame f;
    if (!started_ || !can_.receive(f)) {
      return false;
    }
    on_frame(f);
    return true;
  }

  [[nodiscard]] bool has_room_for_frame() const { return !can_.full(); }
  void send(const firmware::protocol::CanFrame& f) { (void)can_.send(f); }  // a refusal is counted
  bool drain() { return started_ && can_.poll_transmit(); }

  // Nothing received waits, and no queued frame has a free mailbox to go to.
  [[nodiscard]] bool idle() const {
    return !started_ || (!can_.received() && !(can_.pending() && can_.mailbox_free()));
  }
  void arm_wakeup() {
    if (started_) {
      can_.arm_wakeup();
    }
  }
  // The CAN interrupts' handlers: the line is disarmed, the loop polls what it signalled.
  void on_interrupt() { can_.disarm(); }

  [[nodiscard]] CanLinkStatus status() { return can_.status(); }

 private:
  BxCan<R> can_;
  bool started_ = false;
};

}  // namespace slimo::hal::odrive_v3
