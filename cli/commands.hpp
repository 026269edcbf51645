// The table of slimo's commands, in the order of the help: main builds the one named on the
// line (or all of them), `slimo completion` walks all of them.
#pragma once

#include <span>
#include <string_view>

#include <CLI/CLI.hpp>

namespace slimo::cli {

using AddCommand = void (*)(CLI::App& app, int& exit_code);

struct Command {
  std::string_view name;
  AddCommand add;
};

[[nodiscard]] std::span<const Command> commands();

// The command named `name`, or null.
[[nodiscard]] const Command* find_command(std::string_view name);

// Every command added to `app` (for the listing, a typo's error and the completion script).
void add_all_commands(CLI::App& app, int& exit_code);

}  // namespace slimo::cli
