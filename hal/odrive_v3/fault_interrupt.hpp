// The DRV8301's nFAULT (PD2) as an interrupt: on its falling edge the bridge's main output
// enable goes off at once, in the handler, rather than at the next T_E step that polls it
// (power_stage.hpp). The DRV8301 has cut its gates itself by then (latch-off over-current
// mode); this is the processor's side, for a fault it reports without latching, and within
// microseconds instead of up to 2.5 ms. The edge is latched (EdgeLatch): the step's fault
// inputs (power_stage.hpp) report a trip even when nFAULT is high again by then — a pulse
// shorter than T_E still latches fault 4 — until the drive clears its faults.
// EXTI line 2 from port D (SYSCFG_EXTICR1.EXTI2 = 0011, RM0090 9.2.3), its falling edge
// (FTSR), unmasked (IMR); the pending bit cleared by writing 1 (PR); NVIC IRQ 8.
//
// A template over the SYSCFG's and the EXTI's register access (hal/cortex_m/register_block.hpp).
#pragma once

#include <cstdint>

#include "hal/cortex_m/register_block.hpp"

namespace slimo::hal::odrive_v3 {

namespace exti {
inline constexpr std::uintptr_t kSyscfg = 0x40013800;
inline constexpr std::uintptr_t kExti = 0x40013C00;
inline constexpr std::uint32_t kExticr1 = 0x08;  // in the SYSCFG: EXTI0..3's ports
inline constexpr std::uint32_t kImr = 0x00;
inline constexpr std::uint32_t kFtsr = 0x0C;
inline constexpr std::uint32_t kPr = 0x14;
inline constexpr std::uint32_t kLine = 2;   // nFAULT is PD2
inline constexpr std::uint32_t kPortD = 3;  // EXTICR's code of port D
inline constexpr int kIrq = 8;              // EXTI2 (RM0090 table 61)
}  // namespace exti

// The edge seen, from the interrupt to the step (a bool store and load are single accesses).
struct EdgeLatch {
  volatile bool fell = false;
};

template <cortex_m::RegisterBlock Syscfg, cortex_m::RegisterBlock Exti>
class FaultInterrupt {
 public:
  FaultInterrupt(Syscfg syscfg, Exti line, EdgeLatch& latch)
      : syscfg_(syscfg), exti_(line), latch_(latch) {}

  // EXTI2 from PD2 on its falling edge, unmasked; a pending edge from before cleared.
  void start() {
    constexpr std::uint32_t shift = 4U * exti::kLine;
    const std::uint32_t cr = syscfg_.read(exti::kExticr1);
    syscfg_.write(exti::kExticr1, (cr & ~(0xFU << shift)) | (exti::kPortD << shift));
    exti_.write(exti::kFtsr, exti_.read(exti::kFtsr) | (1U << exti::kLine));
    exti_.write(exti::kPr, 1U << exti::kLine);
    exti_.write(exti::kImr, exti_.read(exti::kImr) | (1U << exti::kLine));
  }

  // The handler's body: the bridge off (`off` the enable's set_enabled(false)), the edge
  // latched for the step and acknowledged.
  template <class BridgeOff>
  void on_interrupt(BridgeOff&& off) {
    off();
    latch_.fell = true;
    exti_.write(exti::kPr, 1U << exti::kLine);
  }

 private:
  Syscfg syscfg_;
  Exti exti_;
  EdgeLatch& latch_;
};

}  // namespace slimo::hal::odrive_v3
