#include "sil/can/can_sil.hpp"

#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "sil/can/bus_link.hpp"
#include "sil/can/can_bus.hpp"
#include "sil/can/candump_log.hpp"
#include "sil/can/controller_node.hpp"

namespace slimo::can {

namespace {

// Records every frame of the bus into a candump log.
class Recorder {
 public:
  Recorder(const std::filesystem::path& path, std::string interface)
      : file_(path), writer_(file_), interface_(std::move(interface)) {
    if (!file_) {
      throw std::runtime_error(fmt::format("{}: cannot write the candump log", path.string()));
    }
  }
  void operator()(const BusFrame& f) { writer_.write({f.time_us, interface_, f.frame}); }

 private:
  std::ofstream file_;
  CandumpWriter writer_;
  std::string interface_;
};

}  // namespace

sil::SimulationResult run_hybrid_on_bus(sil::HybridSetup setup, const BusRun& run) {
  if (run.bus != "inproc") {
    throw std::invalid_argument(fmt::format("unknown --bus '{}' (inproc)", run.bus));
  }
  InprocBus bus(2);  // 0: the plant and the host, 1: the controller
  std::optional<Recorder> recorder;
  if (!run.candump.empty()) {
    recorder.emplace(run.candump, run.interface);
    bus.set_tap([&recorder](const BusFrame& f) { (*recorder)(f); });
  }
  ControllerNode controller(bus.endpoint(1), setup.parameters,
                            {run.node_id, setup.dac.bits, setup.dac.full_scale});
  controller.announce_parameters(0);
  BusLinkSettings settings;
  settings.node_id = run.node_id;
  setup.link = [&bus, &controller, settings](const sil::HybridSetup& s) {
    return std::make_unique<BusLink>(bus.endpoint(0), s, settings, [&controller] {
      controller.poll(std::chrono::milliseconds(0));
    });
  };
  return sil::run_hybrid(setup);
}

}  // namespace slimo::can
