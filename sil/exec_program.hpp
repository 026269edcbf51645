// The child's side of fork/exec for the processes a run starts (the controller of a
// two-process SIL, QEMU of a PIL run): replaces the process with the program, found on PATH
// when the name has no slash; exits 127 (as a shell does) when it cannot be run.
#pragma once

#include <unistd.h>

#include <string>
#include <vector>

namespace slimo::sil {

[[noreturn]] inline void exec_program(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (const auto& a : args) {
    argv.push_back(const_cast<char*>(a.c_str()));
  }
  argv.push_back(nullptr);
  ::execvp(argv[0], argv.data());
  ::_exit(127);
}

}  // namespace slimo::sil
