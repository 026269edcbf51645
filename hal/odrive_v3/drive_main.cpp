// The plain drive image of the ODrive v3 (slimo-odrive-v3.elf, the one to flash): the main loop
// of a real drive board (hal/cortex_m/drive_loop.hpp) on axis M0's hardware (drive_hal.hpp),
// the host's frames on the board's CAN bus (can_link.hpp), the T_E tick from SysTick, the
// current held by the fast interrupt at the PWM's rate. Interrupt priorities: the fast current
// interrupt and nFAULT's edge at 0, the most urgent, which the step does not mask
// (kStepBasepri); SysTick and the CAN wake-ups at kLowPriority, which it does.
#include "hal/cortex_m/drive_loop.hpp"
#include "hal/odrive_v3/board_timers.hpp"
#include "hal/odrive_v3/can_link.hpp"
#include "hal/odrive_v3/drive_hal.hpp"

namespace slimo::hal::odrive_v3 {

inline constexpr std::uint8_t kLowPriority = 0x40;  // the part's 4 bits: group 4 of 16

struct OdriveDrivePlatform {
  using Link = CanLink<cortex_m::MemoryMapped>;
  using Tick = ControlTick;
  using Timer = StepTimer;
  static constexpr std::uint8_t kStepBasepri = kLowPriority;
};

}  // namespace slimo::hal::odrive_v3

extern "C" void adc_handler() {  // the end of the shunts' injected sequence
  slimo::hal::odrive_v3::g_fast_loop->on_conversion();
}

extern "C" void exti2_handler() {  // nFAULT fell: the bridge off now, the step latches fault 4
  slimo::hal::odrive_v3::g_fault_edge->on_interrupt();
}

// Entered from reset_handler once RAM is set up (C++ does not let a program call main).
extern "C" [[noreturn]] void firmware_main() {
  namespace board = slimo::hal::odrive_v3;
  namespace cortex_m = slimo::hal::cortex_m;
  cortex_m::set_systick_priority(board::kLowPriority);
  cortex_m::set_irq_priority(board::bxcan::kTxIrq, board::kLowPriority);
  cortex_m::set_irq_priority(board::bxcan::kRx0Irq, board::kLowPriority);
  cortex_m::enable_irq(board::bxcan::kTxIrq);
  cortex_m::enable_irq(board::bxcan::kRx0Irq);
  cortex_m::run_board<board::OdriveDrivePlatform, board::OdriveDriveHal,
                      cortex_m::DriveLoop<board::OdriveDrivePlatform, board::OdriveDriveHal>>();
}
