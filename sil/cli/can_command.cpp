#include "sil/cli/can_command.hpp"

#include <iostream>
#include <memory>
#include <string>

#include "firmware/protocol/protocol_definition.hpp"
#include "sil/can/dbc_writer.hpp"
#include "sil/can/protocol_source.hpp"
#include "sil/cli/command_errors.hpp"

namespace slimo::cli {

void add_can_command(CLI::App& app, int& exit_code) {
  CLI::App* can = app.add_subcommand("can", "CAN protocol tools: the DBC, the generated tables");
  can->require_subcommand(1);

  auto node = std::make_shared<int>(1);
  CLI::App* dbc = can->add_subcommand("dbc", "print the protocol as a DBC file");
  dbc->add_option("--node", *node, "the drive's node id (1..63)")
      ->check(CLI::Range(1, static_cast<int>(firmware::protocol::kMaxNodeId)))
      ->capture_default_str();
  dbc->callback([node, &exit_code] {
    exit_code = report_errors("can dbc", [&] {
      std::cout << can::dbc_text(static_cast<std::uint8_t>(*node));
      return 0;
    });
  });

  auto source = std::make_shared<std::string>();
  CLI::App* tables = can->add_subcommand(
      "tables", "print the firmware tables generated from the protocol definition");
  tables->add_option("file", *source, "the definition (firmware/protocol/protocol.toml)")
      ->required();
  tables->callback([source, &exit_code] {
    exit_code = report_errors("can tables", [&] {
      std::cout << can::generate_tables_header(can::read_protocol(*source));
      return 0;
    });
  });
}

}  // namespace slimo::cli
