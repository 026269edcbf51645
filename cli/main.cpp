// slimo: hybrid sliding-mode position control (U. Benz, EPFL thesis 862, 1990).
#include <iostream>

#include <CLI/CLI.hpp>

#include "cli/can_command.hpp"
#include "cli/controller_command.hpp"
#include "cli/design_command.hpp"
#include "cli/params_command.hpp"
#include "cli/replay_command.hpp"
#include "cli/sil_command.hpp"
#include "cli/sweep_command.hpp"

int main(int argc, char** argv) try {
  CLI::App app{"slimo - hybrid sliding-mode motor-drive controller: design, SIL, CAN tools"};
  app.require_subcommand(1);
  int exit_code = 0;
  slimo::cli::add_design_command(app, exit_code);
  slimo::cli::add_params_command(app, exit_code);
  slimo::cli::add_sil_command(app, exit_code);
  slimo::cli::add_sweep_command(app, exit_code);
  slimo::cli::add_can_command(app, exit_code);
  slimo::cli::add_replay_command(app, exit_code);
  slimo::cli::add_controller_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "slimo: error: " << e.what() << "\n";
    return 2;
  }
  return exit_code;
} catch (const std::bad_alloc&) {
  std::cerr << "slimo: error: out of memory; shorten the run or the file\n";
  return 2;
} catch (const std::exception& e) {
  std::cerr << "slimo: error: " << e.what() << "\n";
  return 2;
}
