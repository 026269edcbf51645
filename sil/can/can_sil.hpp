// The SIL over CAN: the plant (time master) and the controller node exchange the SIL bridge
// frames on a bus, the host's commands and set points go the same way, and a candump log
// records the traffic stamped with the SIL's virtual time, preceded by the controller's
// parameter set as ParameterValue frames (so a replay check needs no parameter file).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "sil/simulation/hybrid_simulation.hpp"

namespace slimo::can {

struct BusRun {
  std::string bus = "inproc";      // inproc (the only in-process transport)
  std::filesystem::path candump;   // empty: no recording
  std::string interface = "can0";  // the interface name written in the log
  std::uint8_t node_id = 1;
};

[[nodiscard]] sil::SimulationResult run_hybrid_on_bus(sil::HybridSetup setup, const BusRun& run);

}  // namespace slimo::can
