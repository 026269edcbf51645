// The bytes waiting for the board's UART: a fixed ring the main loop fills with SLCAN lines
// and drains as the transmitter frees up. Lines are pushed whole or not at all.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace slimo::hal::cortex_m {

class TransmitQueue {
 public:
  static constexpr std::size_t kSize = 1024;  // a step's answers: 6 telemetry lines and more

  [[nodiscard]] std::size_t room() const { return kSize - count_; }
  [[nodiscard]] bool pending() const { return count_ > 0; }
  bool push(std::span<const char> line) {
    if (line.size() > room()) {
      ++dropped_;
      return false;
    }
    for (const char c : line) {
      bytes_[(head_ + count_) % kSize] = static_cast<std::uint8_t>(c);
      ++count_;
    }
    return true;
  }
  // Moves bytes to the UART (write(byte): false while busy) while it takes them; true when
  // any moved.
  template <class Uart>
  bool drain(Uart& uart) {
    bool moved = false;
    while (count_ > 0 && uart.write(bytes_[head_])) {
      head_ = (head_ + 1) % kSize;
      --count_;
      moved = true;
    }
    return moved;
  }
  [[nodiscard]] std::uint32_t dropped() const { return dropped_; }

 private:
  std::array<std::uint8_t, kSize> bytes_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  std::uint32_t dropped_ = 0;
};

}  // namespace slimo::hal::cortex_m
