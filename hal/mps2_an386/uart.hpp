// The CMSDK APB UART0 of the mps2-an386, polled and never blocking: the main loop moves the
// bytes, so the control step never waits on the link; its interrupts only end a sleep. Under QEMU
// the serial backend holds further input until the receive buffer is read (no overrun).
#pragma once

#include <cstdint>

#include "hal/mps2_an386/board_registers.hpp"

namespace slimo::hal::mps2_an386 {

class Uart0 {
 public:
  // 115200 baud at PCLK (a real UART: QEMU sends as fast as the host reads).
  static constexpr std::uint32_t kBaudDivisor = kSystemClockHz / 115200U;

  void start() {
    reg(uart::kUart0 + uart::kBaudDiv) = kBaudDivisor;
    // The interrupts only wake the main loop from its sleep (uart0_handler clears them).
    reg(uart::kUart0 + uart::kCtrl) =
        uart::kCtrlTxEnable | uart::kCtrlRxEnable | uart::kCtrlTxInterrupt | uart::kCtrlRxInterrupt;
    reg(scb::kNvicIser0) = (1U << uart::kRxIrq) | (1U << uart::kTxIrq);
  }
  [[nodiscard]] static bool readable() {
    return (reg(uart::kUart0 + uart::kState) & uart::kStateRxFull) != 0U;
  }
  [[nodiscard]] static bool writable() {
    return (reg(uart::kUart0 + uart::kState) & uart::kStateTxFull) == 0U;
  }
  // Its interrupts stay enabled (uart0_handler clears each): nothing to arm.
  static void arm_wakeup(bool /*sending*/) {}
  // A received byte, if one is waiting.
  bool read(std::uint8_t& byte) {
    const std::uint32_t state = reg(uart::kUart0 + uart::kState);
    if ((state & uart::kStateOverruns) != 0U) {
      ++overruns_;  // a byte was lost: the SLCAN decoder will reject the broken line
      reg(uart::kUart0 + uart::kState) = uart::kStateOverruns;
    }
    if ((state & uart::kStateRxFull) == 0U) {
      return false;
    }
    byte = static_cast<std::uint8_t>(reg(uart::kUart0 + uart::kData));
    return true;
  }
  // Sends a byte if the transmitter has room; false when it is still busy.
  bool write(std::uint8_t byte) {
    if ((reg(uart::kUart0 + uart::kState) & uart::kStateTxFull) != 0U) {
      return false;
    }
    reg(uart::kUart0 + uart::kData) = byte;
    return true;
  }
  [[nodiscard]] std::uint32_t overruns() const { return overruns_; }

 private:
  std::uint32_t overruns_ = 0;
};

}  // namespace slimo::hal::mps2_an386
