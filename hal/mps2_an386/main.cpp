// The drive firmware on the mps2-an386 (Cortex-M4F): the unmodified control step and CAN
// node (firmware/), the SIL bridge standing in for the missing power hardware, and CAN frames
// tunnelled over UART0 in the SLCAN framing (firmware/protocol/slcan.hpp) to the host.
//
// A super-loop, never blocking: it moves UART bytes, hands completed frames to the node,
// steps the drive when a SilSample asks (PIL, the default) or when the T_E tick fires
// (BoardClock Timer), queues the node's answers as SLCAN lines, and sleeps until the next
// interrupt when there is nothing to do.
#include <array>
#include <cstdint>
#include <optional>

#include "firmware/drive_controller.hpp"
#include "firmware/protocol/slcan.hpp"
#include "firmware/sil_bridge_node.hpp"
#include "hal/mps2_an386/board_timers.hpp"
#include "hal/mps2_an386/fault_record.hpp"
#include "hal/mps2_an386/mps2_hal.hpp"
#include "hal/mps2_an386/stack_usage.hpp"
#include "hal/mps2_an386/transmit_queue.hpp"
#include "hal/mps2_an386/uart.hpp"

namespace slimo::hal::mps2_an386 {
namespace {

namespace fw = firmware::protocol;
namespace bridge = firmware::protocol::sil_bridge;
using Drive = firmware::DriveController<Mps2Hal>;
using Raw = std::array<std::int64_t, fw::kMaxSignals>;

constexpr std::uint8_t kNodeId = 1;

class Board {
 public:
  Board() {
    hal_.clock.start();
    uart_.start();
    boot_fault_ = take_fault_record();
    (void)drive_.load_from_storage();  // the set a host stored before a reset, if any
  }

  [[noreturn]] void run() {
    for (;;) {
      const bool received = receive();
      const bool stepped = tick();
      latch_boot_fault();
      queue_answers();
      const bool sent = tx_.drain(uart_);
      if (!received && !stepped && !sent) {
        sleep();
      }
    }
  }

 private:
  bool receive() {
    std::uint8_t byte = 0;
    if (!uart_.read(byte)) {
      return false;
    }
    const std::optional<fw::SlcanLine> line = decoder_.feed(static_cast<char>(byte));
    if (line) {
      take(*line);
    }
    return true;
  }

  void take(const fw::SlcanLine& line) {
    if (line.kind == fw::SlcanKind::Frame) {
      on_frame(line.frame);
      return;  // frames are not acknowledged (z\r): the answers are the acknowledgement
    }
    std::array<char, fw::kSlcanMaxLine> reply{};
    const std::size_t n = fw::encode_slcan_reply(line, true, identity_, reply);
    tx_.push(std::span<const char>(reply.data(), n));
  }

  // The board's own requests; everything else goes to the drive node.
  void on_frame(const fw::CanFrame& f) {
    fw::DecodedFrame d;
    if (fw::decode(f, kNodeId, d) == fw::FrameStatus::Accepted &&
        d.message == fw::message_of(fw::Command::BoardStatusRequest)) {
      send_status();
      return;
    }
    if (fw::decode(bridge::kProtocol, f, kNodeId, d) == fw::FrameStatus::Accepted &&
        d.message == fw::message_of(bridge::Command::BoardClock)) {
      set_clock(
          static_cast<bridge::BoardClockSource>(d.integer(bridge::signal::BoardClock::source)));
      return;
    }
    // Masked, as the step would run at the highest priority of a timer interrupt: the cost
    // the SilDac reports is the step's alone.
    asm volatile("cpsid i" ::: "memory");
    node_.receive(f);
    asm volatile("cpsie i" ::: "memory");
  }

  void set_clock(bridge::BoardClockSource source) {
    // The tick's period is T_E: only with a set, and never under way; a refusal is counted
    // in the heartbeat like the node's own.
    if (drive_.state() != firmware::DriveState::Disabled || !drive_.parameters_valid()) {
      node_.can().count_refused_command();
      return;
    }
    timer_paced_ = source == bridge::BoardClockSource::Timer;
    if (timer_paced_) {
      ControlTick::start(drive_.parameters().T_E);
    } else {
      ControlTick::stop();
    }
  }

  // Timer-paced: one step per tick. A tick that came while the last one was still waiting
  // means the loop missed a T_E: an overrun the step's own timing cannot see.
  bool tick() {
    if (!timer_paced_) {
      return false;
    }
    const std::uint32_t ticks = ControlTick::take();
    if (ticks == 0) {
      return false;
    }
    if (ticks > 1U) {
      drive_.report_fault(firmware::FaultCode::ControlStepOverrun);
    }
    drive_.step();
    node_.can().after_step(drive_.telemetry().time);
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

  void send_status() {
    fw::CanFrame f;
    (void)fw::encode_raw(
        fw::Command::BoardStatus, kNodeId,
        Raw{stack_used_bytes(), stack_size_bytes(), static_cast<std::int64_t>(boot_fault_),
            hal_.clock.ticks_per_second() / 1000U},
        f);
    queue(f);
  }

  void queue_answers() {
    fw::CanFrame f;
    while (tx_.room() >= fw::kSlcanMaxFrameLine && node_.pop(f)) {
      queue(f);
    }
  }

  void queue(const fw::CanFrame& f) {
    std::array<char, fw::kSlcanMaxFrameLine> line{};
    const std::size_t n = fw::encode_slcan(f, line);
    tx_.push(std::span<const char>(line.data(), n));
  }

  // Sleeps until an interrupt (a UART byte in or out, the tick) unless work is waiting;
  // interrupts are masked while deciding, so one arriving then still ends the WFI.
  void sleep() {
    asm volatile("cpsid i" ::: "memory");
    if (!uart_.readable() && !(tx_.pending() && uart_.writable()) && !ControlTick::pending()) {
      asm volatile("wfi" ::: "memory");
    }
    asm volatile("cpsie i" ::: "memory");
  }

  Mps2Hal hal_;
  Drive drive_{hal_};
  firmware::SilBridgeNode<Mps2Hal> node_{hal_, drive_, kNodeId, 0};
  Uart0 uart_;
  fw::SlcanDecoder decoder_;
  fw::SlcanIdentity identity_{};
  TransmitQueue tx_;
  ProcessorFault boot_fault_ = ProcessorFault::None;
  bool fault_latched_ = false;
  bool timer_paced_ = false;
};

}  // namespace
}  // namespace slimo::hal::mps2_an386

// Entered from reset_handler once RAM is set up (C++ does not let a program call main).
extern "C" [[noreturn]] void firmware_main() {
  static slimo::hal::mps2_an386::Board board;
  board.run();
}
