// What the main loops of every Cortex-M4F board share (a board's sil_bridge_main.cpp,
// drive_main.cpp): the board's start (step timer, link, the fault record the last reset left,
// the stored parameter set), the super-loop, the board's own request (BoardStatus), the step
// on the T_E tick, the processor fault latched at the first enable, and the sleep between
// interrupts. A board brings its Platform: its UART, its T_E tick and its step timer.
//
// The super-loop never blocks: it moves the link's bytes, hands the host's frames to the main
// loop's CAN node, lets the loop step when it is due, queues the node's answers, and sleeps
// until the next interrupt when there is nothing to do. A main loop is a MainLoop: it owns
// the drive's CAN node and decides what a frame and a tick do.
#pragma once

#include <array>
#include <concepts>
#include <cstdint>

#include "firmware/drive_controller.hpp"
#include "firmware/protocol/signal_codec.hpp"
#include "hal/cortex_m/fault_record.hpp"
#include "hal/cortex_m/registers.hpp"
#include "hal/cortex_m/slcan_link.hpp"
#include "hal/cortex_m/stack_usage.hpp"
#include "hal/drive_hal.hpp"

namespace slimo::hal::cortex_m {

template <class L>
concept MainLoop = requires(L& l, const firmware::protocol::CanFrame& in,
                            firmware::protocol::CanFrame& out) {
  { l.on_frame(in) } -> std::same_as<void>;  // a host frame that is not the board's own
  { l.tick() } -> std::same_as<bool>;        // steps the drive when due; true when it did
  { l.pop(out) } -> std::same_as<bool>;      // the next frame to send, false when none
};

// Runs f with interrupts masked (PRIMASK): as code at the top interrupt priority runs, so that
// a step's cost is its own, and so that no interrupt slips in between a check and the sleep
// that depends on it.
template <class F>
void masked(F&& f) {
  asm volatile("cpsid i" ::: "memory");
  f();
  asm volatile("cpsie i" ::: "memory");
}

// Runs the step with the interrupts of platform P that may wait masked: all of them (PRIMASK,
// masked()) unless the platform has an interrupt that must not wait for a step — the drive
// board's fast current interrupt — and names kStepBasepri: then BASEPRI masks the interrupts
// of that priority value and above, and the more urgent ones preempt the step.
template <class P, class F>
void masked_for_step(F&& f) {
  if constexpr (requires { P::kStepBasepri; }) {
    std::uint32_t before = 0;
    asm volatile("mrs %0, basepri" : "=r"(before));
    asm volatile("msr basepri, %0" ::"r"(std::uint32_t{P::kStepBasepri}) : "memory");
    f();
    asm volatile("msr basepri, %0" ::"r"(before) : "memory");
  } else {
    masked(f);
  }
}

// A board's parts: its link to the host's bus (a FrameLink: SLCAN over a UART, or a CAN
// controller), its T_E tick (static: its interrupt counts ticks) and the free-running timer
// that times the step (a hal::MonotonicTimer).
template <class P>
concept Platform = FrameLink<typename P::Link> && MonotonicTimer<typename P::Timer> &&
    requires(float period_s) {
  {P::Tick::start(period_s)};  // the period nearest T_E; 0 stops it
  {P::Tick::stop()};
  { P::Tick::take() } -> std::same_as<std::uint32_t>;  // ticks since the last
  { P::Tick::pending() } -> std::same_as<bool>;
  { P::Tick::running() } -> std::same_as<bool>;
};

// A DriveHal of a board on platform P: its step timer is the platform's, which the board
// starts. A HAL may also have service(), which the super-loop calls at each turn (a drive
// board's watchdog reload: a loop that stops turning resets the board).
template <class H, class P>
concept BoardHal = DriveHal<H> && requires(H& h) {
  { h.clock } -> std::same_as<typename P::Timer&>;
  {h.clock.start()};
};

template <Platform P, BoardHal<P> Hal>
class Board {
 public:
  using Drive = firmware::DriveController<Hal>;
  static constexpr std::uint8_t kNodeId = 1;

  Board() {
    reg(scb::kScr) |= scb::kScrSevOnPend;  // sleep(): a masked interrupt ends a WFE
    hal_.clock.start();
    link_.start();
    boot_fault_ = take_fault_record();
    (void)drive_.load_from_storage();  // the set a host stored before a reset, if any
  }
  Board(const Board&) = delete;
  Board& operator=(const Board&) = delete;

  [[nodiscard]] Hal& hal() { return hal_; }
  [[nodiscard]] Drive& drive() { return drive_; }

  // A clean reset (no fault record): the board starts afresh, its stored parameter set kept.
  [[noreturn]] static void restart() {
    asm volatile("dsb" ::: "memory");
    reg(scb::kAircr) = scb::kAircrResetRequest;
    for (;;) {
      asm volatile("wfi");  // until the reset takes effect
    }
  }

  template <MainLoop Loop>
  [[noreturn]] void run(Loop& loop) {
    for (;;) {
      if constexpr (requires { hal_.service(); }) {
        hal_.service();
      }
      const bool received = link_.receive([&](const firmware::protocol::CanFrame& f) {
        if (!board_request(f)) {
          loop.on_frame(f);
        }
      });
      const bool stepped = loop.tick();
      latch_boot_fault();
      firmware::protocol::CanFrame f;
      while (link_.has_room_for_frame() && loop.pop(f)) {
        link_.send(f);
      }
      const bool sent = link_.drain();
      if (!received && !stepped && !sent) {
        sleep();
      }
    }
  }

  // One step per T_E tick of the platform, after_step on the drive's CAN node `can`; true when it
  // stepped. A tick that came while the last one was still waiting means the loop missed a
  // T_E: an overrun the step's own timing cannot see.
  template <class CanNode>
  bool step_on_tick(CanNode& can) {
    const std::uint32_t ticks = P::Tick::take();
    if (ticks == 0) {
      return false;
    }
    if (ticks > 1U) {
      drive_.report_fault(firmware::FaultCode::ControlStepOverrun);
    }
    masked_for_step<P>([&] { drive_.step(); });
    can.after_step(drive_.telemetry().step);
    return true;
  }

 private:
  // The board's own request, answered here for every main loop.
  bool board_request(const firmware::protocol::CanFrame& f) {
    firmware::protocol::DecodedFrame d;
    if (firmware::protocol::decode(f, kNodeId, d) != firmware::protocol::FrameStatus::Accepted ||
        d.message->command !=
            static_cast<std::uint8_t>(firmware::protocol::Command::BoardStatusRequest)) {
      return false;
    }
    firmware::protocol::CanFrame status;
    (void)firmware::protocol::encode_raw(
        firmware::protocol::Command::BoardStatus, kNodeId,
        std::array<std::int64_t, firmware::protocol::kMaxSignals>{
            stack_used_bytes(), stack_size_bytes(), static_cast<std::int64_t>(boot_fault_),
            hal_.clock.ticks_per_second() / 1000U},
        status);
    link_.send(status);
    return true;
  }

  // A board that reset on a processor fault does not run on as if nothing happened: the
  // first enable after it latches fault 9 (faults are not latched while DISABLED); a host
  // that has seen it clears it.
  void latch_boot_fault() {
    if (boot_fault_ != ProcessorFault::None && !fault_latched_ &&
        drive_.state() != firmware::DriveState::Disabled) {
      drive_.report_fault(firmware::FaultCode::ProcessorFault);
      fault_latched_ = true;
    }
  }

  // Sleeps until an interrupt (a UART byte in or out, the tick) unless work is waiting;
  // interrupts are masked while deciding, so one arriving then still ends the sleep. While
  // the T_E tick runs the sleep is a WFE, which a pending interrupt ends as a WFI does
  // (SEVONPEND): under QEMU's -icount a WFI misses every other timer interrupt (the drive
  // image's tests saw half the steps per virtual second), while QEMU runs a WFE as a yield.
  void sleep() {
    masked([&] {
      if (!link_.idle() || P::Tick::pending()) {
        return;
      }
      link_.arm_wakeup();
      if (P::Tick::running()) {
        asm volatile("wfe" ::: "memory");
      } else {
        asm volatile("wfi" ::: "memory");
      }
    });
  }

  Hal hal_;
  Drive drive_{hal_};
  typename P::Link link_;
  ProcessorFault boot_fault_ = ProcessorFault::None;
  bool fault_latched_ = false;
};

// An image's firmware_main (entered from reset_handler once RAM is set up): the board and its
// main loop, built on first use, and the super-loop.
template <Platform P, BoardHal<P> Hal, MainLoop Loop>
[[noreturn]] void run_board() {
  static Board<P, Hal> board;
  static Loop loop(board);
  board.run(loop);
}

}  // namespace slimo::hal::cortex_m
