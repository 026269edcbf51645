// The STM32F405's DAC (RM0090 chapter 14), for the ODrive's second configuration
// (external_loop_hal.hpp): the current reference w_1 as a voltage for an external analog
// hysteresis current loop, the thesis' own architecture (1.6.2). Channel 1 on PA4, channel 2 on
// PA5; 12-bit right-aligned data (DHR12Rx), no trigger (TENx = 0: the output follows a write
// one APB1 cycle later), the output buffer on (BOFFx = 0: it drives a load of 5 kOhm and more,
// datasheet 5.3.20). The code is unsigned, 0 .. 4095 for 0 .. V_REF+; the signed reference
// rides on mid-scale (2048 for zero current), as the external amplifier expects.
//
// A template over the register access (hal/cortex_m/register_block.hpp).
#pragma once

#include <algorithm>
#include <cstdint>

#include "hal/cortex_m/register_block.hpp"

namespace slimo::hal::odrive_v3 {

namespace dac {
inline constexpr std::uintptr_t kDac = 0x40007400;
inline constexpr std::uint32_t kCr = 0x00;
inline constexpr std::uint32_t kDhr12r1 = 0x08;
inline constexpr std::uint32_t kDhr12r2 = 0x14;
inline constexpr std::uint32_t kCrEnable = 1U << 0U;       // ENx
inline constexpr std::uint32_t kCrBufferOff = 1U << 1U;    // BOFFx
inline constexpr std::uint32_t kCrTrigger = 1U << 2U;      // TENx
inline constexpr std::uint32_t kChannelShift[] = {0, 16};  // channel 1's bits, channel 2's
inline constexpr std::uint32_t kDhr[] = {kDhr12r1, kDhr12r2};
inline constexpr std::int32_t kMidScale = 2048;
inline constexpr std::int32_t kMaxCode = 4095;
}  // namespace dac

enum class DacChannel : std::uint8_t { Pa4 = 0, Pa5 = 1 };

template <cortex_m::RegisterBlock R>
class Dac {
 public:
  Dac(R regs, DacChannel channel) : r_(regs), ch_(static_cast<std::uint32_t>(channel)) {}

  // The channel at mid-scale first, then enabled with its buffer and no trigger: the output
  // never shows a level but zero current while it starts.
  void start() {
    write_offset_code(0);
    const std::uint32_t shift = dac::kChannelShift[ch_];
    const std::uint32_t field = (dac::kCrEnable | dac::kCrBufferOff | dac::kCrTrigger) << shift;
    r_.write(dac::kCr, (r_.read(dac::kCr) & ~field) | (dac::kCrEnable << shift));
  }

  // A signed code about mid-scale, -2048 .. 2047 (clamped): 2048 + code into DHR12Rx.
  void write_offset_code(std::int32_t code) {
    // Clamped before the offset is added: any int32 code, never an overflow.
    const std::int32_t raw =
        std::clamp<std::int32_t>(code, -dac::kMidScale, dac::kMaxCode - dac::kMidScale) +
        dac::kMidScale;
    r_.write(dac::kDhr[ch_], static_cast<std::uint32_t>(raw));
  }

 private:
  R r_;
  std::uint32_t ch_;
};

}  // namespace slimo::hal::odrive_v3
