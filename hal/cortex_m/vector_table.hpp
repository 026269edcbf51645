// A board's vector table (Armv7-M, DDI 0403 B1.5.3), built at compile time: the 15 system
// exceptions (reset and the fault handlers of startup.cpp, SysTick the board's choice), then
// the board's N interrupts, each unexpected — a fault — unless the board names its handler.
// The word before them, the initial stack pointer, is the linker script's (the first word of
// its .vectors: LONG(linker_stack_top)), an address the compiler cannot fold into a constant.
#pragma once

#include <array>
#include <cstddef>

extern "C" {
void reset_handler();
void hard_fault_handler();
void mem_manage_handler();
void bus_fault_handler();
void usage_fault_handler();
void unexpected_interrupt();
}

namespace slimo::hal::cortex_m {

using Handler = void (*)();

struct IrqHandler {
  std::size_t irq;
  Handler handler;
};

// The vectors from reset on: the system exceptions, then interrupts 0 .. N-1.
template <std::size_t N, std::size_t K>
constexpr std::array<Handler, 15 + N> vector_table(Handler systick,
                                                   const std::array<IrqHandler, K>& used) {
  std::array<Handler, 15 + N> v{
      reset_handler,
      unexpected_interrupt,  // NMI
      hard_fault_handler,
      mem_manage_handler,
      bus_fault_handler,
      usage_fault_handler,
      nullptr,
      nullptr,
      nullptr,
      nullptr,
      unexpected_interrupt,  // SVCall
      unexpected_interrupt,  // debug monitor
      nullptr,
      unexpected_interrupt,  // PendSV
      systick,
  };
  for (std::size_t k = 0; k < N; ++k) {
    v[15 + k] = unexpected_interrupt;
  }
  for (const IrqHandler& h : used) {
    v[15 + h.irq] = h.handler;  // an interrupt past N does not compile (constexpr)
  }
  return v;
}

}  // namespace slimo::hal::cortex_m
