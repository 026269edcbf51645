// Every command fails the same way: one line "slimo NAME: error: reason" on stderr and exit
// status 2, whatever the exception (a bad flag value, file, design or bus).
#pragma once

#include <exception>
#include <iostream>
#include <new>
#include <string_view>

namespace slimo::cli {

// The exit statuses of every command (README "Exit status").
enum ExitStatus : int {
  kExitOk = 0,          // done; a run settled or was short on purpose (not_settled)
  kExitDivergence = 1,  // replay --check: the firmware's answers differ from the log
  kExitBadInput = 2,    // a bad flag, file, design or bus; a failed write
  kExitRunFailed = 3,   // a run that faulted or was aborted
};

// Runs body (returning the exit status) and turns an exception into that line and 2.
template <typename Body>
int report_errors(std::string_view command, Body&& body) {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    std::cerr << "slimo " << command
              << ": error: out of memory: the run or the file is larger than this machine "
                 "holds; shorten it (--duration, the grid, the file)\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "slimo " << command << ": error: " << e.what() << "\n";
    return kExitBadInput;
  }
}

}  // namespace slimo::cli
