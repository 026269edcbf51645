// The board's CAN link to the host: CAN frames tunnelled over a UART in the SLCAN framing
// (firmware/protocol/slcan.hpp), where a real board has a CAN controller. Polled and never
// blocking: received bytes are decoded a line at a time, the SLCAN commands (open, close, bit
// rate, version) answered here and the frames handed to the main loop; frames to send wait
// as SLCAN lines in the transmit queue until the UART takes them.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "firmware/protocol/slcan.hpp"
#include "hal/cortex_m/transmit_queue.hpp"

namespace slimo::hal::cortex_m {

// A polled UART: start(), read(byte) and write(byte) that never wait (false when nothing was
// received, or the transmitter is busy), whether a byte waits or the transmitter has room,
// and arm_wakeup(sending): called with interrupts masked just before the main loop sleeps,
// it makes the next byte in (or, while `sending`, the transmitter's room) end the sleep.
template <class U>
concept PolledUart = requires(U& u, std::uint8_t& byte, bool sending) {
  {u.start()};
  {U::arm_wakeup(sending)};
  { u.read(byte) } -> std::same_as<bool>;
  { u.write(std::uint8_t{}) } -> std::same_as<bool>;
  { U::readable() } -> std::same_as<bool>;
  { U::writable() } -> std::same_as<bool>;
};

// A board's link to the host's CAN bus, as the super-loop (board.hpp) polls it: start(),
// receive(on_frame) (a frame, or a piece of one, taken; true when anything was), whether a
// whole frame can be queued, send(f), drain() (queued data moved on; true when any was),
// idle() (nothing to receive nor to move now) and arm_wakeup(), called with interrupts masked
// just before the loop sleeps so that the link's next event ends the sleep. SlcanLink below
// over a UART; a CAN controller's (hal/odrive_v3/can_link.hpp) on a drive board.
template <class L>
concept FrameLink = requires(L& l, const firmware::protocol::CanFrame& f,
                             void (*on_frame)(const firmware::protocol::CanFrame&)) {
  {l.start()};
  { l.receive(on_frame) } -> std::same_as<bool>;
  { l.has_room_for_frame() } -> std::same_as<bool>;
  {l.send(f)};
  { l.drain() } -> std::same_as<bool>;
  { l.idle() } -> std::same_as<bool>;
  {l.arm_wakeup()};
};

template <PolledUart Uart>
class SlcanLink {
 public:
  void start() { uart_.start(); }

  // Takes one received byte, if one is waiting; a frame it completes goes to on_frame. True
  // when a byte was taken.
  template <class OnFrame>
  bool receive(OnFrame&& on_frame) {
    std::uint8_t byte = 0;
    if (!uart_.read(byte)) {
      return false;
    }
    const std::optional<firmware::protocol::SlcanLine> line =
        decoder_.feed(static_cast<char>(byte));
    if (line && line->kind == firmware::protocol::SlcanKind::Frame) {
      on_frame(line->frame);  // not acknowledged (z\r): the answers are the acknowledgement
    } else if (line) {
      reply(*line);
    }
    return true;
  }

  [[nodiscard]] bool has_room_for_frame() const {
    return tx_.room() >= firmware::protocol::kSlcanMaxFrameLine;
  }

  void send(const firmware::protocol::CanFrame& f) {
    std::array<char, firmware::protocol::kSlcanMaxFrameLine> line{};
    const std::size_t n = firmware::protocol::encode_slcan(f, line);
    tx_.push(std::span<const char>(line.data(), n));
  }

  // Moves waiting bytes to the UART; true when any moved.
  bool drain() { return tx_.drain(uart_); }

  // Nothing to move in either direction: the main loop may sleep.
  [[nodiscard]] bool idle() const {
    return !Uart::readable() && !(tx_.pending() && Uart::writable());
  }
  // Just before the sleep (interrupts masked): what is to end it.
  void arm_wakeup() const { Uart::arm_wakeup(tx_.pending()); }

 private:
  void reply(const firmware::protocol::SlcanLine& line) {
    std::array<char, firmware::protocol::kSlcanMaxLine> reply{};
    const std::size_t n = firmware::protocol::encode_slcan_reply(line, true, identity_, reply);
    tx_.push(std::span<const char>(reply.data(), n));
  }

  Uart uart_;
  firmware::protocol::SlcanDecoder decoder_;
  firmware::protocol::SlcanIdentity identity_{};
  TransmitQueue tx_;
};

}  // namespace slimo::hal::cortex_m
