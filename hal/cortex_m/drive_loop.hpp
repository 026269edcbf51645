// The plain drive's main loop of every Cortex-M4F board (a board's drive image): the drive's
// CAN node (firmware/drive_can_node.hpp) serves the host's frames (parameters, commands, set
// points, telemetry configuration) over the board's CAN link, and the board's T_E tick paces
// the step: each tick the drive reads the board's encoders, runs the control step
// and writes its DAC, then the node sends the heartbeat and telemetry that are due. No SIL
// bridge: no frame from the host paces or feeds the step. The board's start, link and
// super-loop are board.hpp's.
#pragma once

#include "firmware/drive_can_node.hpp"
#include "firmware/protocol/signal_codec.hpp"
#include "hal/cortex_m/board.hpp"

namespace slimo::hal::cortex_m {

// The plain drive's main loop on a board of platform P with the HAL Hal.
template <Platform P, BoardHal<P> Hal>
class DriveLoop {
  using CanFrame = firmware::protocol::CanFrame;
  using DriveBoard = Board<P, Hal>;

 public:
  explicit DriveLoop(DriveBoard& board) : board_(board) { follow_parameters(); }

  void on_frame(const CanFrame& f) {
    (void)node_.receive(f);  // a refusal is counted in the heartbeat
    follow_parameters();
  }

  bool tick() { return board_.step_on_tick(node_); }

  bool pop(CanFrame& f) { return node_.pop(f); }

 private:
  // The tick runs at the T_E of the drive's parameter set, from when a valid one is there (the
  // stored set at boot, or a host's download); without one there is no T_E and no step. A
  // HAL with on_parameters (a drive board's current loop gain, its watchdog) hears of each
  // new valid set.
  void follow_parameters() {
    const auto& drive = board_.drive();
    const float period = drive.parameters_valid() ? drive.parameters().T_E : 0.0F;
    if constexpr (requires { board_.hal().on_parameters(drive.parameters()); }) {
      if (drive.parameters_valid() && (!heard_ || drive.parameters().crc != parameters_crc_)) {
        board_.hal().on_parameters(drive.parameters());
        parameters_crc_ = drive.parameters().crc;
        heard_ = true;
      }
    }
    if (period != tick_period_) {
      P::Tick::start(period);  // 0 stops it
      tick_period_ = period;
    }
  }

  DriveBoard& board_;
  firmware::DriveCanNode<typename DriveBoard::Drive> node_{board_.drive(), DriveBoard::kNodeId};
  float tick_period_ = 0.0F;
  std::uint32_t parameters_crc_ = 0;  // of the set the HAL last heard of
  bool heard_ = false;
};

}  // namespace slimo::hal::cortex_m
