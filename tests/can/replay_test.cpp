// Bench replay: a SIL recording checks clean against the same firmware, a recorded controller
// frame that this firmware would not send is reported at its line with both frames, the
// parameter set comes from the log's preamble, counts of other senders' frames are not
// compared, a log whose times go back or that holds no run is refused (exit 2), a log cut
// short ends early (exit 1, not a divergence), and a timed replay keeps the rhythm.
#include <algorithm>
#include <chrono>
#include <fstream>
#include <vector>

#include <fmt/format.h>

#include <gtest/gtest.h>

#include "can/bus_factory.hpp"
#include "can/replay.hpp"
#include "firmware/protocol/sil_bridge_tables.hpp"
#include "sil/can_sil.hpp"
#include "tests/support/firmware_sets.hpp"
#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

namespace fw = firmware::protocol;
const std::filesystem::path kOut = SLIMO_TEST_OUTPUT_DIR;

can::CandumpLog recording(const std::string& name) {
  sil::HybridSetup s;
  s.plant = *plant_models::preset("two-mass");
  s.parameters = testing::firmware_set(testing::two_mass_partial_spec());
  s.setpoints = {{0.0, 0.05}};
  s.duration = 0.1;
  sil::BusRun run;
  run.candump = kOut / name;
  (void)sil::run_hybrid_on_bus(s, run);
  return can::read_candump_file(run.candump);
}

TEST(Replay, ARecordingChecksCleanAgainstTheSameFirmware) {
  const auto log = recording("replay_clean.log");
  const auto parameters = can::recorded_parameters(log, 1);
  ASSERT_TRUE(parameters.has_value());
  EXPECT_EQ(parameters->crc, testing::firmware_set(testing::two_mass_partial_spec()).crc);
  const auto r = can::check_replay(log, *parameters, {});
  EXPECT_TRUE(r.ok()) << r.divergence->expected << " vs " << r.divergence->actual;
  EXPECT_GT(r.compared_frames, 200U);
}

// A recording from another processor (the board in QEMU) differs in the step's durations: the
// check compares everything else, and a changed control value still diverges.
TEST(Replay, TheProcessorsOwnTimingIsNotCompared) {
  auto log = recording("replay_timing.log");
  std::size_t retimed = 0;
  for (auto& logged : log.frames) {
    fw::DecodedFrame d;
    if (fw::decode(logged.frame, 1, d) == fw::FrameStatus::Accepted &&
        d.message->command == static_cast<int>(fw::Command::ControllerTelemetry)) {
      auto raw = d.raw;
      raw[fw::signal::ControllerTelemetry::step_time] = 3 + static_cast<std::int64_t>(retimed % 7);
      ASSERT_TRUE(fw::encode_raw(fw::Command::ControllerTelemetry, 1, raw, logged.frame));
      ++retimed;
    }
  }
  ASSERT_GT(retimed, 10U);
  const auto r = can::check_replay(log, *can::recorded_parameters(log, 1), {});
  EXPECT_TRUE(r.ok()) << r.divergence->expected << " vs " << r.divergence->actual;
}

TEST(Replay, TheFirstDivergentControllerFrameIsReportedWithItsLine) {
  auto log = recording("replay_changed.log");
  std::size_t changed = 0;
  for (std::size_t k = 0, dacs = 0; k < log.frames.size(); ++k) {
    fw::DecodedFrame d;
    if (fw::decode(fw::sil_bridge::kProtocol, log.frames[k].frame, 1, d) ==
            fw::FrameStatus::Accepted &&
        d.message == fw::message_of(fw::sil_bridge::SilBridgeCommand::SilDac) && ++dacs == 20) {
      log.frames[k].frame.data[2] ^= 0x01;  // the bench's firmware answered another DAC code
      changed = k;
      break;
    }
  }
  ASSERT_GT(changed, 0U);
  const auto r = can::check_replay(log, *can::recorded_parameters(log, 1), {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.divergence->frame, changed);
  EXPECT_EQ(r.divergence->time_us, log.frames[changed].time_us);
  EXPECT_NE(r.divergence->expected, r.divergence->actual);
}

TEST(Replay, CommandLineCheck) {
  (void)recording("replay_cli.log");
  const auto ok =
      testing::run_slimo("replay " + (kOut / "replay_cli.log").string() + " --check --json");
  ASSERT_EQ(ok.status, 0) << ok.out << ok.err;
  EXPECT_TRUE(ok.json()["ok"].get<bool>());
  std::ofstream(kOut / "no_preamble.log") << "(0000000000.000000) can0 030#0100000000000000\n";
  const auto none =
      testing::run_slimo("replay " + (kOut / "no_preamble.log").string() + " --check");
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("does not begin with node 1's parameter set"), std::string::npos);
}

// The heartbeat's counts of refused frames count what every sender put on the bus (a second
// plant, a stray tool): a replay feeds only the run's frames, so they are not compared; the
// heartbeat's other signals still are.
TEST(Replay, CountersOfOtherSendersFramesAreNotCompared) {
  auto log = recording("replay_others.log");
  std::vector<std::size_t> heartbeats;
  for (std::size_t k = 0; k < log.frames.size(); ++k) {
    fw::DecodedFrame d;
    if (fw::decode(log.frames[k].frame, 1, d) == fw::FrameStatus::Accepted &&
        d.message->command == static_cast<int>(fw::Command::Heartbeat)) {
      auto raw = d.raw;
      raw[fw::signal::Heartbeat::rejected_frames] += 7 + static_cast<std::int64_t>(k % 5);
      raw[fw::signal::Heartbeat::rejected_reasons] |= 1;
      ASSERT_TRUE(fw::encode_raw(fw::Command::Heartbeat, 1, raw, log.frames[k].frame));
      heartbeats.push_back(k);
    }
  }
  ASSERT_GE(heartbeats.size(), 1U);
  const auto parameters = *can::recorded_parameters(log, 1);
  const auto r = can::check_replay(log, parameters, {});
  EXPECT_TRUE(r.ok()) << r.divergence->expected << " vs " << r.divergence->actual;
  fw::DecodedFrame d;
  ASSERT_EQ(fw::decode(log.frames[heartbeats.back()].frame, 1, d), fw::FrameStatus::Accepted);
  auto raw = d.raw;
  raw[fw::signal::Heartbeat::bridge_enabled] ^= 1;
  ASSERT_TRUE(fw::encode_raw(fw::Command::Heartbeat, 1, raw, log.frames[heartbeats.back()].frame));
  const auto changed = can::check_replay(log, parameters, {});
  ASSERT_TRUE(changed.divergence.has_value());
  EXPECT_EQ(changed.divergence->frame, heartbeats.back());
}

void write_log(const std::filesystem::path& path, const can::CandumpLog& log) {
  std::ofstream out(path);
  can::CandumpWriter writer(out);
  for (const auto& f : log.frames) {
    writer.write(f);
  }
}

std::string replay_check(const std::filesystem::path& path, testing::CommandRun& run) {
  run = testing::run_slimo("replay " + path.string() + " --check");
  return run.out + run.err;
}

// A log whose times go back is refused at its line (exit 2), not checked out of order.
TEST(Replay, TimesThatGoBackAreRefusedWithTheirLine) {
  auto log = recording("replay_order.log");
  std::size_t k = log.frames.size() / 2;
  while (k > 1 && log.frames[k - 1].time_us == 0) {
    ++k;
  }
  ASSERT_LT(k, log.frames.size());
  log.frames[k].time_us = log.frames[k - 1].time_us - 1;
  try {
    (void)can::check_replay(log, *can::recorded_parameters(log, 1), {});
    ADD_FAILURE() << "times going back were checked";
  } catch (const can::BadReplayLog& e) {
    EXPECT_EQ(e.line(), k + 1);
  }
  const auto path = kOut / "replay_order_cli.log";
  write_log(path, log);
  testing::CommandRun run;
  const std::string said = replay_check(path, run);
  EXPECT_EQ(run.status, 2) << said;
  EXPECT_NE(said.find(fmt::format("{}:{}: time ", path.string(), k + 1)), std::string::npos)
      << said;
  EXPECT_NE(said.find("is earlier than"), std::string::npos) << said;
}

// The parameter preamble alone is no run: nothing of the control is checked (exit 2).
TEST(Replay, ALogWithNoRunIsRefused) {
  auto log = recording("replay_preamble.log");
  const auto first_sample =
      std::find_if(log.frames.begin(), log.frames.end(), [](const can::LoggedFrame& f) {
        fw::DecodedFrame d;
        return fw::decode(fw::sil_bridge::kProtocol, f.frame, 1, d) == fw::FrameStatus::Accepted &&
               d.message == fw::message_of(fw::sil_bridge::SilBridgeCommand::SilSample);
      });
  ASSERT_NE(first_sample, log.frames.end());
  log.frames.erase(first_sample, log.frames.end());
  ASSERT_TRUE(can::recorded_parameters(log, 1).has_value());  // the preamble is whole
  EXPECT_THROW((void)can::check_replay(log, *can::recorded_parameters(log, 1), {}),
               can::BadReplayLog);
  const auto path = kOut / "replay_preamble_cli.log";
  write_log(path, log);
  testing::CommandRun run;
  const std::string said = replay_check(path, run);
  EXPECT_EQ(run.status, 2) << said;
  EXPECT_NE(said.find("holds no run"), std::string::npos) << said;
  EXPECT_EQ(said.find("match"), std::string::npos) << said;
}

// A recording cut short (its recorder killed): whether the cut leaves the last input without
// its answer or a line half written, the check says the log ends early (exit 1), apart from a
// divergence.
TEST(Replay, ALogCutShortEndsEarlyItDoesNotDiverge) {
  (void)recording("replay_cut_whole.log");
  const std::string text = testing::slurp(kOut / "replay_cut_whole.log");
  // The 40th SIL sample (id 0x030, node 1) and the first bytes of the line after it.
  std::size_t at = 0;
  for (int n = 0; n < 40; ++n) {
    at = text.find(" 030#", at + 1);
    ASSERT_NE(at, std::string::npos);
  }
  const std::size_t next_line = text.find('\n', at) + 1;
  const auto lines_before = static_cast<std::size_t>(
      std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(next_line), '\n'));
  struct Cut {
    std::size_t keep;      // bytes of the log kept
    std::size_t cut_line;  // the half-written line dropped, 0: none
    bool answer_missing;   // the sample's answer is not in what is kept
  };
  const std::size_t sample_line = lines_before;
  for (const Cut& c : {Cut{next_line, 0, true},                     // at the line's end
                       Cut{next_line + 12, sample_line + 1, true},  // in the answer's line
                       Cut{at + 9, sample_line, false}}) {          // "030#2800": parses
    const auto path = kOut / "replay_cut.log";
    std::ofstream(path) << text.substr(0, c.keep);
    auto log = can::read_candump_file(path, can::Strictness::strict_cut_end);
    EXPECT_EQ(log.cut_line, c.cut_line);
    const auto r = can::check_replay(log, *can::recorded_parameters(log, 1), {});
    EXPECT_FALSE(r.divergence.has_value())
        << r.divergence->expected << " vs " << r.divergence->actual;
    ASSERT_TRUE(r.ended_early.has_value());
    EXPECT_EQ(r.ended_early->line, sample_line);
    EXPECT_EQ(r.ended_early->actual.empty(), !c.answer_missing);
    testing::CommandRun run;
    const std::string said = replay_check(path, run);
    EXPECT_EQ(run.status, 1) << said;
    EXPECT_NE(said.find("the log ends early at t = "), std::string::npos) << said;
    EXPECT_EQ(said.find("(none)"), std::string::npos) << said;
    const auto json = testing::run_slimo("replay " + path.string() + " --check --json");
    EXPECT_EQ(json.status, 1);
    EXPECT_FALSE(json.json()["ok"].get<bool>());
    EXPECT_EQ(json.json()["ended_early"]["line"], sample_line);
  }
  std::filesystem::create_directories(kOut / "replay_a_directory");
  const auto dir =
      testing::run_slimo("replay " + (kOut / "replay_a_directory").string() + " --check");
  EXPECT_EQ(dir.status, 2);
  EXPECT_NE(dir.err.find("is a directory: give a candump log file"), std::string::npos) << dir.err;
  EXPECT_EQ(dir.err.find("basic_filebuf"), std::string::npos) << dir.err;
}

// A bus that only counts and time-stamps what it is sent.
struct Counter final : can::CanBus {
  std::vector<std::chrono::steady_clock::time_point> at;
  void send(const can::BusFrame& /*f*/) override { at.push_back(std::chrono::steady_clock::now()); }
  bool receive(can::BusFrame& /*out*/, std::chrono::milliseconds /*t*/) override { return false; }
};

can::CandumpLog two_interfaces() {
  can::CandumpLog log;
  for (int k = 0; k <= 10; ++k) {
    log.frames.push_back({k * 20000, k % 2 == 0 ? "can0" : "can1", {}});  // 0.2 s in all
  }
  log.frames.push_back({10 * 20000 + 5000000, "can0", {}});  // then 5 s of silence
  return log;
}

TEST(Replay, TimedReplayKeepsTheRhythmLoopsMapsAndSkipsGaps) {
  Counter bus;
  can::ReplayTiming t;
  t.speed = 10.0;
  t.loops = 2;
  t.skip_gaps_s = 1.0;
  EXPECT_EQ(can::play_replay(two_interfaces(), bus, t), 24U);
  const double first_loop =
      std::chrono::duration<double>(bus.at[11] - bus.at[0]).count();  // 0.2 s at x10
  EXPECT_GE(first_loop, 0.019);
  EXPECT_LT(first_loop, 0.2);  // and the 5 s gap was skipped
  Counter mapped;
  t.loops = 1;
  t.mapping = {{"vcan0", "can1"}};
  EXPECT_EQ(can::play_replay(two_interfaces(), mapped, t), 5U);  // only can1's frames
  EXPECT_THROW((void)can::open_bus("carrier-pigeon"), std::invalid_argument);
}

}  // namespace
}  // namespace slimo
