// A test image, not the product: the cost of the fast current interrupt (fast_current_loop.hpp)
// on QEMU's STM32F405. It runs the handler's body kCalls times, the reference swinging so that
// every call switches the bridge (the dearest path), timed by TIM5, and reports
// "FAST <ticks> <calls>\r" on USART1; under -icount the ticks count instructions
// (tests/target: at most 300 a call). The count includes the call and return of the handler
// and the loop around it; the core's exception entry and return (12 + 10 cycles of stacking
// on a Cortex-M4F, no instructions) are not in it.
#include <array>
#include <cstdint>

#include "hal/cortex_m/register_block.hpp"
#include "hal/odrive_v3/board_timers.hpp"
#include "hal/odrive_v3/fast_current_loop.hpp"
#include "hal/odrive_v3/usart.hpp"

namespace {

namespace board = slimo::hal::odrive_v3;
using slimo::hal::cortex_m::MemoryMapped;

constexpr std::uint32_t kCalls = 1000;

void send(board::Usart1& uart, char c) {
  while (!uart.write(static_cast<std::uint8_t>(c))) {
  }
}

void send_number(board::Usart1& uart, std::uint32_t v) {
  std::array<char, 10> digits{};
  std::size_t n = 0;
  do {
    digits[n++] = static_cast<char>('0' + v % 10U);
    v /= 10U;
  } while (v != 0U);
  while (n > 0) {
    send(uart, digits[--n]);
  }
}

using Loop = board::FastCurrentLoop<MemoryMapped, MemoryMapped>;

// The handler as the vector table would call it: a function of its own, not inlined.
[[gnu::noinline]] void adc_handler(Loop& loop) {
  loop.on_conversion();
}

}  // namespace

extern "C" [[noreturn]] void firmware_main() {
  board::StepTimer timer;
  timer.start();
  Loop loop(MemoryMapped{board::adc::kAdc1}, MemoryMapped{board::pwm::kTim1},
            {0.002F, 2048, 1.0F, 0.1F});
  const std::uint32_t start = timer.now_ticks();
  for (std::uint32_t k = 0; k < kCalls; ++k) {
    loop.set_reference((k & 1U) != 0U ? 1.0F : -1.0F);
    adc_handler(loop);
  }
  const std::uint32_t ticks = timer.now_ticks() - start;
  board::Usart1 uart;
  uart.start();
  for (const char c : std::array<char, 5>{'F', 'A', 'S', 'T', ' '}) {
    send(uart, c);
  }
  send_number(uart, ticks);
  send(uart, ' ');
  send_number(uart, kCalls);
  send(uart, '\r');
  for (;;) {
    asm volatile("wfi");
  }
}
