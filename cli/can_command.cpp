#include "cli/can_command.hpp"

#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "can/dbc_writer.hpp"
#include "can/protocol_catalog.hpp"
#include "can/protocol_source.hpp"
#include "can/socketcan_netlink.hpp"
#include "cli/command_errors.hpp"
#include "firmware/protocol/protocol_definition.hpp"

namespace slimo::cli {

namespace {

// slimo can up|down|state IFACE: the SocketCAN interface through libsocketcan.
void add_interface_commands(CLI::App& can, int& exit_code) {
  struct Options {
    std::string name;
    std::optional<std::uint32_t> bitrate;
    std::optional<std::uint32_t> restart_ms;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* up = can.add_subcommand("up", "configure and start a SocketCAN interface");
  up->add_option("interface", o->name, "e.g. can0")->required();
  up->add_option("--bitrate", o->bitrate,
                 "bit/s (a controller only; the interface is stopped first)");
  up->add_option("--restart-ms", o->restart_ms, "automatic restart after bus-off, 0 = off");
  up->callback([o, &exit_code] {
    exit_code = report_errors("can up", [&] {
      can::interface_up(o->name, {o->bitrate, o->restart_ms});
      return 0;
    });
  });

  CLI::App* down = can.add_subcommand("down", "stop a SocketCAN interface");
  down->add_option("interface", o->name, "e.g. can0")->required();
  down->callback([o, &exit_code] {
    exit_code = report_errors("can down", [&] {
      can::interface_down(o->name);
      return 0;
    });
  });

  CLI::App* state = can.add_subcommand(
      "state", "a SocketCAN interface's controller state, error counters and statistics");
  state->add_option("interface", o->name, "e.g. can0")->required();
  state->add_flag("--json", o->json, "as JSON");
  state->callback([o, &exit_code] {
    exit_code = report_errors("can state", [&] {
      const can::InterfaceStatus s = can::interface_status(o->name);
      std::cout << (o->json ? can::status_json(s).dump(2) + "\n" : can::status_text(s));
      return 0;
    });
  });
}

}  // namespace

void add_can_command(CLI::App& app, int& exit_code) {
  CLI::App* can = app.add_subcommand(
      "can", "CAN tools: the DBC, the generated tables, SocketCAN interfaces (up, down, state)");
  can->require_subcommand(1);

  struct DbcOptions {
    int node = 1;
    bool sil_bridge = false;
  };
  auto d = std::make_shared<DbcOptions>();
  CLI::App* dbc = can->add_subcommand("dbc", "print the protocol as a DBC file");
  dbc->add_option("--node", d->node, "the drive's node id (1..63)")
      ->check(CLI::Range(1, static_cast<int>(firmware::protocol::kMaxNodeId)))
      ->capture_default_str();
  dbc->add_flag(
      "--sil-bridge", d->sil_bridge,
      "the SIL bridge's messages (sil_bridge.dbc) instead of the host <-> drive protocol");
  dbc->callback([d, &exit_code] {
    exit_code = report_errors("can dbc", [&] {
      const can::ProtocolSource& p =
          d->sil_bridge ? can::sil_bridge_protocol() : can::drive_protocol();
      std::cout << can::dbc_text(p, static_cast<std::uint8_t>(d->node));
      return 0;
    });
  });

  auto source = std::make_shared<std::string>();
  CLI::App* tables = can->add_subcommand(
      "tables", "print the firmware tables generated from the protocol definition");
  tables
      ->add_option("file", *source,
                   "the definition (firmware/protocol/protocol.toml or sil_bridge.toml)")
      ->required();
  tables->callback([source, &exit_code] {
    exit_code = report_errors("can tables", [&] {
      std::cout << can::generate_tables_header(can::read_protocol(*source));
      return 0;
    });
  });
  add_interface_commands(*can, exit_code);
}

}  // namespace slimo::cli
