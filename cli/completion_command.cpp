#include "cli/completion_command.hpp"
#include "cli/command_errors.hpp"

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli/commands.hpp"

namespace slimo::cli {

namespace {

// The words bash offers at one place of the command line: after `slimo`, after `slimo can`…
struct CompletionWords {
  std::string path;                                     // "" for slimo itself, "sil", "can up"
  std::vector<std::string> subcommands, flags, valued;  // valued: flags that take a value
};

std::string joined(const std::vector<std::string>& words) {
  return fmt::format("{}", fmt::join(words, " "));
}

void collect(const CLI::App& app, const std::string& path, std::vector<CompletionWords>& out) {
  CompletionWords w{path, {}, {}, {}};
  const auto subcommands = app.get_subcommands([](const CLI::App*) { return true; });
  for (const CLI::App* sub : subcommands) {
    w.subcommands.push_back(sub->get_name());
  }
  for (const CLI::Option* o : app.get_options()) {
    std::vector<std::string> names;
    for (const auto& n : o->get_lnames()) {
      names.push_back("--" + n);
    }
    for (const auto& n : o->get_snames()) {
      names.push_back("-" + n);
    }
    w.flags.insert(w.flags.end(), names.begin(), names.end());
    if (o->get_expected_max() != 0) {  // CLI11 expects no value of a flag
      w.valued.insert(w.valued.end(), names.begin(), names.end());
    }
  }
  out.push_back(w);
  for (const CLI::App* sub : subcommands) {
    collect(*sub, path.empty() ? sub->get_name() : path + " " + sub->get_name(), out);
  }
}

// The script: _slimo_words PATH sets the words of a place; _slimo walks the words typed so
// far to find the place (skipping the values of flags), then offers a flag, a subcommand, or
// a file name (a flag's value, a command's file argument).
std::string bash_script(const std::vector<CompletionWords>& places) {
  std::string cases;
  for (const auto& p : places) {
    cases += fmt::format("    \"{}\") subs=\"{}\" flags=\"{}\" valued=\"{}\" ;;\n", p.path,
                         joined(p.subcommands), joined(p.flags), joined(p.valued));
  }
  return fmt::format(R"(# bash completion for slimo, made by `slimo completion bash`:
#   source <(slimo completion bash)
# or save it as /etc/bash_completion.d/slimo (or ~/.local/share/bash-completion/completions/slimo).
_slimo_words() {{
  case "$1" in
{}    *) subs="" flags="" valued="" ;;
  esac
}}

_slimo() {{
  local cur=${{COMP_WORDS[COMP_CWORD]}} prev=${{COMP_WORDS[COMP_CWORD-1]}}
  local path="" subs flags valued word skip="" i
  for ((i = 1; i < COMP_CWORD; i++)); do
    word=${{COMP_WORDS[i]}}
    _slimo_words "$path"
    if [[ -n $skip ]]; then
      skip=""
    elif [[ " $valued " == *" $word "* ]]; then
      skip=1
    elif [[ $word != -* && " $subs " == *" $word "* ]]; then
      path=${{path:+$path }}$word
    fi
  done
  _slimo_words "$path"
  if [[ $COMP_CWORD -gt 1 && -z $skip && " $valued " == *" $prev "* ]]; then
    COMPREPLY=($(compgen -f -- "$cur"))
  elif [[ $cur == -* ]]; then
    COMPREPLY=($(compgen -W "$flags" -- "$cur"))
  elif [[ -n $subs ]]; then
    COMPREPLY=($(compgen -W "$subs" -- "$cur"))
  else
    COMPREPLY=($(compgen -f -- "$cur"))
  fi
}}
complete -o filenames -F _slimo slimo
)",
                     cases);
}

}  // namespace

void add_completion_command(CLI::App& app, int& exit_code) {
  auto shell = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "completion", "print a completion script for a shell: source <(slimo completion bash)");
  cmd->add_option("SHELL", *shell, "the shell: bash")->required();
  cmd->callback([shell, &exit_code] {
    exit_code = report_errors("completion", [&] {
      if (*shell != "bash") {
        throw std::invalid_argument(fmt::format(
            "no completion for the shell '{}': slimo writes one for bash only", *shell));
      }
      // The script covers every command, so it is made from a tool that has all of them.
      CLI::App all{"slimo"};
      all.set_version_flag("--version", "");
      int ignored = 0;
      add_all_commands(all, ignored);
      std::vector<CompletionWords> places;
      collect(all, "", places);
      std::cout << bash_script(places);
      return 0;
    });
  });
}

}  // namespace slimo::cli
