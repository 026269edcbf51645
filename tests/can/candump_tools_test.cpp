// Compatibility of our candump logs with the real tools of Debian 12: can-utils' log2asc
// converts them, python-can's CanutilsLogReader reads them, and we read what its
// CanutilsLogWriter writes. A missing tool fails (toolchain/setup.sh installs can-utils and
// python3-can): a skipped compatibility test would prove nothing.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "can/candump_log.hpp"
#include "tests/can/sample_frames.hpp"
#include "tests/support/run_slimo.hpp"

namespace slimo::can {
namespace {

using slimo::testing::CommandRun;
using slimo::testing::run_command;

const std::string kPeer = SLIMO_SOURCE_DIR "/tests/can/python_can_peer.py";

std::filesystem::path output_file(const std::string& name) {
  return std::filesystem::path(SLIMO_TEST_OUTPUT_DIR) / ("candump_" + name);
}

void write_file(const std::filesystem::path& path, const std::vector<LoggedFrame>& frames) {
  std::ofstream out(path);
  CandumpWriter writer(out);
  for (const auto& f : frames) {
    writer.write(f);
  }
}

std::string failed(const CommandRun& r, std::string_view package) {
  return fmt::format("exit status {}{}; stderr:\n{}", r.status,
                     r.status == 127
                         ? fmt::format(" (not installed? the Debian package {})", package)
                         : std::string(),
                     r.err);
}

std::vector<std::string> tokens(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> t;
  for (std::string s; in >> s;) {
    t.push_back(s);
  }
  return t;
}

// The data bytes as python-can and log2asc show them (a remote frame carries none).
std::vector<std::string> data_bytes(const CanFrame& f) {
  std::vector<std::string> bytes;
  for (std::size_t i = 0; i < f.length && !f.remote; ++i) {
    bytes.push_back(fmt::format("{:02X}", f.data[i]));
  }
  return bytes;
}

std::string data_hex(const CanFrame& f) {
  return fmt::format("{}", fmt::join(data_bytes(f), ""));
}

// The tokens of log2asc's line for f: "<time since the first frame> <channel> <id>[x] Rx|Tx
// d <length> <bytes>...", "... r <length>" for a remote frame, "... ErrorFrame" for an error.
std::vector<std::string> asc_tokens(const LoggedFrame& f, std::int64_t first_us,
                                    const std::vector<std::string>& interfaces) {
  const std::int64_t t = f.time_us - first_us;
  const auto channel = std::ranges::find(interfaces, f.interface) - interfaces.begin() + 1;
  std::vector<std::string> expected{fmt::format("{}.{:06}", t / 1'000'000, t % 1'000'000),
                                    std::to_string(channel)};
  if (f.frame.error) {
    expected.emplace_back("ErrorFrame");
    return expected;
  }
  expected.push_back(fmt::format("{:X}{}", f.frame.id, f.frame.extended ? "x" : ""));
  expected.emplace_back(f.direction == 'T' ? "Tx" : "Rx");
  expected.emplace_back(f.frame.remote ? "r" : "d");
  expected.push_back(std::to_string(f.frame.length));
  const auto bytes = data_bytes(f.frame);
  expected.insert(expected.end(), bytes.begin(), bytes.end());
  return expected;
}

TEST(CandumpTools, Log2ascConvertsOurLog) {
  const auto frames = testing::every_kind();
  const auto log = output_file("log2asc.log");
  const auto asc = output_file("log2asc.asc");
  write_file(log, frames);
  const std::vector<std::string> interfaces{"vcan0", "can1"};
  const auto r = run_command(fmt::format("log2asc -I {} -O {} {}", log.string(), asc.string(),
                                         fmt::join(interfaces, " ")));
  ASSERT_EQ(r.status, 0) << "log2asc: " << failed(r, "can-utils");

  std::ifstream in(asc);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    lines.push_back(line);
  }
  ASSERT_EQ(lines.size(), 3 + frames.size());
  EXPECT_EQ(lines[0].rfind("date ", 0), 0u) << lines[0];
  EXPECT_EQ(lines[1], "base hex  timestamps absolute");
  EXPECT_EQ(lines[2], "no internal events logged");
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(tokens(lines[3 + i]), asc_tokens(frames[i], frames[0].time_us, interfaces))
        << lines[3 + i];
  }
}

nlohmann::json message_json(const LoggedFrame& f) {
  return {{"time_us", f.time_us},         {"channel", f.interface},    {"id", f.frame.id},
          {"extended", f.frame.extended}, {"remote", f.frame.remote},  {"error", f.frame.error},
          {"dlc", f.frame.length},        {"data", data_hex(f.frame)}, {"rx", f.direction != 'T'}};
}

TEST(CandumpTools, PythonCanReadsOurLog) {
  const auto frames = testing::every_kind();
  const auto log = output_file("python_reads.log");
  write_file(log, frames);
  const auto r = run_command(fmt::format("/usr/bin/python3 {} read {}", kPeer, log.string()));
  ASSERT_EQ(r.status, 0) << "python-can: " << failed(r, "python3-can");

  const auto messages = r.json();
  ASSERT_EQ(messages.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    SCOPED_TRACE(format_candump_line(frames[i]));
    const auto& m = messages[i];
    const auto expected = message_json(frames[i]);
    EXPECT_EQ(m["time_us"], expected["time_us"]);
    EXPECT_EQ(m["error"], expected["error"]);
    if (!frames[i].frame.error) {  // python-can keeps no id, data or channel of error frames
      for (const char* key : {"channel", "id", "extended", "remote", "dlc", "data", "rx"}) {
        EXPECT_EQ(m[key], expected[key]) << key;
      }
    }
  }
}

// What python-can's writer keeps of a frame: it writes R or T on every data and remote
// frame, every error frame as 20000080# (its data, no direction), remote frames without
// their length.
LoggedFrame as_python_can_writes(LoggedFrame f) {
  if (f.frame.error) {
    f.frame.id = 0x80;
    f.direction = 0;
  } else if (f.direction == 0) {
    f.direction = 'R';
  }
  if (f.frame.remote) {
    f.frame.length = 0;
  }
  return f;
}

TEST(CandumpTools, WeReadWhatPythonCanWrites) {
  const auto frames = testing::every_kind();
  nlohmann::json messages = nlohmann::json::array();
  std::vector<LoggedFrame> expected;
  for (const auto& f : frames) {
    messages.push_back(message_json(f));
    expected.push_back(as_python_can_writes(f));
  }
  const auto json = output_file("python_writes.json");
  const auto log = output_file("python_writes.log");
  std::ofstream(json) << messages;
  const auto r = run_command(
      fmt::format("/usr/bin/python3 {} write {} {}", kPeer, json.string(), log.string()));
  ASSERT_EQ(r.status, 0) << "python-can: " << failed(r, "python3-can");

  EXPECT_EQ(read_candump_file(log).frames, expected);
}

}  // namespace
}  // namespace slimo::can
