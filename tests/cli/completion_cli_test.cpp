// `slimo completion bash` (issue 16, 6): the script bash sources, tried the way bash calls it
// (COMP_WORDS, COMP_CWORD, then _slimo and its COMPREPLY) for commands, subcommands, flags and
// flag values.
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

namespace fs = std::filesystem;
using testing::run_command;
using testing::run_slimo;

const fs::path kDir = fs::path(SLIMO_TEST_OUTPUT_DIR) / "completion";

fs::path script(const std::string& tag) {
  fs::create_directories(kDir);
  const fs::path path = kDir / ("slimo_" + tag + ".bash");
  const auto r = run_slimo("completion bash");
  EXPECT_EQ(r.status, 0) << r.err;
  std::ofstream(path) << r.out;
  return path;
}

// What bash offers for `line` (the words typed, the last one being completed; a line that
// ends with a space completes an empty word), run in kDir.
std::set<std::string> offered(const std::string& line) {
  static int calls = 0;  // ctest runs the tests in parallel: every call has its own files
  const std::string tag = std::to_string(getpid()) + "_" + std::to_string(++calls);
  const fs::path source = script(tag);  // makes kDir: the call is written into it next
  const fs::path call = kDir / ("call_" + tag + ".bash");
  std::ofstream(call) << "source '" << source.string() << "'\nCOMP_WORDS=(" << line
                      << (line.ends_with(' ') ? "''" : "")
                      << ")\nCOMP_CWORD=$((${#COMP_WORDS[@]} - 1))\n_slimo\n"
                      << "printf '%s\\n' \"${COMPREPLY[@]}\"\n";
  const auto r = run_command("cd '" + kDir.string() + "' && bash '" + call.string() + "'");
  EXPECT_EQ(r.status, 0) << line << ": " << r.err;
  std::set<std::string> words;
  std::istringstream in(r.out);
  for (std::string w; std::getline(in, w);) {
    if (!w.empty()) {
      words.insert(w);
    }
  }
  return words;
}

using Words = std::set<std::string>;

// The commands `slimo --help` lists, each one an indented word under "Subcommands:".
Words help_commands() {
  std::istringstream in(run_slimo("--help").out);
  Words names;
  bool listing = false;
  for (std::string line; std::getline(in, line);) {
    if (line.starts_with("Subcommands:")) {
      listing = true;
    } else if (listing && line.starts_with("  ")) {
      names.insert(line.substr(2, line.find(' ', 2) - 2));
    } else if (listing && !line.empty()) {
      listing = false;
    }
  }
  return names;
}

TEST(CompletionCli, OffersEveryCommandOfTheHelp) {
  const Words commands = help_commands();
  ASSERT_GE(commands.size(), 10U);
  EXPECT_EQ(offered("slimo "), commands);
  EXPECT_EQ(offered("slimo si"), (Words{"sil"}));
  EXPECT_EQ(offered("slimo -"), (Words{"--help", "-h", "--version"}));
}

TEST(CompletionCli, OffersTheFlagsAndSubcommandsOfTheCommandTyped) {
  EXPECT_EQ(offered("slimo sil --dur"), (Words{"--duration"}));
  EXPECT_EQ(offered("slimo design --params-"), (Words{"--params-out"}));
  EXPECT_EQ(offered("slimo can s"), (Words{"state"}));
  EXPECT_EQ(offered("slimo can up --bit"), (Words{"--bitrate"}));
  // A flag of another command is not offered.
  EXPECT_EQ(offered("slimo design --dur"), Words{});
}

TEST(CompletionCli, AFlagsValueIsAFileNameAndIsSkipped) {
  fs::create_directories(kDir);
  std::ofstream(kDir / "two_axis.toml") << "\n";
  EXPECT_EQ(offered("slimo sil --plant two_"), (Words{"two_axis.toml"}));
  // `design` here is --plant's value, not the command: sil's flags are still offered.
  EXPECT_EQ(offered("slimo sil --plant design --dur"), (Words{"--duration"}));
  EXPECT_EQ(offered("slimo decode two_"), (Words{"two_axis.toml"}));  // a command's file
}

TEST(CompletionCli, TheScriptIsBashAndOtherShellsAreRefused) {
  const auto syntax = run_command("bash -n '" + script("syntax").string() + "'");
  EXPECT_EQ(syntax.status, 0) << syntax.err;
  const auto zsh = run_slimo("completion zsh");
  EXPECT_EQ(zsh.status, 2);
  EXPECT_EQ(zsh.err,
            "slimo completion: error: no completion for the shell 'zsh': slimo writes one for "
            "bash only\n");
}

}  // namespace
}  // namespace slimo
