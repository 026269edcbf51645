// Runs the real build/bin/slimo (or another command), capturing its exit status, stdout and
// stderr.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace slimo::testing {

struct CommandRun {
  int status = -1;
  std::string out, err;
  [[nodiscard]] nlohmann::json json() const { return nlohmann::json::parse(out); }
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Runs a shell command; status 127 means the shell did not find the program.
inline CommandRun run_command(const std::string& command_line) {
  // ctest runs tests in parallel: every call gets its own output files.
  static int call = 0;
  const std::string tag = std::to_string(getpid()) + "_" + std::to_string(++call);
  const std::filesystem::path dir = SLIMO_TEST_OUTPUT_DIR;
  const auto out = dir / ("run_stdout_" + tag + ".txt");
  const auto err = dir / ("run_stderr_" + tag + ".txt");
  const std::string command = command_line + " >" + out.string() + " 2>" + err.string();
  const int raw = std::system(command.c_str());
  CommandRun r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

inline CommandRun run_slimo(const std::string& args) {
  return run_command(std::string(SLIMO_BINARY) + " " + args);
}

}  // namespace slimo::testing
