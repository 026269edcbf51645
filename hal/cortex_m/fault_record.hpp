// What a processor fault exception leaves for the next boot. The fault handlers
// (startup.cpp) write it in RAM that the startup code does not clear (.noinit) and reset the
// board; at boot the firmware finds it, reports the exception in BoardStatus and latches
// FaultCode::ProcessorFault when the drive is next enabled. A magic word tells a record from
// power-up garbage.
#pragma once

#include <cstdint>

namespace slimo::hal::cortex_m {

enum class ProcessorFault : std::uint8_t {  // BoardStatus.processor_fault
  None = 0,
  HardFault = 1,
  MemManage = 2,
  BusFault = 3,
  UsageFault = 4,
};

struct FaultRecord {
  static constexpr std::uint32_t kValid = 0x464C5453U;  // "STLF"
  std::uint32_t magic;
  std::uint32_t kind;  // ProcessorFault
  std::uint32_t cfsr, hfsr;
  std::uint32_t pc;  // the faulting instruction, from the exception frame
};

// The record in .noinit; read (and cleared) once at boot.
extern FaultRecord fault_record;

// The fault the last reset came from (None after a power-up or a clean reset); clears the
// record so that the next reset does not report it again.
ProcessorFault take_fault_record();

}  // namespace slimo::hal::cortex_m
