#include "cli/commands.hpp"

#include <array>

#include "cli/campaign_command.hpp"
#include "cli/can_command.hpp"
#include "cli/commission_command.hpp"
#include "cli/completion_command.hpp"
#include "cli/controller_command.hpp"
#include "cli/decode_command.hpp"
#include "cli/design_command.hpp"
#include "cli/identify_command.hpp"
#include "cli/monitor_command.hpp"
#include "cli/params_command.hpp"
#include "cli/replay_command.hpp"
#include "cli/sil_command.hpp"
#include "cli/sweep_command.hpp"

namespace slimo::cli {

namespace {

constexpr std::array kCommands{
    Command{"design", add_design_command},
    Command{"params", add_params_command},
    Command{"sil", add_sil_command},
    Command{"plant", add_plant_command},
    Command{"pil", add_pil_command},
    Command{"sweep", add_sweep_command},
    Command{"campaign", add_campaign_command},
    Command{"identify", add_identify_command},
    Command{"commission", add_commission_command},
    Command{"can", add_can_command},
    Command{"replay", add_replay_command},
    Command{"decode", add_decode_command},
    Command{"monitor", add_monitor_command},
    Command{"controller", add_controller_command},
    Command{"completion", add_completion_command},
};

}  // namespace

std::span<const Command> commands() {
  return kCommands;
}

const Command* find_command(std::string_view name) {
  for (const Command& c : kCommands) {
    if (c.name == name) {
      return &c;
    }
  }
  return nullptr;
}

void add_all_commands(CLI::App& app, int& exit_code) {
  for (const Command& c : kCommands) {
    c.add(app, exit_code);
  }
}

}  // namespace slimo::cli
