#include "cli/controller_command.hpp"
#include "cli/command_errors.hpp"
#include "cli/numbers.hpp"

#include <csignal>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>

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
};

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
        fmt::format("{}: the firmware rejects the set: field {}", path, name_of(v.field)));
  }
  return p;
}

int run(const ControllerOptions& o) {
  return report_errors("controller", [&] {
    const firmware::ParameterSet p = read_parameters(o.params);
    const auto bus = can::open_bus(o.bus);
    can::ControllerNode node(
        *bus, p,
        {static_cast<std::uint8_t>(o.node), o.dac_bits, o.dac_full_scale, o.bridge_fault_after});
    std::signal(SIGINT, request_stop);
    std::signal(SIGTERM, request_stop);
    std::cerr << fmt::format("slimo controller: node {} on {}, parameter set CRC 0x{:08X}\n",
                             o.node, o.bus, p.crc);
    while (stop_requested == 0) {
      (void)node.poll(std::chrono::milliseconds(100));
    }
    std::cerr << fmt::format(
        "slimo controller: stopped after {} samples ({} repeated, {} lost, {} late), {} frames "
        "refused\n",
        node.bridge().samples, node.bridge().repeated, node.bridge().lost, node.bridge().reordered,
        node.rejected().total());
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
  cmd->callback([o, &exit_code] { exit_code = run(*o); });
}

}  // namespace slimo::cli
