// Reset and fault handlers of every Cortex-M4F image (a board's vector table, in its folder,
// points here). No vendor startup code: the Armv7-M exception model (DDI 0403, B1.5) is all
// this needs.
//
// Reset: enable the FPU (CPACR) before any float instruction, copy .data from its load
// address, clear .bss, paint the unused stack (for the high-water mark), run the static
// constructors, enter the image's main loop. A fault exception records itself in .noinit
// and resets the board.
#include <cstddef>
#include <cstdint>

#include "hal/cortex_m/fault_record.hpp"
#include "hal/cortex_m/registers.hpp"
#include "hal/cortex_m/stack_usage.hpp"
#include "hal/cortex_m/vector_table.hpp"

extern "C" {
// Addresses the linker script defines (arrays: they mark memory, they are not objects).
extern std::uint32_t linker_data_start[], linker_data_end[], linker_data_load[];
extern std::uint32_t linker_bss_start[], linker_bss_end[];
extern void (*linker_init_array_start[])();
extern void (*linker_init_array_end[])();
[[noreturn]] void firmware_main();  // the image's main loop (*_main.cpp, fault_probe.cpp)
}

namespace slimo::hal::cortex_m {

FaultRecord fault_record __attribute__((section(".noinit")));

ProcessorFault take_fault_record() {
  const bool valid = fault_record.magic == FaultRecord::kValid && fault_record.kind <= 4U;
  const auto kind = valid ? static_cast<ProcessorFault>(fault_record.kind) : ProcessorFault::None;
  fault_record.magic = 0;
  return kind;
}

namespace {

[[noreturn]] void record_and_reset(ProcessorFault kind, const std::uint32_t* frame) {
  fault_record.kind = static_cast<std::uint32_t>(kind);
  fault_record.cfsr = reg(scb::kCfsr);
  fault_record.hfsr = reg(scb::kHfsr);
  fault_record.pc = frame[6];  // stacked r0-r3, r12, lr, pc, xpsr
  fault_record.magic = FaultRecord::kValid;
  asm volatile("dsb" ::: "memory");
  reg(scb::kAircr) = scb::kAircrResetRequest;
  for (;;) {
    asm volatile("wfi");  // until the reset takes effect
  }
}

}  // namespace

}  // namespace slimo::hal::cortex_m

namespace board = slimo::hal::cortex_m;

// The exception frame is on the stack the faulting code used (MSP here: no RTOS threads).
#define SLIMO_FAULT_HANDLER(name, kind)                                          \
  extern "C" __attribute__((naked)) void name() {                                \
    asm volatile("mrs r0, msp\n mov r1, %0\n b fault_entry" ::"i"(kind) : "r0"); \
  }

extern "C" [[noreturn]] __attribute__((used)) void fault_entry(const std::uint32_t* frame,
                                                               std::uint32_t kind) {
  board::record_and_reset(static_cast<board::ProcessorFault>(kind), frame);
}

SLIMO_FAULT_HANDLER(hard_fault_handler, 1)
SLIMO_FAULT_HANDLER(mem_manage_handler, 2)
SLIMO_FAULT_HANDLER(bus_fault_handler, 3)
SLIMO_FAULT_HANDLER(usage_fault_handler, 4)

SLIMO_FAULT_HANDLER(unexpected_interrupt, 1)  // an interrupt nobody enabled: a fault

extern "C" void reset_handler() {
  board::reg(board::scb::kCpacr) |= board::scb::kCpacrFpuFull;  // before any float code
  asm volatile("dsb\n isb" ::: "memory");
  const std::size_t data_words = board::words_between(linker_data_start, linker_data_end);
  for (std::size_t k = 0; k < data_words; ++k) {
    linker_data_start[k] = linker_data_load[k];
  }
  const std::size_t bss_words = board::words_between(linker_bss_start, linker_bss_end);
  for (std::size_t k = 0; k < bss_words; ++k) {
    linker_bss_start[k] = 0;
  }
  board::paint_stack();
  // MemManage, BusFault and UsageFault get their own handlers; a division by zero traps.
  board::reg(board::scb::kShcsr) |= board::scb::kShcsrFaultEnables;
  board::reg(board::scb::kCcr) |= board::scb::kCcrDivideByZeroTrap;
  const auto constructors =
      static_cast<std::size_t>((reinterpret_cast<std::uintptr_t>(linker_init_array_end) -
                                reinterpret_cast<std::uintptr_t>(linker_init_array_start)) /
                               sizeof(linker_init_array_start[0]));
  for (std::size_t k = 0; k < constructors; ++k) {
    linker_init_array_start[k]();
  }
  firmware_main();
}
