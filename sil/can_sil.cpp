#include "sil/can_sil.hpp"

#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "can/bus_factory.hpp"
#include "can/can_bus.hpp"
#include "can/controller_node.hpp"
#include "can/recording_bus.hpp"
#include "parameters/firmware_parameters.hpp"
#include "sil/bus_link.hpp"
#include "sil/exec_program.hpp"

namespace slimo::sil {

namespace {

// `slimo controller` as a child process for the run, stopped when the run ends; it never
// outlives this process (exec_program). The parameter set goes over a memory file the child
// inherits, so nothing is left on disk.
class ControllerProcess {
 public:
  ControllerProcess(const BusRun& run, const HybridSetup& setup) {
    const int set = parameter_file(setup.parameters);
    const std::vector<std::string> args = {run.program.string(),
                                           "controller",
                                           "--bus",
                                           run.bus,
                                           "--params",
                                           fmt::format("/proc/self/fd/{}", set),
                                           "--node",
                                           std::to_string(run.node_id),
                                           "--dac-bits",
                                           std::to_string(setup.dac.bits),
                                           "--dac-full-scale",
                                           fmt::format("{}", setup.dac.full_scale)};
    const pid_t parent = ::getpid();
    pid_ = ::fork();
    if (pid_ == 0) {
      exec_program(args, parent);
    }
    ::close(set);  // the child has its own
    if (pid_ < 0) {
      throw std::runtime_error(
          fmt::format("cannot start the controller process: {}", std::strerror(errno)));
    }
  }
  ControllerProcess(const ControllerProcess&) = delete;
  ControllerProcess& operator=(const ControllerProcess&) = delete;
  ~ControllerProcess() {
    ::kill(pid_, SIGTERM);  // it exits by itself once the run is closed; this if it missed it
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }

 private:
  // The set in an anonymous memory file left open across exec (no MFD_CLOEXEC).
  static int parameter_file(const firmware::ParameterSet& p) {
    const int fd = ::memfd_create("slimo-parameters", 0);
    if (fd < 0 || ::write(fd, &p, sizeof(p)) != static_cast<ssize_t>(sizeof(p))) {
      const std::string reason = std::strerror(errno);
      if (fd >= 0) {
        ::close(fd);
      }
      throw std::runtime_error(
          fmt::format("cannot pass the parameter set to the controller process: {}", reason));
    }
    return fd;
  }

  pid_t pid_ = -1;
};

// others_listen: the bus is one other processes can see (not the in-process one).
SimulationResult run_plant(HybridSetup setup, can::CanBus& bus, const BusRun& run,
                           const std::function<void()>& pump, bool others_listen) {
  BusLinkSettings settings;
  settings.node_id = run.node_id;
  settings.pace = run.pace;
  settings.download_parameters = run.download_parameters;
  settings.run_id = run.run_id != 0 ? run.run_id : random_run_id();
  settings.report = run.report;
  // The controller's telemetry costs five frames a step: it is asked for when someone can
  // see it (the trace, a recording, other listeners on a real bus).
  settings.telemetry = others_listen || !run.candump.empty() || setup.recording.rows_leave_run();
  if (run.report != nullptr) {
    run.report->run_id = settings.run_id;
  }
  std::optional<can::RecordingBus> recording;
  can::CanBus* plant = &bus;
  if (!run.candump.empty()) {
    plant = &recording.emplace(bus, run.candump, run.interface, can::RecordingBus::Stamp::Virtual);
  }
  StepCost* cost = run.cost;
  setup.link = [plant, settings, pump, cost](const HybridSetup& s) {
    return std::make_unique<BusLink>(*plant, s, settings, pump, cost);
  };
  SimulationResult result = run_hybrid(setup);
  if (recording) {
    recording->close();
  }
  return result;
}

}  // namespace

SimulationResult run_hybrid_on_bus(HybridSetup setup, const BusRun& run) {
  if (run.bus == can::kInprocBus) {
    can::InprocBus bus(2);  // 0: the plant and the host, 1: the controller
    can::ControllerNode controller(bus.endpoint(1), setup.parameters,
                                   {run.node_id, setup.dac.bits, setup.dac.full_scale});
    return run_plant(
        std::move(setup), bus.endpoint(0), run,
        [&controller] { controller.poll(std::chrono::milliseconds(0)); },
        /*others_listen=*/false);
  }
  const std::unique_ptr<can::CanBus> bus = can::open_bus(run.bus);
  std::optional<ControllerProcess> child;
  if (run.start_controller) {
    child.emplace(run, setup);
  }
  SimulationResult result = run_plant_on(*bus, std::move(setup), run);
  if (run.refusals != nullptr) {
    *run.refusals = bus->refusals();
  }
  return result;
}

SimulationResult run_plant_on(can::CanBus& bus, HybridSetup setup, const BusRun& run) {
  BusLinkSettings settings;
  settings.node_id = run.node_id;
  can::await_controller(bus, settings);  // before the recording: it opens with a clean exchange
  return run_plant(std::move(setup), bus, run, {}, /*others_listen=*/true);
}

}  // namespace slimo::sil
