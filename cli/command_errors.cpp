#include "cli/command_errors.hpp"

#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

namespace slimo::cli {

namespace {

bool failures_as_json = false;  // set once by main, before any command runs

}  // namespace

std::string_view exit_class(ExitStatus status) {
  switch (status) {
    case kExitOk:
      return "ok";
    case kExitDivergence:
      return "mismatch";
    case kExitBadInput:
      return "bad_input";
    case kExitRunFailed:
      return "run_failed";
    case kExitNotSettled:
      return "not_settled";
    case kExitNotIdentified:
      return "not_identified";
  }
  return "unknown";
}

void report_failures_as_json(bool json) {
  failures_as_json = json;
}

void report_failure(std::string_view command, ExitStatus status, std::string_view message) {
  if (failures_as_json) {
    const nlohmann::json j = {
        {"command", command.empty() ? nlohmann::json(nullptr) : nlohmann::json(command)},
        {"exit_status", static_cast<int>(status)},
        {"class", exit_class(status)},
        {"message", message}};
    // A message holds what the user typed: replace bytes that are not UTF-8, never throw here.
    std::cerr << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return;
  }
  std::string line = "slimo";
  if (!command.empty()) {
    line.append(" ").append(command);
  }
  line.append(status == kExitBadInput ? ": error: " : ": ").append(message).append("\n");
  std::cerr << line;
}

}  // namespace slimo::cli
