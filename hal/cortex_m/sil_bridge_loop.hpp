// The SIL-bridge main loop of every Cortex-M4F board (a board's SIL-bridge image, the one
// `slimo pil` runs): the unmodified control step and CAN node (firmware/) with the SIL bridge
// standing in for the power hardware (firmware/sil_bridge_node.hpp): the host plant's
// SilSample frames pace the step and carry the encoder counts, the SilDac answers carry the
// DAC code back. A BoardClock frame selects the board's T_E tick instead (a run on the
// board's own clock). The board's start, link and super-loop are board.hpp's.
#pragma once

#include "firmware/protocol/signal_codec.hpp"
#include "firmware/protocol/sil_bridge_tables.hpp"
#include "firmware/sil_bridge_node.hpp"
#include "hal/cortex_m/board.hpp"
#include "hal/sil_bridge_io.hpp"

namespace slimo::hal::cortex_m {

namespace fw = firmware::protocol;
namespace bridge = firmware::protocol::sil_bridge;

template <Platform P, sil_bridge::BridgedHal Hal>
requires BoardHal<Hal, P>
class SilBridgeLoop {
  using SilBridgeBoard = Board<P, Hal>;

 public:
  explicit SilBridgeLoop(SilBridgeBoard& board) : board_(board) {}

  // BoardClock is this loop's; everything else goes to the bridge node, masked as the step
  // would run at the top priority of a timer interrupt: the cost a SilDac reports is the
  // step's alone. The node serves one run; the next run's SilOpen restarts the board, which
  // answers that SilOpen's next attempt afresh (as `slimo controller --serve` starts a node
  // afresh for each run), so that a host runs one run after another on it (an identification
  // experiment, then the verification step); until then the served run's board stays as it
  // ended, its status readable.
  void on_frame(const fw::CanFrame& f) {
    fw::DecodedFrame d;
    if (fw::decode(bridge::kProtocol, f, SilBridgeBoard::kNodeId, d) == fw::FrameStatus::Accepted) {
      if (d.message == fw::message_of(bridge::SilBridgeCommand::BoardClock)) {
        set_clock(
            static_cast<bridge::BoardClockSource>(d.integer(bridge::signal::BoardClock::source)));
        return;
      }
      if (d.message == fw::message_of(bridge::SilBridgeCommand::SilOpen) &&
          node_.run_phase() == firmware::RunPhase::Ended) {
        SilBridgeBoard::restart();
      }
    }
    masked([&] { node_.receive(f); });
  }

  bool tick() { return timer_paced_ && board_.step_on_tick(node_.can()); }

  bool pop(fw::CanFrame& f) { return node_.pop(f); }

 private:
  void set_clock(bridge::BoardClockSource source) {
    // The tick's period is T_E: only with a set, and never under way; a refusal is counted
    // in the heartbeat like the node's own.
    const auto& drive = board_.drive();
    if (drive.state() != firmware::DriveState::Disabled || !drive.parameters_valid()) {
      node_.can().count_refused_command();
      return;
    }
    timer_paced_ = source == bridge::BoardClockSource::Timer;
    if (timer_paced_) {
      P::Tick::start(drive.parameters().T_E);
    } else {
      P::Tick::stop();
    }
  }

  SilBridgeBoard& board_;
  firmware::SilBridgeNode<Hal> node_{board_.hal(), board_.drive(), SilBridgeBoard::kNodeId, 0};
  bool timer_paced_ = false;
};

}  // namespace slimo::hal::cortex_m
