// The child's side of fork/exec for the processes a run starts (the controller of a
// two-process SIL, QEMU of a PIL run): replaces the process with the program, found on PATH
// when the name has no slash; exits 127 (as a shell does) when it cannot be run.
//
// The child never outlives the process that started it, however that one ends (SIGKILL
// too): the kernel sends it SIGTERM when its parent dies (PR_SET_PDEATHSIG, kept across
// exec), and a parent that died before the request is seen in getppid().
#pragma once

#include <sys/prctl.h>
#include <sys/types.h>
#include <unistd.h>

#include <csignal>
#include <string>
#include <vector>

namespace slimo::sil {

// parent: the pid of the process that forked (getpid() before fork()).
[[noreturn]] inline void exec_program(const std::vector<std::string>& args, pid_t parent) {
  if (::prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || ::getppid() != parent) {
    ::_exit(127);
  }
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
