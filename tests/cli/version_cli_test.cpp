// `slimo --version` (issue 16, 6): the release, the git revision of the sources it was built
// from and the build type, on stdout with exit status 0; and any command's result that
// cannot be written to stdout fails it.
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

using testing::run_command;
using testing::run_slimo;

TEST(VersionCli, NamesTheReleaseTheRevisionAndTheBuild) {
  const auto r = run_slimo("--version");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const std::regex line(R"(slimo (\S+) \(revision (\S+), (\S+) build, (.+)\)\n)");
  std::smatch m;
  ASSERT_TRUE(std::regex_match(r.out, m, line)) << r.out;
  EXPECT_EQ(m[1].str(), SLIMO_PROJECT_VERSION);
  EXPECT_EQ(m[3].str(), SLIMO_BUILD_TYPE);
  // The revision is the checkout's (the build remakes it every time), or "unknown" outside
  // a git checkout.
  const auto head =
      run_command(std::string("git -C ") + SLIMO_SOURCE_DIR + " rev-parse --short=12 HEAD");
  if (head.status == 0) {
    EXPECT_EQ(m[2].str().substr(0, 12), head.out.substr(0, 12)) << r.out;
  } else {
    EXPECT_EQ(m[2].str(), "unknown");
  }
}

TEST(VersionCli, IsInTheHelpAndNotASubcommandFlag) {
  EXPECT_NE(run_slimo("--help").out.find("--version"), std::string::npos);
  const auto r = run_slimo("sil --version");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--version"), std::string::npos) << r.err;
}

// Standard output that cannot be written (a full disk) fails the command with its reason,
// whatever the command: never exit 0 with the result lost.
TEST(OutputCli, AResultThatCannotBeWrittenFailsTheCommand) {
  for (const std::string args : {"--version", "--help", "sil --duration 0.05 --json",
                                 "design --structure position --poles -53.3,-53.3"}) {
    const auto r = run_command("sh -c '" + std::string(SLIMO_BINARY) + " " + args + " >/dev/full'");
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_NE(r.err.find("cannot write the output to standard output"), std::string::npos)
        << args << ": " << r.err;
  }
}

}  // namespace
}  // namespace slimo
