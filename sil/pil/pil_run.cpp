#include "sil/pil/pil_run.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "can/bus_factory.hpp"
#include "hal/sil_bridge_io.hpp"
#include "sil/can_sil.hpp"

namespace slimo::pil {

namespace {

namespace fw = firmware::protocol;

BoardReport read_board_status(can::CanBus& bus, std::uint8_t node_id) {
  sil::BusLinkSettings settings;
  settings.node_id = node_id;
  for (int attempt = 0; attempt < settings.attempts; ++attempt) {
    const auto d = can::ask(bus, settings, fw::Command::BoardStatusRequest, {},
                            fw::Command::BoardStatus, 0, {});
    if (d) {
      BoardReport r;
      r.stack_used_bytes =
          static_cast<std::uint32_t>(d->integer(fw::signal::BoardStatus::stack_used));
      r.stack_size_bytes =
          static_cast<std::uint32_t>(d->integer(fw::signal::BoardStatus::stack_size));
      r.processor_fault = static_cast<int>(d->integer(fw::signal::BoardStatus::processor_fault));
      r.timer_hz = 1e3 * static_cast<double>(d->integer(fw::signal::BoardStatus::timer_khz));
      return r;
    }
  }
  throw std::runtime_error(fmt::format("the board (node {}) sent no BoardStatus", node_id));
}

}  // namespace

PilResult run_hybrid_on_target(sil::HybridSetup setup, const PilRun& run) {
  const hal::sil_bridge::CurrentReference board_dac;  // the image's (hal/mps2_an386)
  if ((1 << (setup.dac.bits - 1)) - 1 != board_dac.max ||
      static_cast<float>(setup.dac.full_scale) != board_dac.scale) {
    throw std::invalid_argument(fmt::format(
        "the board's DAC has codes up to {} for w_1 = {} (12 bits): this run's DAC ({} bits, "
        "full scale {}) cannot be run on it",
        board_dac.max, board_dac.scale, setup.dac.bits, setup.dac.full_scale));
  }
  QemuTarget target(run.qemu);
  PilResult result;
  result.ns_per_instruction = target.ns_per_instruction();
  try {
    const std::unique_ptr<can::CanBus> bus = can::open_bus(target.bus());
    sil::BusRun plant;
    plant.candump = run.candump;
    plant.node_id = run.node_id;
    plant.download_parameters = true;
    plant.cost = &result.cost;
    result.simulation = sil::run_plant_on(*bus, std::move(setup), plant);
    if (!result.simulation.abort_time) {  // an aborted run's board may be gone (QEMU killed)
      result.board = read_board_status(*bus, run.node_id);
    }
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{} (QEMU: {})", e.what(), target.log()));
  }
  if (result.board && result.board->processor_fault != 0) {
    throw std::runtime_error(
        fmt::format("the board reset on a processor fault (BoardStatus.processor_fault {})",
                    result.board->processor_fault));
  }
  return result;
}

std::filesystem::path default_image(const std::filesystem::path& slimo,
                                    const TargetMachine& machine) {
  return slimo.parent_path().parent_path() / machine.preset / "bin" / machine.image;
}

}  // namespace slimo::pil
