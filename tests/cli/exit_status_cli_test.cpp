// Exit statuses by class and failures as JSON (issue 16, 6): every command reports a failure
// in one line on stderr; with --json that line is one JSON object a program can read,
// parse errors and failed runs included.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

using testing::run_command;
using testing::run_slimo;

// The one line on stderr, as JSON (fails the test when it is not exactly one JSON line).
nlohmann::json failure_of(const testing::CommandRun& r) {
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  return nlohmann::json::parse(r.err);
}

void expect_failure(const std::string& args, int status, const char* command, const char* kind,
                    const std::string& message) {
  const auto r = run_slimo(args);
  EXPECT_EQ(r.status, status) << args << ": " << r.err;
  const auto j = failure_of(r);
  if (command == nullptr) {
    EXPECT_TRUE(j["command"].is_null()) << j;
  } else {
    EXPECT_EQ(j["command"], command) << j;
  }
  EXPECT_EQ(j["exit_status"], status) << j;
  EXPECT_EQ(j["class"], kind) << j;
  EXPECT_NE(j["message"].get<std::string>().find(message), std::string::npos) << j;
}

TEST(ExitStatusCli, WithJsonAFailureIsOneJsonObjectOnStderr) {
  // A flag's value refused while parsing, an unknown flag, a bad file inside the command.
  expect_failure("sil --duration abc --json", 2, "sil", "bad_input",
                 "--duration: 'abc' is not a finite number");
  expect_failure("design --json --bogus", 2, "design", "bad_input",
                 "The following argument was not expected: --bogus");
  expect_failure("sil --json --params /nonexistent/set.toml", 2, "sil", "bad_input",
                 "/nonexistent/set.toml");
  expect_failure("sweep --json --vary T_L=1:0:1 --out x.csv", 2, "sweep", "bad_input",
                 "--vary T_L: LO = 1 is above HI = 0");
  expect_failure("frobnicate --json", 2, nullptr, "bad_input",
                 "unknown command 'frobnicate': the commands are design, params, sil, plant");
  expect_failure("--json", 2, nullptr, "bad_input",
                 "name a command (slimo --help lists them): design, params, sil, plant");
}

TEST(ExitStatusCli, WithJsonAFailedRunSaysSoAsJsonBesideItsResult) {
  // A hysteresis band a millionth of the bench's: the run is aborted for chattering.
  const auto r = run_slimo("sil --set delta_sh=1e-7 --duration 0.05 --json");
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_EQ(r.json()["outcome"], "aborted");
  const auto j = failure_of(r);
  EXPECT_EQ(j["command"], "sil");
  EXPECT_EQ(j["exit_status"], 3);
  EXPECT_EQ(j["class"], "run_failed");
  EXPECT_NE(j["message"].get<std::string>().find("the run aborted at"), std::string::npos) << j;
}

TEST(ExitStatusCli, WithoutJsonAFailureIsOneLineNamingTheCommand) {
  const auto r = run_slimo("sil --duration abc");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "slimo sil: error: --duration: 'abc' is not a finite number\n");
  const auto failed = run_slimo("sil --set delta_sh=1e-7 --duration 0.05");
  EXPECT_EQ(failed.status, 3);
  EXPECT_EQ(failed.err.rfind("slimo sil: the run aborted at", 0), 0U) << failed.err;
}

TEST(ExitStatusCli, AResultThatCannotBeWrittenIsAJsonFailure) {
  const auto r = run_command("sh -c '" + std::string(SLIMO_BINARY) +
                             " sil --duration 0.05 --json >/dev/full'");
  EXPECT_EQ(r.status, 2);
  const auto j = failure_of(r);
  EXPECT_EQ(j["class"], "bad_input");
  EXPECT_NE(j["message"].get<std::string>().find("cannot write the output"), std::string::npos);
}

TEST(ExitStatusCli, TheHelpListsTheClasses) {
  const auto r = run_slimo("--help");
  ASSERT_EQ(r.status, 0);
  for (const char* what : {"Exit status, by class", "1 a mismatch", "2 bad input",
                           "3 a run that faulted or was aborted", "\"class\""}) {
    EXPECT_NE(r.out.find(what), std::string::npos) << what << "\n" << r.out;
  }
}

}  // namespace
}  // namespace slimo
