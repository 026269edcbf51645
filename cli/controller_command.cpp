#include "cli/controller_command.hpp"
#include "cli/command_errors.hpp"
#include "cli/numbers.hpp"

#include <csignal>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <string_view>

#include <fmt/format.h>

#include "can/bus_factory.hpp"
#include "can/controller_node.hpp"
#include "firmware/parameter_validation.hpp"
#include "io/output_paths.hpp"
#include "parameters/firmware_parameters.hpp"

namespace slimo::cli {

namespace {

volatile std::sig_atomic_t stop_requested = 0;
void request_stop(int /*signal*/) {
  stop_requested = 1;
}

struct ControllerOptions {
  std::string bus;
  std::string params;
  int node = 1;
  int dac_bits = 12;
  double dac_full_scale = 1.25;
  int bridge_fault_after = 0;
  bool serve = false;  // run after run; else it exits when its run ends
};

void print_statistics(const can::ControllerNode& node, const can::CanBus& bus,
                      std::string_view why) {
  const can::BridgeCounters b = node.bridge();
  const auto refusals = bus.refusals();  // below the frames: the transport's own count
  std::cerr << fmt::format(
      "slimo controller: stopped ({}) after {} run(s), {} samples ({} repeated, {} lost, {} "
      "late), {} foreign frames (of another run or of none), {} frames refused{}\n",
      why, b.runs, b.samples, b.repeated, b.lost, b.reordered, b.foreign, node.rejected().total(),
      refusals.empty() ? "" : ", " + can::refusals_text(refusals));
}

// The binary set (its magic first) as NVM holds it, or the TOML file.
firmware::ParameterSet read_parameters(const std::string& path) {
  io::check_input_file(path);
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::uint32_t magic = 0;
  if (bytes.size() >= sizeof(magic)) {
    std::memcpy(&magic, bytes.data(), sizeof(magic));
  }
  if (magic != firmware::kParameterMagic) {
    return parameters::to_valid_firmware(parameters::read_parameter_file(path), path);
  }
  firmware::ParameterSet p{};
  if (bytes.size() != sizeof(p)) {
    throw std::runtime_error(fmt::format("{}: a binary parameter set has {} bytes, not {}", path,
                                         sizeof(p), bytes.size()));
  }
  std::memcpy(&p, bytes.data(), sizeof(p));
  if (const auto v = firmware::validate(p); !v.ok()) {
    throw std::runtime_error(
        fmt::format("{}: the firmware rejects the set: {}", path, parameters::describe(v)));
  }
  return p;
}

int run(const ControllerOptions& o) {
  return report_errors("controller", [&] {
    if (const auto e = parameters::dac_settings_error(o.dac_bits, o.dac_full_scale, "--dac-bits",
                                                      "--dac-full-scale")) {
      throw std::runtime_error(*e);
    }
    const firmware::ParameterSet p = read_parameters(o.params);
    parameters::check_current_limit_fits_dac(p, o.dac_full_scale, o.params);
    const auto bus = can::open_bus(o.bus);
    can::ControllerNode node(*bus, p,
                             {static_cast<std::uint8_t>(o.node), o.dac_bits, o.dac_full_scale,
                              o.bridge_fault_after, o.serve});
    // A signal only asks the loop to stop: the statistics are printed outside the handler.
    std::signal(SIGINT, request_stop);
    std::signal(SIGTERM, request_stop);
    std::cerr << fmt::format(
        "slimo controller: node {} on {}, parameter set CRC 0x{:08X}, serving {}\n", o.node, o.bus,
        p.crc, o.serve ? "run after run (--serve)" : "one run");
    std::uint64_t announced = 0;  // runs opened so far
    while (stop_requested == 0 && !node.done()) {
      (void)node.poll(std::chrono::milliseconds(100));
      if (node.bridge().runs > announced && node.run_id() != 0) {
        announced = node.bridge().runs;
        std::cerr << fmt::format("slimo controller: serving run 0x{:08X}\n", node.run_id());
      }
    }
    print_statistics(node, *bus, node.done() ? "its run is over" : "signal");
    return 0;
  });
}

}  // namespace

void add_controller_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ControllerOptions>();
  CLI::App* cmd = app.add_subcommand(
      "controller", "run the firmware as a CAN node (with `slimo plant` on the same bus)");
  cmd->add_option("--bus", o->bus,
                  "udp:GROUP[:PORT] (python-can's udp_multicast), socketcan:IFACE, "
                  "slcan:tcp:HOST:PORT or slcan:PATH[@BAUD] (SLCAN over a serial stream)")
      ->required();
  cmd->add_option("--params", o->params, "the parameter set: TOML, or binary (slimo params)")
      ->required();
  cmd->add_option("--node", o->node, "node id (1..63)")
      ->check(CLI::Range(1, 63))
      ->capture_default_str();
  cmd->add_option("--dac-bits", o->dac_bits, "the board's DAC bits")->capture_default_str();
  cmd->add_option("--dac-full-scale", o->dac_full_scale, "w_1 at the largest DAC code")
      ->check(finite_number_check())
      ->capture_default_str();
  cmd->add_option("--bridge-fault-after", o->bridge_fault_after,
                  "a bench: fault after this many lost or repeated SIL samples in a row (0: off)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--serve", o->serve,
                "serve run after run, starting afresh for each (default: exit when the run "
                "served ends)");
  cmd->callback([o, &exit_code] { exit_code = run(*o); });
}

}  // namespace slimo::cli
