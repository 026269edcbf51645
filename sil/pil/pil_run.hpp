// A processor-in-the-loop run: the firmware image in QEMU (an emulated Cortex-M4F) is the
// controller node, the host's plant and analog current loop the time master, in lockstep
// over SLCAN on the board's UART. The run downloads its parameter set to the board (which
// boots without one), reads it back as the SIL does, runs the scenario, and then asks the
// board for its status (stack high-water mark, timer rate) to turn the steps' timer ticks
// into instructions.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>

#include "sil/bus_link.hpp"
#include "sil/hybrid_simulation.hpp"
#include "sil/pil/qemu_target.hpp"

namespace slimo::pil {

struct PilRun {
  QemuSettings qemu;
  std::filesystem::path candump;  // empty: no recording
  std::uint8_t node_id = 1;
};

struct BoardReport {
  std::uint32_t stack_used_bytes = 0;
  std::uint32_t stack_size_bytes = 0;
  int processor_fault = 0;  // BoardStatus.processor_fault
  double timer_hz = 0.0;
};

struct PilResult {
  sil::SimulationResult simulation;
  sil::StepCost cost;
  std::optional<BoardReport> board;  // none when the run aborted: the board may be gone
  double ns_per_instruction = 1.0;
  // Instructions in `ticks` of the board's timer: with -icount each instruction advances
  // QEMU's clock by ns_per_instruction.
  [[nodiscard]] double instructions(double ticks) const {
    return ticks * 1e9 / board->timer_hz / ns_per_instruction;
  }
};

[[nodiscard]] PilResult run_hybrid_on_target(sil::HybridSetup setup, const PilRun& run);

// The machine's image next to a slimo binary in build/bin, as build/<preset>/bin/<image>:
// build/cortex-m4f/bin/slimo-mps2-an386.elf for the mps2-an386.
[[nodiscard]] std::filesystem::path default_image(const std::filesystem::path& slimo,
                                                  const TargetMachine& machine);

}  // namespace slimo::pil
