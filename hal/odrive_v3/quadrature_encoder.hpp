// An incremental encoder on a 16-bit general-purpose timer in encoder mode (RM0090 18.3.16):
// TIM3 for the motor's encoder (PB4/PB5, A/B), TIM4 for the load's (PB6/PB7) on the ODrive
// v3. The counter counts every edge of A and B (SMS = 011, four counts a line), up or down
// with the direction, and wraps through 0xFFFF; read_counts() extends it to the 32-bit
// wrapping counter the firmware expects (hal::IncrementalEncoder) by adding the signed 16-bit
// difference since the last read: exact while the shaft moves less than 32 767 counts between
// two reads (at T_E = 2.5 ms, 13 million counts a second). The index pulse (Z, an EXTI line)
// latches the extended count it came at.
//
// A template over the register access (hal/cortex_m/register_block.hpp): MemoryMapped at the
// timer's base on the board, the model of tests/hal/ on the host. The timer's clock (RCC
// APB1ENR) and the pins' alternate function are the board start-up's.
#pragma once

#include <cstdint>

#include "hal/cortex_m/register_block.hpp"

namespace slimo::hal::odrive_v3 {

namespace encoder_timer {
inline constexpr std::uintptr_t kTim3 = 0x40000400;
inline constexpr std::uintptr_t kTim4 = 0x40000800;
inline constexpr std::uint32_t kCr1 = 0x00;
inline constexpr std::uint32_t kSmcr = 0x08;
inline constexpr std::uint32_t kCcmr1 = 0x18;
inline constexpr std::uint32_t kCcer = 0x20;
inline constexpr std::uint32_t kCnt = 0x24;
inline constexpr std::uint32_t kArr = 0x2C;
inline constexpr std::uint32_t kCr1Enable = 1U << 0U;
inline constexpr std::uint32_t kSmcrEncoderMode3 = 3U;  // SMS: count on TI1 and TI2 edges
// CC1S = CC2S = 01 (IC1 on TI1, IC2 on TI2), input filters IC1F = IC2F = 0011 (8 samples at
// f_CK_INT: a glitch shorter than 0.1 us at 84 MHz is not an edge).
inline constexpr std::uint32_t kCcmr1Inputs = 1U | (3U << 4U) | (1U << 8U) | (3U << 12U);
inline constexpr std::uint32_t kCcerInvertA = 1U << 1U;  // CC1P: count the other way
}  // namespace encoder_timer

template <cortex_m::RegisterBlock R>
class QuadratureEncoder {
 public:
  explicit QuadratureEncoder(R regs) : r_(regs) {}

  // Encoder mode on both inputs, the full 16-bit range; `reversed` counts the other way
  // (the encoder's A and B swapped against the motor's positive direction).
  void start(bool reversed = false) {
    namespace t = encoder_timer;
    r_.write(t::kCr1, 0);
    r_.write(t::kSmcr, t::kSmcrEncoderMode3);
    r_.write(t::kCcmr1, t::kCcmr1Inputs);
    r_.write(t::kCcer, reversed ? t::kCcerInvertA : 0U);
    r_.write(t::kArr, 0xFFFFU);
    r_.write(t::kCnt, 0);
    last_ = 0;
    counts_ = 0;
    r_.write(t::kCr1, t::kCr1Enable);
  }

  // hal::IncrementalEncoder: the 32-bit count, extended from the timer's 16 bits.
  std::uint32_t read_counts() {
    const auto now = static_cast<std::uint16_t>(r_.read(encoder_timer::kCnt));
    const auto step = static_cast<std::int16_t>(static_cast<std::uint16_t>(now - last_));
    last_ = now;
    counts_ += static_cast<std::uint32_t>(static_cast<std::int32_t>(step));
    return counts_;
  }

  // The index pulse's handler: the count it came at (read_counts() keeps counting through it).
  void on_index() {
    index_counts_ = read_counts();
    index_seen_ = true;
  }
  [[nodiscard]] bool index_seen() const { return index_seen_; }
  [[nodiscard]] std::uint32_t index_counts() const { return index_counts_; }

 private:
  R r_;
  std::uint16_t last_ = 0;
  std::uint32_t counts_ = 0;
  std::uint32_t index_counts_ = 0;
  bool index_seen_ = false;
};

}  // namespace slimo::hal::odrive_v3
