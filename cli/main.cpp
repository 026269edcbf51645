// slimo: hybrid sliding-mode position control (U. Benz, EPFL thesis 862, 1990).
#include <array>
#include <iostream>
#include <string_view>

#include <CLI/CLI.hpp>

#include "cli/can_command.hpp"
#include "cli/controller_command.hpp"
#include "cli/design_command.hpp"
#include "cli/params_command.hpp"
#include "cli/replay_command.hpp"
#include "cli/sil_command.hpp"
#include "cli/sweep_command.hpp"
#include "cli/version.hpp"

namespace {

using AddCommand = void (*)(CLI::App&, int&);

struct Command {
  std::string_view name;
  AddCommand add;
};

// Every command, in the order of the help.
constexpr std::array kCommands{
    Command{"design", slimo::cli::add_design_command},
    Command{"params", slimo::cli::add_params_command},
    Command{"sil", slimo::cli::add_sil_command},
    Command{"plant", slimo::cli::add_plant_command},
    Command{"pil", slimo::cli::add_pil_command},
    Command{"sweep", slimo::cli::add_sweep_command},
    Command{"can", slimo::cli::add_can_command},
    Command{"replay", slimo::cli::add_replay_command},
    Command{"controller", slimo::cli::add_controller_command},
};

// The command named first on the line gets its flags, and it alone: a run does not build the
// other commands' hundreds of options (start-up is a process's first cost in a campaign).
// Without a command name first (--help, a typo) every command is there, for the listing and
// the error.
void add_commands(CLI::App& app, int& exit_code, int argc, char** argv) {
  const std::string_view first = argc > 1 ? argv[1] : "";
  for (const Command& c : kCommands) {
    if (c.name == first) {
      c.add(app, exit_code);
      return;
    }
  }
  for (const Command& c : kCommands) {
    c.add(app, exit_code);
  }
}

// Every command's result goes to standard output: one that could not be written there (a
// full disk) is a failure with its reason, never an exit status 0 with nothing written.
int with_output_written(int exit_code) {
  std::cout.flush();
  if (!std::cout) {
    std::cerr << "slimo: error: cannot write the output to standard output (a full disk?)\n";
    return exit_code != 0 ? exit_code : 2;
  }
  return exit_code;
}

}  // namespace

int main(int argc, char** argv) try {
  CLI::App app{"slimo - hybrid sliding-mode motor-drive controller: design, SIL, CAN tools"};
  app.require_subcommand(1);
  app.set_version_flag("--version", slimo::cli::version_text(),
                       "print the version, the git revision and the build, and exit");
  int exit_code = 0;
  add_commands(app, exit_code, argc, argv);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return with_output_written(app.exit(e));
  } catch (const CLI::CallForAllHelp& e) {
    return with_output_written(app.exit(e));
  } catch (const CLI::CallForVersion& e) {
    return with_output_written(app.exit(e));
  } catch (const CLI::ParseError& e) {
    std::cerr << "slimo: error: " << e.what() << "\n";
    return 2;
  }
  return with_output_written(exit_code);
} catch (const std::bad_alloc&) {
  std::cerr << "slimo: error: out of memory; shorten the run or the file\n";
  return 2;
} catch (const std::exception& e) {
  std::cerr << "slimo: error: " << e.what() << "\n";
  return 2;
}
