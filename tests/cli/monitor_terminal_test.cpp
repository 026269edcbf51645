// `slimo monitor` as a user sees it: the real binary in a tmux pane of a fixed size (a private
// tmux server per test, killed at the end, also on failure), watching a `slimo sil` run on the
// same UDP bus. The pane is captured with its scrollback while the run goes and after it: one
// view, redrawn in place (its header once, no scrolled copy in the scrollback), no line wrapped
// (a line longer than the terminal is cut), the drive's state, fault, θ, n, w₁ and frame
// counters with the values of a settled step, counters that grow between two captures, and
// Ctrl-C ending it with exit status 0.
//
// The in-process bus (`--bus inproc`) is the bus inside one process: one `slimo sil` and its
// controller, with no other listener, so no other process (a monitor) can watch it. The
// monitor refuses it at once (exit 2, saying to use a UDP bus), as tested below in the pane;
// the drive's view on the in-process bus is the DriveMonitor's render, which
// tests/can/drive_monitor_test.cpp tests on frames given to it.
//
// tmux is a declared dependency (toolchain/setup.sh): without it these tests fail, not skip.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

using Clock = std::chrono::steady_clock;
// Generous for the sanitizer builds (processes ~5x slower); the polls return at once.
constexpr auto kDeadline = std::chrono::seconds(60);

// Each test (a process of its own under ctest -j) its own group and port.
std::string udp_bus(int offset) {
  constexpr int kPortsPerTest = 8;
  return fmt::format("udp:239.74.163.7:{}", 30000 + getpid() % 1500 * kPortsPerTest + offset);
}

bool tmux_installed() {
  return testing::run_command("command -v tmux").status == 0;
}
constexpr const char* kNoTmux =
    "tmux is missing: it drives the monitor's terminal view in these tests; run "
    "toolchain/setup.sh";

// A detached tmux session of columns x rows running command, on a server of its own (-L, no
// configuration file), killed when this goes out of scope.
class TmuxPane {
 public:
  TmuxPane(const std::string& command, int columns, int rows)
      : socket_(fmt::format("slimo_monitor_test_{}_{}", getpid(), ++count_)) {
    // The pane stays after the command ends, so that its last view can be read.
    started_ = tmux(fmt::format("-f /dev/null new-session -d -x {} -y {} {} \\; set-option "
                                "remain-on-exit on",
                                columns, rows, quote(command)))
                   .status == 0;
  }
  TmuxPane(const TmuxPane&) = delete;
  TmuxPane& operator=(const TmuxPane&) = delete;
  ~TmuxPane() { (void)tmux("kill-server"); }

  [[nodiscard]] bool started() const { return started_; }
  // The pane as text: its scrollback, then its screen.
  [[nodiscard]] std::string capture() const { return tmux("capture-pane -p -S -").out; }
  void keys(const std::string& keys) const { (void)tmux("send-keys " + keys); }

  // Captures until the capture satisfies done (true: returned at once) or the deadline passes.
  template <typename Done>
  std::string await(Done&& done) const {
    const Clock::time_point end = Clock::now() + kDeadline;
    std::string text = capture();
    while (!done(text) && Clock::now() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      text = capture();
    }
    return text;
  }
  [[nodiscard]] std::string await_text(const std::string& seen) const {
    return await([&](const std::string& t) { return t.find(seen) != std::string::npos; });
  }

 private:
  static inline int count_ = 0;
  std::string socket_;
  bool started_ = false;
  static std::string quote(const std::string& s) { return "'" + s + "'"; }  // no ' in s
  [[nodiscard]] testing::CommandRun tmux(const std::string& args) const {
    return testing::run_command("tmux -L " + socket_ + " " + args);
  }
};

// The monitor in a pane: SIGINT (Ctrl-C) goes to the monitor alone, and the pane says its
// exit status when it ends.
std::string monitor_command(const std::string& args) {
  return fmt::format("trap \"\" INT; {} monitor {}; echo \"[monitor exited: $?]\"", SLIMO_BINARY,
                     args);
}

int count_of(const std::string& text, const std::string& part) {
  int n = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) {
    ++n;
  }
  return n;
}

// The header's frame count ("slimo monitor: node 1 on BUS: N frames"); -1 without a header.
long frames_of(const std::string& view) {
  static const std::regex header(R"(slimo monitor: node 1 on \S+: (\d+) frames)");
  std::smatch m;
  return std::regex_search(view, m, header) ? std::stol(m[1]) : -1;
}

// The line of the view of this message ("  Telemetry  N frames, ...").
std::string line_of(const std::string& view, const std::string& message) {
  const std::size_t at = view.find("  " + message + " ");
  return at == std::string::npos ? std::string() : view.substr(at, view.find('\n', at) - at);
}

// A signal's number in a line ("position=25 p.u."); NaN when absent.
double value_of(const std::string& line, const std::string& signal) {
  const std::regex value(" " + signal + R"(=(-?[0-9.e+-]+))");
  std::smatch m;
  return std::regex_search(line, m, value) ? std::stod(m[1]) : std::nan("");
}

// What a user must never see: bytes that are not printable ASCII (escape sequences leaking
// through, garbage) and, with no line wrapped, only lines of the view: its header, its
// indented message lines, the pane's own exit line.
void expect_clean_view(const std::string& pane, int columns) {
  std::size_t at = 0;
  while (at < pane.size()) {
    const std::size_t end = std::min(pane.find('\n', at), pane.size());
    const std::string line = pane.substr(at, end - at);
    at = end + 1;
    for (const char c : line) {
      EXPECT_TRUE(c >= 0x20 && c < 0x7f) << "a byte " << static_cast<int>(c) << " in " << line;
    }
    EXPECT_LE(line.size(), static_cast<std::size_t>(columns)) << line;
    EXPECT_TRUE(line.empty() || line.rfind("slimo monitor: node 1 on ", 0) == 0 ||
                line.rfind("  ", 0) == 0 || line.rfind("[monitor exited: ", 0) == 0)
        << "a line not of the view (a wrapped one?): '" << line << "'\n"
        << pane;
  }
}

TEST(MonitorTerminal, ShowsTheDriveOfAUdpRunInPlaceAndRefreshed) {
  ASSERT_TRUE(tmux_installed()) << kNoTmux;
  const std::string bus = udp_bus(0);
  const std::string header = "slimo monitor: node 1 on " + bus + ": ";
  TmuxPane pane(monitor_command("--bus " + bus + " --duration 60 --refresh 100"), 120, 40);
  ASSERT_TRUE(pane.started()) << kNoTmux;
  const std::string listening = pane.await_text(header + "0 frames");
  ASSERT_NE(listening.find("no frame of the drive yet"), std::string::npos) << listening;

  // A run of 3 s at the pace of real time: the monitor sees it as it goes.
  auto sil = std::async(std::launch::async, [&] {
    return testing::run_slimo("sil --bus " + bus + " --duration 3 --pace 1 --json");
  });
  const std::string during = pane.await([](const std::string& t) {
    return frames_of(t) > 0 && t.find("  Telemetry ") != std::string::npos;
  });
  const long frames_during = frames_of(during);
  ASSERT_GT(frames_during, 0) << during;
  // Refreshed on its own: a later capture counts more frames (the run still sends them).
  const std::string later =
      pane.await([&](const std::string& t) { return frames_of(t) > frames_during; });
  EXPECT_GT(frames_of(later), frames_during) << during << "\n----\n" << later;
  EXPECT_EQ(count_of(during, header), 1) << during;
  EXPECT_EQ(count_of(later, header), 1) << later;
  EXPECT_NE(line_of(during, "Heartbeat").find("state=2 (Running)"), std::string::npos) << during;

  const auto run = sil.get();
  ASSERT_EQ(run.status, 0) << run.err;
  // The end of the run: the SIL bridge's SilClose, and then the settled step.
  const std::string after = pane.await_text("  SilClose ");
  EXPECT_EQ(count_of(after, header), 1) << "a view scrolled into the scrollback:\n" << after;
  expect_clean_view(after, 120);
  const std::string heartbeat = line_of(after, "Heartbeat");
  for (const char* seen : {"state=2 (Running)", "fault=0 (None)", "speed_limited="}) {
    EXPECT_NE(heartbeat.find(seen), std::string::npos) << seen << "\n" << after;
  }
  // Telemetry: θ at the step's set point (25), n and w₁ near 0 once settled; frames by the
  // hundred (a run of 3 s sends one a millisecond; a slow listener misses some).
  const std::string telemetry = line_of(after, "Telemetry");
  EXPECT_NEAR(value_of(telemetry, "position"), 25.0, 0.5) << telemetry;
  EXPECT_NEAR(value_of(telemetry, "speed"), 0.0, 0.1) << telemetry;
  EXPECT_NEAR(value_of(telemetry, "current_reference"), 0.0, 0.1) << telemetry;
  static const std::regex count(R"(Telemetry +(\d+) frames, )");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(telemetry, m, count)) << telemetry;
  EXPECT_GT(std::stol(m[1]), 300) << telemetry;
  EXPECT_GE(frames_of(after), std::stol(m[1])) << after;
  EXPECT_NE(line_of(after, "DriveCommand").find("action=1 (Enable)"), std::string::npos) << after;
  EXPECT_NE(after.find("  refused by the transport: 0 datagrams refused"), std::string::npos)
      << after;

  // Ctrl-C ends it, its last view left on the screen.
  pane.keys("C-c");
  const std::string ended = pane.await_text("[monitor exited: ");
  EXPECT_NE(ended.find("[monitor exited: 0]"), std::string::npos) << ended;
  EXPECT_EQ(count_of(ended, header), 1) << ended;
  EXPECT_NE(ended.find("  Telemetry "), std::string::npos) << ended;
}

// A terminal smaller than the view: the view is cut to it (lines and rows), so that redrawing
// it never scrolls; it says how many lines it left off.
TEST(MonitorTerminal, FitsAViewTallerAndWiderThanTheTerminal) {
  ASSERT_TRUE(tmux_installed()) << kNoTmux;
  const std::string bus = udp_bus(1);
  const std::string header = "slimo monitor: node 1 on " + bus + ": ";
  TmuxPane pane(monitor_command("--bus " + bus + " --duration 60 --refresh 50"), 80, 12);
  ASSERT_TRUE(pane.started()) << kNoTmux;
  (void)pane.await_text(header + "0 frames");
  const auto run = testing::run_slimo("sil --bus " + bus + " --duration 0.5 --pace 1 --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const std::string after = pane.await_text("more lines (a taller terminal shows them)");
  EXPECT_EQ(count_of(after, header), 1) << after;
  expect_clean_view(after, 80);
  EXPECT_NE(line_of(after, "Heartbeat").find("state=2 (Running)"), std::string::npos) << after;
  EXPECT_NE(after.find(">\n"), std::string::npos) << "no line cut\n" << after;  // Heartbeat's
  pane.keys("C-c");
  const std::string ended = pane.await_text("[monitor exited: ");
  EXPECT_NE(ended.find("[monitor exited: 0]"), std::string::npos) << ended;
}

// The in-process bus is one process's: the monitor refuses it at once, saying what to use.
TEST(MonitorTerminal, RefusesTheInProcessBusOfAnotherProcess) {
  ASSERT_TRUE(tmux_installed()) << kNoTmux;
  TmuxPane pane(monitor_command("--bus inproc --duration 60"), 120, 40);
  ASSERT_TRUE(pane.started()) << kNoTmux;
  const std::string ended = pane.await_text("[monitor exited: ");
  EXPECT_NE(ended.find("[monitor exited: 2]"), std::string::npos) << ended;
  EXPECT_NE(ended.find("slimo monitor: error: --bus inproc is the bus inside one process"),
            std::string::npos)
      << ended;
  EXPECT_NE(ended.find("--bus udp:GROUP[:PORT]"), std::string::npos) << ended;
}

}  // namespace
}  // namespace slimo
