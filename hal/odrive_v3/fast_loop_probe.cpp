// A test image, not the product: the cost of the fast current interrupt on QEMU's STM32F405,
// in both its variants (fast_current_loop.hpp, forcing the bridge; pwm_current_loop.hpp, the
// fixed-frequency PWM). It runs each handler's body kCalls times, the reference swinging so
// that every call switches the bridge (the dearest path), timed by TIM5, and reports
// "FAST <ticks> <calls> <pwm ticks>\r" on USART1; under -icount the ticks count instructions
// (tests/target: at most 300 a call). QEMU has no TIM1 (its registers read 0), so the PWM
// variant reads its counter's direction through a wrapper that alternates it, bottom and top,
// as the updates do — a few instructions of the probe's own in its figure. The count includes the
// call and return of the handler and the loop around it; the core's exception entry and return (12
// + 10 cycles of stacking on a Cortex-M4F, no instructions) are not in it.
#include <array>
#include <cstdint>

#include "hal/cortex_m/register_block.hpp"
#include "hal/odrive_v3/board_timers.hpp"
#include "hal/odrive_v3/fast_current_loop.hpp"
#include "hal/odrive_v3/pwm_current_loop.hpp"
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

// TIM1 as the PWM variant reads it: DIR alternating at each read of CR1, the rest QEMU's.
struct AlternatingDirection {
  MemoryMapped tim1;
  bool* down;
  [[nodiscard]] std::uint32_t read(std::uint32_t offset) const {
    if (offset == board::tim1::kCr1) {
      *down = !*down;
      return *down ? board::tim1::kCr1Down : 0U;
    }
    return tim1.read(offset);
  }
  void write(std::uint32_t offset, std::uint32_t v) const { tim1.write(offset, v); }
};
using PwmLoop = board::PwmCurrentLoop<MemoryMapped, AlternatingDirection>;

// The handlers as the vector table would call them: functions of their own, not inlined.
[[gnu::noinline]] void adc_handler(Loop& loop) {
  loop.on_conversion();
}
[[gnu::noinline]] void adc_handler(PwmLoop& loop) {
  loop.on_conversion();
}

// kCalls calls of `loop`'s handler, the reference swinging from `first`, in TIM5's ticks.
template <class L>
std::uint32_t time_calls(board::StepTimer& timer, L& loop, float first) {
  const std::uint32_t start = timer.now_ticks();
  for (std::uint32_t k = 0; k < kCalls; ++k) {
    loop.set_reference((k & 1U) != 0U ? -first : first);
    adc_handler(loop);
  }
  return timer.now_ticks() - start;
}

}  // namespace

extern "C" [[noreturn]] void firmware_main() {
  board::StepTimer timer;
  timer.start();
  // QEMU does not convert the injected group: JDR1 and JDR2 read 0. With a zero offset that is
  // no current, s = w_1, so the swinging reference switches the bridge at every call.
  const slimo::firmware::CurrentSensing sensing{0.002F, 0, 1.0F, 0.1F};
  Loop loop(MemoryMapped{board::adc::kAdc1}, MemoryMapped{board::pwm::kTim1}, sensing);
  const std::uint32_t ticks = time_calls(timer, loop, -1.0F);
  bool down = false;  // the first read: the top, where a loop at u_min decides
  PwmLoop pwm(MemoryMapped{board::adc::kAdc1},
              AlternatingDirection{MemoryMapped{board::pwm::kTim1}, &down}, sensing,
              board::PwmCompare::of(4200, 0.96F));
  const std::uint32_t pwm_ticks = time_calls(timer, pwm, 1.0F);
  board::Usart1 uart;
  uart.start();
  for (const char c : std::array<char, 5>{'F', 'A', 'S', 'T', ' '}) {
    send(uart, c);
  }
  send_number(uart, ticks);
  send(uart, ' ');
  send_number(uart, kCalls);
  send(uart, ' ');
  send_number(uart, pwm_ticks);
  send(uart, '\r');
  for (;;) {
    asm volatile("wfi");
  }
}
