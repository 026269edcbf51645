// Child processes of slimo for the tests that watch a run from outside (two processes on a
// bus, a peer killed while it serves): start one, wait for its exit or for a text in its
// stderr, find its own children.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "tests/support/run_slimo.hpp"

namespace slimo::testing {

// Starts slimo with these arguments, its stderr to err_file (if given), its stdout to out_file
// (if given; else discarded).
inline pid_t spawn(const std::vector<std::string>& args, const std::filesystem::path& err_file = {},
                   const std::filesystem::path& out_file = {}) {
  std::vector<char*> argv{const_cast<char*>(SLIMO_BINARY)};
  for (const auto& a : args) {
    argv.push_back(const_cast<char*>(a.c_str()));
  }
  argv.push_back(nullptr);
  std::error_code ignored;
  std::filesystem::remove(err_file, ignored);  // an earlier run's text would be read as this one's
  const pid_t pid = fork();
  if (pid == 0) {
    if (!err_file.empty()) {
      (void)freopen(err_file.c_str(), "w", stderr);
    }
    (void)freopen(out_file.empty() ? "/dev/null" : out_file.c_str(), "w", stdout);
    execv(SLIMO_BINARY, argv.data());
    _exit(127);
  }
  return pid;
}

// Waits up to `seconds` for the process (our child) to exit: its status, -1 if it did not
// exit normally, -2 if it still runs.
inline int wait_exit(pid_t pid, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > end) {
      return -2;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A process that runs (a zombie, its parent gone, runs no more).
inline bool running(pid_t pid) {
  std::ifstream stat(fmt::format("/proc/{}/stat", pid));
  std::string line;
  if (!std::getline(stat, line)) {
    return false;
  }
  const auto state = line.find(") ");
  return state != std::string::npos && line[state + 2] != 'Z';
}

// Waits up to `seconds` for `text` in the file (a process's stderr).
inline bool await_text(const std::filesystem::path& file, const std::string& text, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (slurp(file).find(text) == std::string::npos) {
    if (std::chrono::steady_clock::now() > end) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

// The children of a process (/proc/PID/task/PID/children), once it has one.
inline pid_t await_child(pid_t pid, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    std::ifstream children(fmt::format("/proc/{}/task/{}/children", pid, pid));
    pid_t child = 0;
    if (children >> child) {
      return child;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return -1;
}

}  // namespace slimo::testing
