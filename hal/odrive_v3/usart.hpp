// USART1 of the STM32F405 for the SLCAN link. Received bytes are taken by the interrupt into a
// ring (reading DR is what clears RXNE, and the link must not lose bytes while the step runs),
// which the main loop empties; bytes out are written by the main loop while the transmitter has
// room, and TXEIE is armed only to end a sleep while bytes wait for it (the handler disarms
// it). Under QEMU the transmitter is never busy.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/odrive_v3/clocks.hpp"
#include "hal/odrive_v3/stm32f405_registers.hpp"

namespace slimo::hal::odrive_v3 {

// Bytes from the interrupt to the main loop: one writer (the handler), one reader (the loop),
// each index written by its side alone.
class ReceiveRing {
 public:
  static constexpr std::size_t kSize = 256;  // a power of two; several SLCAN lines
  // The handler's side; false (the byte lost) when full.
  bool push(std::uint8_t byte) {
    const std::uint32_t head = head_;
    if (head - tail_ == kSize) {
      return false;
    }
    bytes_[head % kSize] = byte;
    head_ = head + 1U;
    return true;
  }
  bool pop(std::uint8_t& byte) {
    const std::uint32_t tail = tail_;
    if (tail == head_) {
      return false;
    }
    byte = bytes_[tail % kSize];
    tail_ = tail + 1U;
    return true;
  }
  [[nodiscard]] bool empty() const { return head_ == tail_; }

 private:
  std::array<std::uint8_t, kSize> bytes_{};
  volatile std::uint32_t head_ = 0;  // bytes ever pushed
  volatile std::uint32_t tail_ = 0;  // bytes ever popped
};

class Usart1 {
 public:
  static constexpr std::uint32_t kBaud = 115200;

  void start() {
    reg(rcc::kApb2Enr) |= rcc::kApb2Usart1;
    // 16 times oversampling: BRR is the clock over the baud rate (RM0090 30.3.4).
    reg(usart::kUsart1 + usart::kBrr) = (kApb2ClockHz + kBaud / 2U) / kBaud;
    reg(usart::kUsart1 + usart::kCr1) =
        usart::kCr1Enable | usart::kCr1TxEnable | usart::kCr1RxEnable | usart::kCr1RxInterrupt;
    enable_irq(usart::kUsart1Irq);
  }
  [[nodiscard]] static bool readable() { return !received().empty(); }
  [[nodiscard]] static bool writable() {
    return (reg(usart::kUsart1 + usart::kSr) & usart::kSrTxEmpty) != 0U;
  }
  // Received bytes always interrupt; the transmitter's room only while bytes wait for it.
  static void arm_wakeup(bool sending) {
    if (sending) {
      reg(usart::kUsart1 + usart::kCr1) |= usart::kCr1TxInterrupt;
    }
  }
  // The interrupt: every received byte into the ring; the transmitter's wake-up disarmed.
  static void on_interrupt() {
    while (true) {
      const std::uint32_t sr = reg(usart::kUsart1 + usart::kSr);
      if ((sr & (usart::kSrRxNotEmpty | usart::kSrOverrun)) == 0U) {
        break;
      }
      const auto byte = static_cast<std::uint8_t>(reg(usart::kUsart1 + usart::kDr));
      lost_ = lost_ + ((sr & usart::kSrOverrun) != 0U || !received().push(byte) ? 1U : 0U);
    }
    reg(usart::kUsart1 + usart::kCr1) &= ~usart::kCr1TxInterrupt;
  }
  // A received byte, if one is waiting.
  bool read(std::uint8_t& byte) { return received().pop(byte); }
  // Sends a byte if the transmitter has room; false when it is still busy.
  bool write(std::uint8_t byte) {
    if (!writable()) {
      return false;
    }
    reg(usart::kUsart1 + usart::kDr) = byte;
    return true;
  }
  // Bytes lost (an overrun, or the ring full): the SLCAN decoder rejects the broken line.
  [[nodiscard]] static std::uint32_t lost() { return lost_; }

 private:
  static ReceiveRing& received() {
    static ReceiveRing ring;
    return ring;
  }
  static inline volatile std::uint32_t lost_ = 0;
};

}  // namespace slimo::hal::odrive_v3
