// A test image, not the product: proves on the emulated board that the fault handlers of
// hal/cortex_m/startup.cpp record a processor fault and reset the board. First boot (no record):
// execute an undefined instruction (a UsageFault). After the reset: report the record on UART0 as
// "FAULT <kind> CFSR <hex>\r" and stop.
#include <array>
#include <cstdint>

#include "hal/cortex_m/fault_record.hpp"
#include "hal/mps2_an386/uart.hpp"

namespace {

void send(slimo::hal::mps2_an386::Uart0& uart, char c) {
  while (!uart.write(static_cast<std::uint8_t>(c))) {
  }
}

void send_hex(slimo::hal::mps2_an386::Uart0& uart, std::uint32_t v) {
  for (int shift = 28; shift >= 0; shift -= 4) {
    send(uart, "0123456789ABCDEF"[(v >> static_cast<unsigned>(shift)) & 0xFU]);
  }
}

}  // namespace

extern "C" [[noreturn]] void firmware_main() {
  namespace board = slimo::hal::mps2_an386;
  namespace cortex_m = slimo::hal::cortex_m;
  const std::uint32_t cfsr = cortex_m::fault_record.cfsr;
  const cortex_m::ProcessorFault kind = cortex_m::take_fault_record();
  if (kind == cortex_m::ProcessorFault::None) {
    asm volatile("udf #0");
  }
  board::Uart0 uart;
  uart.start();
  for (const char c : std::array<char, 6>{'F', 'A', 'U', 'L', 'T', ' '}) {
    send(uart, c);
  }
  send(uart, static_cast<char>('0' + static_cast<int>(kind)));
  for (const char c : std::array<char, 6>{' ', 'C', 'F', 'S', 'R', ' '}) {
    send(uart, c);
  }
  send_hex(uart, cfsr);
  send(uart, '\r');
  for (;;) {
    asm volatile("wfi");
  }
}
