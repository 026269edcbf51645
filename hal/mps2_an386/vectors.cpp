// The vector table of the mps2-an386 image: the Armv7-M system exceptions (hal/cortex_m/
// startup.cpp's reset and fault handlers) and the AN386's 32 interrupts, of which UART0 and
// the T_E timer are used (control_tick.cpp); any other is unexpected, a fault.
#include <cstdint>

extern "C" {
extern std::uint32_t linker_stack_top[];  // from the linker script
void reset_handler();
void hard_fault_handler();
void mem_manage_handler();
void bus_fault_handler();
void usage_fault_handler();
void unexpected_interrupt();
void timer0_handler();  // control_tick.cpp: the T_E tick
void uart0_handler();   // control_tick.cpp: wakes the main loop
}

using Handler = void (*)();

// Armv7-M vector table: the initial stack pointer, 15 system exceptions, then the AN386's
// 32 interrupts (UART0 and the T_E timer are used; the others are unexpected).
extern "C" __attribute__((section(".vectors"), used)) const Handler vector_table[16 + 32] = {
    reinterpret_cast<Handler>(linker_stack_top),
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
    unexpected_interrupt,  // SysTick
    // IRQ 0..31
    uart0_handler,
    uart0_handler,
    unexpected_interrupt,
    unexpected_interrupt,
    unexpected_interrupt,
    unexpected_interrupt,
    unexpected_interrupt,
    unexpected_interrupt,
    timer0_handler,
    unexpected_interrupt,
    unexpected_interrupt,
    unexpected_interrupt,
    unexpected_interrupt,
    unexpected_interrupt,
    unexpected_interrupt,
    unexpected_interrupt,
    unexpected_interrupt,
    unexpected_interrupt,
    unexpected_interrupt,
    unexpected_interrupt,
    unexpected_interrupt,
    unexpected_interrupt,
    unexpected_interrupt,
    unexpected_interrupt,
    unexpected_interrupt,
    unexpected_interrupt,
    unexpected_interrupt,
    unexpected_interrupt,
    unexpected_interrupt,
    unexpected_interrupt,
    unexpected_interrupt,
    unexpected_interrupt,
};
