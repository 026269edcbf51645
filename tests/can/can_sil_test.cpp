// The SIL over CAN: the plant and the controller node on the in-process bus give the same
// run as the direct call, the candump log holds the parameter preamble and the lockstep
// sample/DAC pairs at their virtual times, and the controller node answers a repeated sample
// without stepping twice and counts a gap.
#include <cstring>
#include <filesystem>

#include <gtest/gtest.h>

#include "can/candump_log.hpp"
#include "can/controller_node.hpp"
#include "can/protocol_catalog.hpp"
#include "can/replay.hpp"
#include "firmware/drive_can_node.hpp"
#include "firmware/protocol/sil_bridge_tables.hpp"
#include "sil/can_sil.hpp"
#include "tests/support/firmware_sets.hpp"
#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

namespace fw = firmware::protocol;
namespace bridge = firmware::protocol::sil_bridge;
using Raw = std::array<std::int64_t, fw::kMaxSignals>;

sil::HybridSetup two_mass_step() {
  sil::HybridSetup s;
  s.plant = *plant_models::preset("two-mass");
  s.parameters = testing::firmware_set(testing::two_mass_partial_spec());  // speeds by difference
  s.friction = {0.0, 0.08, 0.1};
  s.setpoints = {{0.0, 0.05}, {0.1, 0.02}};
  s.resistant_torque = {{0.15, 0.02}};
  s.duration = 0.2;
  return s;
}

TEST(CanSil, InprocBusGivesTheDirectRunExactly) {
  const sil::HybridSetup setup = two_mass_step();
  const auto direct = sil::run_hybrid(setup);
  const auto bus = sil::run_hybrid_on_bus(setup, {});
  ASSERT_EQ(direct.trace.size(), bus.trace.size());
  for (std::size_t k = 0; k < direct.trace.size(); ++k) {
    const auto& a = direct.trace[k];
    const auto& b = bus.trace[k];
    ASSERT_EQ(a.t, b.t) << k;
    ASSERT_EQ(a.i, b.i) << k;
    ASSERT_EQ(a.theta, b.theta) << k;
    ASSERT_EQ(a.w1, b.w1) << k;
    ASSERT_EQ(a.u, b.u) << k;
    ASSERT_NEAR(a.x_R, b.x_R, 1e-3) << k;  // the trace's controller signals come as telemetry
    ASSERT_NEAR(a.reference, b.reference, 1e-6) << k;
  }
  EXPECT_EQ(direct.load_stick_slip_transitions, bus.load_stick_slip_transitions);
}

TEST(CanSil, CandumpLogOpensWithTheParameterSetThenTheLockstepPairs) {
  const sil::HybridSetup setup = two_mass_step();
  const auto path = std::filesystem::path(SLIMO_TEST_OUTPUT_DIR) / "can_sil.log";
  sil::BusRun run;
  run.candump = path;
  (void)sil::run_hybrid_on_bus(setup, run);
  const auto log = can::read_candump_file(path);
  ASSERT_GT(log.frames.size(), 2U * firmware::kParameterWords);
  for (std::uint8_t k = 0; k < firmware::kParameterWords; ++k) {  // read word by word
    fw::DecodedFrame read, value;
    ASSERT_EQ(fw::decode(log.frames[2U * k].frame, 1, read), fw::FrameStatus::Accepted);
    ASSERT_EQ(fw::decode(log.frames[2U * k + 1].frame, 1, value), fw::FrameStatus::Accepted);
    EXPECT_EQ(read.message->command, static_cast<int>(fw::Command::ParameterRead));
    EXPECT_EQ(value.message->command, static_cast<int>(fw::Command::ParameterValue));
    EXPECT_EQ(value.integer(fw::signal::ParameterValue::index), k);
  }
  const auto recorded = can::recorded_parameters(log, 1);
  ASSERT_TRUE(recorded.has_value());
  EXPECT_EQ(std::memcmp(&*recorded, &setup.parameters, sizeof(setup.parameters)), 0);
  std::int64_t samples = 0, answered = 0;
  for (const auto& f : log.frames) {
    fw::DecodedFrame d;
    if (can::decode_bus(f.frame, 1, d) != fw::FrameStatus::Accepted) {
      continue;
    }
    if (d.message == fw::message_of(bridge::SilBridgeCommand::SilSample)) {
      ++samples;
      EXPECT_EQ(d.integer(bridge::signal::SilSample::sequence), samples);
      EXPECT_EQ(f.time_us, (samples - 1) * 2500);  // T_E = 2.5 ms of virtual time
    }
    if (d.message == fw::message_of(bridge::SilBridgeCommand::SilDac)) {
      EXPECT_EQ(d.integer(bridge::signal::SilDac::sequence), samples);  // the answer follows
      ++answered;
    }
  }
  EXPECT_EQ(samples,
            81);  // 0.2 s: T_E is float32 (2.5 ms rounded down), sample 80 comes just before
  EXPECT_EQ(answered, samples);
}

TEST(CanSil, ControllerAnswersARepeatedSampleCountsAGapAndDropsALateOne) {
  can::InprocBus bus(2);
  can::ControllerNode node(bus.endpoint(1), testing::firmware_set(testing::bench_spec()), {});
  const auto sample = [&](std::int64_t sequence) {
    can::BusFrame f;
    ASSERT_TRUE(
        fw::encode_raw(bridge::SilBridgeCommand::SilSample, 1, Raw{sequence, 0, 0}, f.frame));
    bus.endpoint(0).send(f);
    node.poll(std::chrono::milliseconds(0));
  };
  sample(1);
  sample(1);  // the master retransmits: its SilDac was lost
  sample(4);  // 2 and 3 never came
  sample(3);  // 3 comes late: dropped, not stepped
  EXPECT_EQ(node.bridge().samples, 2U);
  EXPECT_EQ(node.bridge().repeated, 1U);
  EXPECT_EQ(node.bridge().lost, 2U);
  EXPECT_EQ(node.bridge().reordered, 1U);
  int dacs = 0;
  can::BusFrame f;
  while (bus.endpoint(0).receive(f, std::chrono::milliseconds(0))) {
    fw::DecodedFrame d;
    dacs += fw::decode(bridge::kProtocol, f.frame, 1, d) == fw::FrameStatus::Accepted &&
                    d.message == fw::message_of(bridge::SilBridgeCommand::SilDac)
                ? 1
                : 0;
  }
  EXPECT_EQ(dacs, 3);
}

TEST(CanSil, OnABenchTooManyLostSamplesInARowFault) {
  can::InprocBus bus(2);
  can::ControllerNodeSettings bench;
  bench.bridge_fault_after = 2;
  firmware::ParameterSet p = testing::firmware_set(testing::bench_spec());
  p.fault_action = firmware::FaultAction::Coast;
  p.crc = firmware::compute_crc(p);
  can::ControllerNode node(bus.endpoint(1), p, bench);
  const auto send = [&](auto c, const Raw& raw) {  // a command of either definition
    can::BusFrame f;
    ASSERT_TRUE(fw::encode_raw(c, 1, raw, f.frame));
    bus.endpoint(0).send(f);
    node.poll(std::chrono::milliseconds(0));
  };
  send(fw::Command::DriveCommand, {1});
  send(bridge::SilBridgeCommand::SilSample, {1, 0, 0});
  send(bridge::SilBridgeCommand::SilSample, {3, 0, 0});  // one lost: tolerated
  send(bridge::SilBridgeCommand::SilSample, {4, 0, 0});  // and the count starts again
  EXPECT_EQ(node.drive().state(), firmware::DriveState::Ready);
  send(bridge::SilBridgeCommand::SilSample, {4, 0, 0});
  send(bridge::SilBridgeCommand::SilSample, {4, 0, 0});
  EXPECT_NE(node.drive().state(), firmware::DriveState::Fault);
  send(bridge::SilBridgeCommand::SilSample, {4, 0, 0});  // the third anomaly in a row
  EXPECT_EQ(node.drive().fault(), firmware::FaultCode::BridgeFrameLoss);
}

TEST(CanSil, PythonCanAndCanmatrixDecodeARecordedLogThroughOurDbc) {
  const auto log = std::filesystem::path(SLIMO_TEST_OUTPUT_DIR) / "dbc_decode.log";
  const auto r = testing::run_slimo("sil --duration 0.1 --json --candump " + log.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string command = "/usr/bin/python3 " + std::string(SLIMO_SOURCE_DIR) +
                              "/tests/can/decode_log_with_dbc.py " + SLIMO_SOURCE_DIR +
                              "/firmware/protocol/slimo.dbc " + log.string();
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
}

TEST(CanSil, CommandLineBusAndCandump) {
  const auto log = std::filesystem::path(SLIMO_TEST_OUTPUT_DIR) / "cli_bench.log";
  const auto r =
      testing::run_slimo("sil --duration 0.05 --json --bus inproc --candump " + log.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(can::read_candump_file(log).rejections.total(), 0U);
  const auto bad = testing::run_slimo("sil --bus tcp:1");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("unknown --bus 'tcp:1'"), std::string::npos) << bad.err;
  const auto unwritable = testing::run_slimo("sil --duration 0.01 --candump /nonexistent/x.log");
  EXPECT_EQ(unwritable.status, 2);
  EXPECT_NE(unwritable.err.find("cannot write /nonexistent/x.log: No such file or directory"),
            std::string::npos)
      << unwritable.err;
}

}  // namespace
}  // namespace slimo
