// Every command fails the same way: one line on stderr and an exit status by class, whatever
// the exception (a bad flag value, file, design or bus). The line is "slimo NAME: error:
// reason", or, when --json is on the command line, one JSON object (README "Exit status").
#pragma once

#include <exception>
#include <new>
#include <string_view>

namespace slimo::cli {

// The exit statuses of every command, one per class of outcome (README "Exit status").
enum ExitStatus : int {
  kExitOk = 0,          // done; a run settled or was short on purpose (not_settled)
  kExitDivergence = 1,  // the input disagrees with its reference: replay --check, decode, monitor
  kExitBadInput = 2,    // a bad flag, file, design or bus; a failed write
  kExitRunFailed = 3,   // a run that faulted or was aborted
  kExitNotSettled = 4,  // with --require-settled: a run that did not settle
  kExitNotIdentified = 5,  // identify: the experiment's data do not determine the plant
};

// The class's name in a JSON report: "mismatch", "bad_input", "run_failed", "not_settled",
// "not_identified" ("ok" for 0).
[[nodiscard]] std::string_view exit_class(ExitStatus status);

// The classes, for `slimo --help`.
inline constexpr const char* kExitStatusHelp =
    "Exit status, by class, for every command: 0 done (a run that settled, or not_settled); 1 "
    "a mismatch (commission: the measured step differs from the prediction; replay --check: "
    "the firmware's answers differ from the log; decode: frames no definition has; monitor: no "
    "frame of the drive came); 2 bad input (a flag, file, design or bus) or a failed write; 3 "
    "a run that faulted or was aborted; 4 a run that did not settle, when --require-settled "
    "asks it to; 5 an identification the experiment's data do not determine (identify, "
    "commission). With --json a failure is one JSON object on stderr: "
    "{\"command\", \"exit_status\", \"class\", \"message\"}.";

// Whether failures are reported as JSON: main decides it once, from the command line.
void report_failures_as_json(bool json);

// Reports a failure of `command` (empty: before a command was known) on stderr. Text: "slimo
// COMMAND: error: MESSAGE" for bad input, "slimo COMMAND: MESSAGE" for a verdict (a run that
// failed). JSON: {"command", "exit_status", "class", "message"} on one line.
void report_failure(std::string_view command, ExitStatus status, std::string_view message);

// Runs body (returning the exit status) and reports an exception as bad input.
template <typename Body>
int report_errors(std::string_view command, Body&& body) {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    report_failure(command, kExitBadInput,
                   "out of memory: the run or the file is larger than this machine holds; "
                   "shorten it (--duration, the grid, the file)");
    return kExitBadInput;
  } catch (const std::exception& e) {
    report_failure(command, kExitBadInput, e.what());
    return kExitBadInput;
  }
}

}  // namespace slimo::cli
