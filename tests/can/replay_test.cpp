// Bench replay: a SIL recording checks clean against the same firmware, a recorded controller
// frame that this firmware would not send is reported at its line with both frames, the
// parameter set comes from the log's preamble, and a timed replay keeps the rhythm.
#include <chrono>
#include <fstream>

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
