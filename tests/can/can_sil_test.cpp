// The SIL over CAN: the plant and the controller node on the in-process bus give the same
// run as the direct call, the candump log holds the parameter preamble and the lockstep
// sample/DAC pairs at their virtual times, and the controller node answers a repeated sample
// without stepping twice and counts a gap; a node serves one run (SilOpen .. SilClose),
// refuses and counts the frames of another, and told to serve more starts afresh.
#include <cstring>
#include <filesystem>

#include <gtest/gtest.h>

#include "can/candump_log.hpp"
#include "can/controller_node.hpp"
#include "can/protocol_catalog.hpp"
#include "can/replay.hpp"
#include "firmware/drive_can_node.hpp"
#include "firmware/protocol/sil_bridge_tables.hpp"
#include "identification/steps_experiment.hpp"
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
  s.recording.keep_trace = true;  // the rows are compared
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
  EXPECT_EQ(direct.metrics.load_stick_slip_transitions, bus.metrics.load_stick_slip_transitions);
}

// An identification experiment in the SIL: the drive runs it from the start, over the bus as
// in the direct call, and streams every step of it; the bench's axis moves and comes back.
TEST(CanSil, AnIdentificationRunsOverTheBusAsInTheDirectCall) {
  sil::HybridSetup setup;
  setup.plant = *plant_models::preset("rigid");
  setup.parameters = testing::firmware_set(testing::bench_spec());
  setup.duration = 0.6;
  setup.identification =  // 200 steps
      identification::steps_experiment({.duration = 0.5F, .travel = 0.2F, .period = 0.1F});
  setup.current_sense = true;  // SilCurrent to the drive, IdentificationCurrent back
  const auto direct = sil::run_hybrid(setup);
  const auto bus = sil::run_hybrid_on_bus(setup, {});
  ASSERT_EQ(direct.identification.size(), 200U);
  ASSERT_EQ(bus.identification.size(), 200U);
  std::uint32_t furthest = 0;
  for (std::size_t k = 0; k < 200; ++k) {
    const auto& [t, a] = direct.identification[k];
    const auto& [t_bus, b] = bus.identification[k];
    EXPECT_EQ(t, t_bus);
    EXPECT_DOUBLE_EQ(t, static_cast<double>(k) * static_cast<double>(setup.parameters.T_E));
    EXPECT_EQ(a.sequence, static_cast<std::uint8_t>(k));
    EXPECT_EQ(b.sequence, a.sequence);
    EXPECT_EQ(b.motor_counts, a.motor_counts) << k;
    EXPECT_NEAR(b.w1, a.w1, 5e-5) << k;  // the frame's 1e-4 p.u.
    ASSERT_TRUE(a.current && b.current) << k;
    EXPECT_NEAR(*b.current, *a.current, 1.01e-4) << k;  // the frame's 2e-4 p.u.
    const auto counts = static_cast<std::int32_t>(a.motor_counts << 12U) >> 12;  // 20-bit signed
    furthest = std::max(furthest, static_cast<std::uint32_t>(std::abs(counts)));
  }
  EXPECT_GT(furthest, 20U);  // counts of 1/1440: the axis moved
  for (const auto* r : {&direct, &bus}) {
    EXPECT_TRUE(r->faults.empty());
    EXPECT_EQ(r->final_state, firmware::DriveState::Ready);
  }
}

TEST(CanSil, CandumpLogOpensWithTheParameterSetThenTheLockstepPairs) {
  const sil::HybridSetup setup = two_mass_step();
  const auto path = std::filesystem::path(SLIMO_TEST_OUTPUT_DIR) / "can_sil.log";
  sil::BusRun run;
  run.candump = path;
  (void)sil::run_hybrid_on_bus(setup, run);
  const auto log = can::read_candump_file(path);
  ASSERT_GT(log.frames.size(), 2U * firmware::kParameterWords + 2U);
  fw::DecodedFrame open, opened;  // the handshake opens the log
  ASSERT_EQ(can::decode_bus(log.frames[0].frame, 1, open), fw::FrameStatus::Accepted);
  ASSERT_EQ(can::decode_bus(log.frames[1].frame, 1, opened), fw::FrameStatus::Accepted);
  EXPECT_EQ(open.message, fw::message_of(bridge::SilBridgeCommand::SilOpen));
  EXPECT_EQ(opened.message, fw::message_of(bridge::SilBridgeCommand::SilRun));
  EXPECT_EQ(opened.integer(bridge::signal::SilRun::state),
            static_cast<std::int64_t>(bridge::SilRunState::Opened));
  EXPECT_EQ(opened.integer(bridge::signal::SilRun::run_id),
            open.integer(bridge::signal::SilOpen::run_id));
  for (std::uint8_t k = 0; k < firmware::kParameterWords; ++k) {  // read word by word
    fw::DecodedFrame read, value;
    ASSERT_EQ(fw::decode(log.frames[2U * k + 2].frame, 1, read), fw::FrameStatus::Accepted);
    ASSERT_EQ(fw::decode(log.frames[2U * k + 3].frame, 1, value), fw::FrameStatus::Accepted);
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

// A plant on the in-process bus, frame by frame: sends one frame (either definition) to
// node 1, lets the node answer, and keeps the bridge's answers about runs.
struct PlantByHand {
  explicit PlantByHand(
      const can::ControllerNodeSettings& settings = {},
      const firmware::ParameterSet& p = testing::firmware_set(testing::bench_spec()))
      : node(bus.endpoint(1), p, settings) {}
  template <typename C>
  void send(C c, const Raw& raw) {
    can::BusFrame f;
    ASSERT_TRUE(fw::encode_raw(c, 1, raw, f.frame));
    bus.endpoint(0).send(f);
    node.poll(std::chrono::milliseconds(0));
    while (bus.endpoint(0).receive(f, std::chrono::milliseconds(0))) {
      fw::DecodedFrame d;
      if (can::decode_bus(f.frame, 1, d) != fw::FrameStatus::Accepted) {
        continue;
      }
      if (d.message == fw::message_of(bridge::SilBridgeCommand::SilRun)) {
        answers.emplace_back(
            static_cast<bridge::SilRunState>(d.integer(bridge::signal::SilRun::state)),
            d.integer(bridge::signal::SilRun::run_id));
        foreign = d.integer(bridge::signal::SilRun::foreign);
      }
      dacs += d.message == fw::message_of(bridge::SilBridgeCommand::SilDac) ? 1 : 0;
    }
  }
  void open(std::int64_t run) { send(bridge::SilBridgeCommand::SilOpen, {run, 0}); }
  void sample(std::int64_t sequence, std::int64_t tag) {
    send(bridge::SilBridgeCommand::SilSample, {sequence, 0, 0, tag});
  }
  can::InprocBus bus{2};
  can::ControllerNode node;
  std::vector<std::pair<bridge::SilRunState, std::int64_t>> answers;  // state, run id
  int dacs = 0;
  std::int64_t foreign = -1;  // as the last SilRun reports it
};

using RunAnswer = std::pair<bridge::SilRunState, std::int64_t>;

TEST(CanSil, ControllerAnswersARepeatedSampleCountsAGapAndDropsALateOne) {
  PlantByHand plant;
  plant.open(0x1201);
  const auto sample = [&](std::int64_t sequence) { plant.sample(sequence, 0x01); };
  auto& node = plant.node;
  sample(1);
  sample(1);  // the master retransmits: its SilDac was lost
  sample(4);  // 2 and 3 never came
  sample(3);  // 3 comes late: dropped, not stepped
  EXPECT_EQ(node.bridge().samples, 2U);
  EXPECT_EQ(node.bridge().repeated, 1U);
  EXPECT_EQ(node.bridge().lost, 2U);
  EXPECT_EQ(node.bridge().reordered, 1U);
  EXPECT_EQ(node.bridge().foreign, 0U);
  EXPECT_EQ(plant.dacs, 3);
}

TEST(CanSil, AControllerServesOneRunAndRefusesAndCountsTheFramesOfAnother) {
  PlantByHand plant;
  plant.sample(1, 0x07);  // before any run: a stale plant's sample is not stepped on
  plant.open(0xA507);
  plant.open(0xA507);  // its answer was lost: the same run is answered again
  plant.open(0xB608);  // a second plant
  plant.sample(1, 0x08);
  plant.send(bridge::SilBridgeCommand::SilClose, {0xB608});
  plant.sample(1, 0x07);
  EXPECT_EQ(plant.node.bridge().samples, 1U);
  EXPECT_EQ(plant.node.bridge().foreign, 4U);
  EXPECT_EQ(plant.dacs, 1);
  plant.send(bridge::SilBridgeCommand::SilClose, {0xA507});
  EXPECT_TRUE(plant.node.done());
  plant.open(0xB608);  // the node served its run and serves no more
  plant.sample(2, 0x07);
  EXPECT_EQ(plant.node.bridge().samples, 1U);
  EXPECT_EQ(plant.node.bridge().foreign, 6U);
  EXPECT_EQ(plant.answers, (std::vector<RunAnswer>{{bridge::SilRunState::Opened, 0xA507},
                                                   {bridge::SilRunState::Opened, 0xA507},
                                                   {bridge::SilRunState::Busy, 0xA507},
                                                   {bridge::SilRunState::Closed, 0xA507},
                                                   {bridge::SilRunState::Ended, 0xA507}}));
  EXPECT_EQ(plant.node.bridge().runs, 1U);
}

TEST(CanSil, TheCloseReportsTheForeignFramesTheControllerRefused) {
  PlantByHand plant;
  plant.sample(1, 0x07);                                     // a stale plant's, before the run
  plant.send(bridge::SilBridgeCommand::SilCurrent, {0, 1});  // likewise: no run to take it for
  plant.open(0x0107);
  EXPECT_EQ(plant.foreign, 2);
  plant.sample(1, 0x09);  // another run's
  plant.send(bridge::SilBridgeCommand::SilSpeed, {0, 0});
  plant.send(bridge::SilBridgeCommand::SilCurrent, {0, 1});
  plant.sample(1, 0x07);
  plant.send(bridge::SilBridgeCommand::SilClose, {0x0107});
  EXPECT_EQ(plant.answers.back(), RunAnswer(bridge::SilRunState::Closed, 0x0107));
  EXPECT_EQ(plant.foreign, 3);
  EXPECT_EQ(static_cast<std::int64_t>(plant.node.bridge().foreign), plant.foreign);
}

TEST(CanSil, AControllerThatServesMoreStartsEachRunAfresh) {
  can::ControllerNodeSettings serve;
  serve.serve = true;
  PlantByHand plant(serve);
  plant.open(0x0101);
  plant.send(fw::Command::DriveCommand, {1});  // enable
  plant.sample(1, 0x01);
  plant.sample(2, 0x01);
  EXPECT_NE(plant.node.drive().state(), firmware::DriveState::Disabled);
  plant.send(bridge::SilBridgeCommand::SilClose, {0x0101});
  EXPECT_FALSE(plant.node.done());
  EXPECT_EQ(plant.node.drive().state(), firmware::DriveState::Disabled);  // as powered up
  plant.open(0x0202);
  plant.sample(1, 0x02);  // the new run's first sample, not a repetition of the last run's
  EXPECT_EQ(plant.node.bridge().samples, 3U);
  EXPECT_EQ(plant.node.bridge().repeated, 0U);
  EXPECT_EQ(plant.node.bridge().runs, 2U);
  EXPECT_EQ(plant.answers.back(), RunAnswer(bridge::SilRunState::Opened, 0x0202));
}

TEST(CanSil, OnABenchTooManyLostSamplesInARowFault) {
  can::ControllerNodeSettings bench;
  bench.bridge_fault_after = 2;
  firmware::ParameterSet p = testing::firmware_set(testing::bench_spec());
  p.fault_action = firmware::FaultAction::Coast;
  p.crc = firmware::compute_crc(p);
  PlantByHand plant(bench, p);
  const auto& node = plant.node;
  plant.open(0x3303);
  plant.send(fw::Command::DriveCommand, {1});
  plant.sample(1, 0x03);
  plant.sample(3, 0x03);  // one lost: tolerated
  plant.sample(4, 0x03);  // and the count starts again
  EXPECT_EQ(node.drive().state(), firmware::DriveState::Ready);
  plant.sample(4, 0x03);
  plant.sample(4, 0x03);
  EXPECT_NE(node.drive().state(), firmware::DriveState::Fault);
  plant.sample(4, 0x03);  // the third anomaly in a row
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
