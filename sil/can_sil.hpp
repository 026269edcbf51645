// The SIL over CAN: the plant (time master) and the controller node exchange the SIL bridge
// frames on a bus, the host's commands and set points go the same way, and a candump log
// records the traffic stamped with the SIL's virtual time. A run begins by reading the
// controller's parameter set over the bus (so a recording opens with it and a replay check
// needs no parameter file).
//
// inproc: the controller node runs in this process on the in-process bus. udp:…: the
// controller is another process on the network bus -- started here (`slimo sil`) or by the
// user (`slimo controller`, with `slimo plant` for this side).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "can/bus_factory.hpp"
#include "can/can_bus.hpp"
#include "sil/bus_link.hpp"
#include "sil/hybrid_simulation.hpp"

namespace slimo::sil {

struct BusRun {
  std::string bus = can::kInprocBus;  // inproc, or udp:GROUP[:PORT]
  std::filesystem::path candump;      // empty: no recording
  std::string interface = "can0";     // the interface name written in the log
  std::uint8_t node_id = 1;
  double pace = 0.0;  // > 0: at most this many times real time (see BusLinkSettings)
  // udp: start `slimo controller` as a child process (slimo sil); false: one is running.
  bool start_controller = true;
  std::filesystem::path program = "/proc/self/exe";  // the slimo to start it with
  bool download_parameters = false;  // the controller boots without this run's set (PIL)
  StepCost* cost = nullptr;          // if given: the steps' cost the controller reports
  // If given: what the plant's transport refused below the frames (UDP datagrams), by reason.
  std::vector<can::TransportRefusal>* refusals = nullptr;
  // The run's identifier (BusLinkSettings::run_id); 0: chosen at random.
  std::uint32_t run_id = 0;
  BridgeReport* report = nullptr;  // if given: the run's id and what the controller reported
};

[[nodiscard]] SimulationResult run_hybrid_on_bus(HybridSetup setup, const BusRun& run);

// The plant's side of a run on a bus already open, with the controller found on it (a board
// in QEMU: the caller keeps the connection to ask the board more after the run).
[[nodiscard]] SimulationResult run_plant_on(can::CanBus& bus, HybridSetup setup, const BusRun& run);

}  // namespace slimo::sil
