// slimo: hybrid sliding-mode position control (U. Benz, EPFL thesis 862, 1990).
#include <iostream>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "cli/command_errors.hpp"
#include "cli/commands.hpp"
#include "cli/version.hpp"

namespace {

using slimo::cli::Command;
using slimo::cli::commands;

std::string command_names() {
  std::string names;
  for (const Command& c : commands()) {
    names.append(names.empty() ? "" : ", ").append(c.name);
  }
  return names;
}

// What is wrong with a line that names no command, or "" when it asks for help or the version
// (CLI11 would say only "A subcommand is required").
std::string missing_command(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view word = argv[i];
    if (word == "--help" || word == "-h" || word == "--help-all" || word == "--version") {
      return "";
    }
  }
  if (argc > 1 && !std::string_view(argv[1]).starts_with('-')) {
    return "unknown command '" + std::string(argv[1]) + "': the commands are " + command_names();
  }
  return "name a command (slimo --help lists them): " + command_names();
}

// The command named first on the line gets its flags, and it alone: a run does not build the
// other commands' hundreds of options (start-up is a process's first cost in a campaign).
// Without a command name first (--help, a typo) every command is there, for the listing and
// the error.
void add_commands(CLI::App& app, int& exit_code, const Command* named) {
  if (named != nullptr) {
    named->add(app, exit_code);
    return;
  }
  slimo::cli::add_all_commands(app, exit_code);
}

// A command asked for JSON reports its failures as JSON too, parse errors included: the flag
// is looked for before the line is parsed.
bool json_asked(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::string_view(argv[i]) == "--json") {
      return true;
    }
  }
  return false;
}

// Every command's result goes to standard output: one that could not be written there (a
// full disk) is a failure with its reason, never an exit status 0 with nothing written.
int with_output_written(std::string_view command, int exit_code) {
  std::cout.flush();
  if (!std::cout) {
    slimo::cli::report_failure(command, slimo::cli::kExitBadInput,
                               "cannot write the output to standard output (a full disk?)");
    return exit_code != 0 ? exit_code : slimo::cli::kExitBadInput;
  }
  return exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  using slimo::cli::kExitBadInput;
  using slimo::cli::report_failure;
  slimo::cli::report_failures_as_json(json_asked(argc, argv));
  const Command* named = slimo::cli::find_command(argc > 1 ? argv[1] : "");
  const std::string_view command = named != nullptr ? named->name : "";
  try {
    CLI::App app{"slimo - hybrid sliding-mode motor-drive controller: design, SIL, CAN tools"};
    app.require_subcommand(1);
    app.set_version_flag("--version", slimo::cli::version_text(),
                         "print the version, the git revision and the build, and exit");
    app.footer(slimo::cli::kExitStatusHelp);
    if (named == nullptr) {
      if (const std::string wrong = missing_command(argc, argv); !wrong.empty()) {
        report_failure("", kExitBadInput, wrong);
        return kExitBadInput;
      }
    }
    int exit_code = 0;
    add_commands(app, exit_code, named);
    try {
      app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
      return with_output_written(command, app.exit(e));
    } catch (const CLI::CallForAllHelp& e) {
      return with_output_written(command, app.exit(e));
    } catch (const CLI::CallForVersion& e) {
      return with_output_written(command, app.exit(e));
    } catch (const CLI::ParseError& e) {
      report_failure(command, kExitBadInput, e.what());
      return kExitBadInput;
    }
    return with_output_written(command, exit_code);
  } catch (const std::bad_alloc&) {
    report_failure(command, kExitBadInput, "out of memory; shorten the run or the file");
    return kExitBadInput;
  } catch (const std::exception& e) {
    report_failure(command, kExitBadInput, e.what());
    return kExitBadInput;
  }
}
