// The clocks the ODrive v3 port counts with. The board: an 8 MHz crystal, the PLL at SYSCLK =
// 168 MHz, APB1 at 42 MHz and APB2 at 84 MHz, so the APB1 timers (TIM2 to TIM5) count at
// 84 MHz (RM0090 7.2: twice their bus when it is divided) and USART1 runs from 84 MHz; the
// SysTick's reference is HCLK / 8 = 21 MHz (RM0090 7.2), in QEMU's STM32F405 too. The
// netduinoplus2 variant (SLIMO_ODRIVE_NETDUINOPLUS2, the same code in QEMU): QEMU 7.2's
// STM32F405 has no RCC and counts its TIM2 to TIM5 at 1 GHz (its timer model's default
// frequency; measured: a PIL step then reads 20.8 times the ticks of 48 MHz), whatever the
// code asks; its USART ignores the baud rate. Through its prescaler the step timer counts at
// the timer clock on the board and at 50 MHz in QEMU (BoardStatus reports its rate in 16 bits
// of kHz).
#pragma once

#include <cstdint>

namespace slimo::hal::odrive_v3 {

#if defined(SLIMO_ODRIVE_NETDUINOPLUS2)
inline constexpr std::uint32_t kTimerClockHz = 1'000'000'000;
#else
inline constexpr std::uint32_t kTimerClockHz = 84'000'000;
#endif
inline constexpr std::uint32_t kApb2ClockHz = 84'000'000;
inline constexpr std::uint32_t kSysTickHz = 21'000'000;  // the T_E tick's counter
#if defined(SLIMO_ODRIVE_NETDUINOPLUS2)
inline constexpr std::uint32_t kStepCounterHz = 50'000'000;  // the step timer's (TIM5)
#else
inline constexpr std::uint32_t kStepCounterHz = kTimerClockHz;
#endif

}  // namespace slimo::hal::odrive_v3
