// The drive as a CAN node: commands and set points by frame, the cyclic heartbeat and the
// telemetry, the parameter transfer (unlock, staged writes, CRC-checked atomic commit), and
// every refused frame counted by reason -- a flood of malformed frames changes nothing.
#include "firmware/drive_can_node.hpp"

#include <cstring>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "firmware/drive_controller.hpp"
#include "hal/host/host_hal.hpp"
#include "identification/steps_experiment.hpp"
#include "tests/support/firmware_sets.hpp"

namespace slimo::firmware {
namespace {

using hal::host::HostHal;
using protocol::CanFrame;
using protocol::Command;
using protocol::FrameStatus;
using Raw = std::array<std::int64_t, protocol::kMaxSignals>;

constexpr std::uint8_t kNode = 3;

struct Node {
  HostHal hal;
  DriveController<HostHal> drive{hal};
  DriveCanNode<DriveController<HostHal>> can{drive, kNode};
  Node() {
    EXPECT_EQ(drive.load_parameters(testing::firmware_set(testing::bench_spec())).status,
              CommandStatus::Accepted);
  }

  FrameStatus send(Command c, const Raw& raw) {
    CanFrame f;
    EXPECT_TRUE(protocol::encode_raw(c, kNode, raw, f));
    return can.receive(f);
  }
  // An identification set staged word by word (IdentificationWrite).
  void stage(const IdentificationSet& set);
  // Steps as the board does: control step, cyclic frames, the outbox served to the bus.
  void steps(int n) {
    for (int k = 0; k < n; ++k) {
      drive.step();
      can.after_step(drive.telemetry().step);
      serve();
    }
  }
  void serve() {
    CanFrame f;
    while (can.pop(f)) {
      protocol::DecodedFrame d;
      EXPECT_EQ(protocol::decode(f, kNode, d), FrameStatus::Accepted);
      sent.push_back(d);
    }
  }
  std::vector<protocol::DecodedFrame> drain() {
    serve();
    return std::exchange(sent, {});
  }
  std::vector<protocol::DecodedFrame> sent;
  static int count(const std::vector<protocol::DecodedFrame>& frames, Command c) {
    int n = 0;
    for (const auto& d : frames) {
      n += d.message->command == static_cast<std::uint8_t>(c) ? 1 : 0;
    }
    return n;
  }
};

TEST(DriveCanNode, CommandsAndSetpointsByFrame) {
  Node n;
  EXPECT_EQ(n.send(Command::PositionSetpoint, {1000000}), FrameStatus::Accepted);
  EXPECT_EQ(n.can.rejected().refused_commands, 1U);  // disabled: the set point is refused
  n.send(Command::DriveCommand, {1});
  EXPECT_EQ(n.drive.state(), DriveState::Ready);
  n.send(Command::PositionSetpoint, {2500000});
  n.steps(1);
  EXPECT_FLOAT_EQ(n.drive.telemetry().reference, 2.5F);
  EXPECT_EQ(n.drive.state(), DriveState::Running);
  n.send(Command::DriveCommand, {2});
  EXPECT_EQ(n.drive.state(), DriveState::Disabled);
  EXPECT_EQ(n.can.rejected().refused_commands, 1U);
}

TEST(DriveCanNode, HeartbeatEveryHundredMillisecondsTelemetryWhenAsked) {
  Node n;
  n.steps(400);  // 1 s at T_E = 2.5 ms
  auto frames = n.drain();
  EXPECT_EQ(Node::count(frames, Command::Heartbeat), 10);
  EXPECT_EQ(Node::count(frames, Command::Telemetry), 0);  // off by default
  EXPECT_EQ(frames.front().integer(protocol::signal::Heartbeat::state),
            static_cast<int>(DriveState::Disabled));
  n.send(Command::TelemetryConfig, {10});  // every 10 ms
  n.steps(40);
  frames = n.drain();
  EXPECT_EQ(Node::count(frames, Command::Telemetry), 10);
  EXPECT_EQ(Node::count(frames, Command::ControllerTelemetry), 10);
  EXPECT_EQ(Node::count(frames, Command::LimiterTelemetry), 10);
  EXPECT_EQ(Node::count(frames, Command::ReferenceTelemetry), 10);
  EXPECT_EQ(Node::count(frames, Command::IntegratorTelemetry), 10);
}

// After 10^9 steps (29 days at 2.5 ms) the periods are still whole steps: a heartbeat every
// 40 steps, telemetry every 4, exactly (a float clock there advances by 0.25 s at a time).
TEST(DriveCanNode, PeriodsStayExactAfterWeeksOfService) {
  Node n;
  n.drive.set_clock(1000000000);
  n.send(Command::TelemetryConfig, {10});
  n.steps(1);
  (void)n.drain();
  for (int period = 0; period < 5; ++period) {
    n.steps(39);
    EXPECT_EQ(Node::count(n.drain(), Command::Heartbeat), 0);
    n.steps(1);
    EXPECT_EQ(Node::count(n.drain(), Command::Heartbeat), 1);
  }
  n.steps(400);
  EXPECT_EQ(Node::count(n.drain(), Command::Telemetry), 100);
}

std::vector<std::uint32_t> words_of(const ParameterSet& p) {
  std::vector<std::uint32_t> w(kParameterWords);
  std::memcpy(w.data(), &p, sizeof(p));
  return w;
}

std::int64_t last_result(Node& n) {
  std::int64_t r = -1;
  for (const auto& d : n.drain()) {
    if (d.message->command == static_cast<std::uint8_t>(Command::ParameterStatus)) {
      r = d.integer(protocol::signal::ParameterStatus::result);
    }
  }
  return r;
}

void write_set(Node& n, const ParameterSet& p) {
  const auto words = words_of(p);
  for (std::uint8_t k = 0; k < kParameterWords; ++k) {
    n.send(Command::ParameterWrite, {k, words[k]});
  }
}

TEST(DriveCanNode, ParameterTransferIsUnlockedStagedAndCommittedAtomically) {
  Node n;
  ParameterSet changed = n.drive.parameters();
  changed.gains.K_w *= 1.5F;
  changed.crc = compute_crc(changed);
  n.send(Command::ParameterWrite, {0, 1});
  EXPECT_EQ(last_result(n), static_cast<int>(protocol::ParameterStatusResult::Locked));
  n.send(Command::ParameterUnlock, {1234});
  EXPECT_EQ(last_result(n), static_cast<int>(protocol::ParameterStatusResult::Locked));
  n.send(Command::ParameterUnlock, {kParameterUnlockKey});
  EXPECT_EQ(last_result(n), static_cast<int>(protocol::ParameterStatusResult::Accepted));
  write_set(n, changed);
  n.send(Command::ParameterWrite, {kParameterWords, 0});
  EXPECT_EQ(last_result(n), static_cast<int>(protocol::ParameterStatusResult::BadIndex));
  n.send(Command::ParameterCommit, {changed.crc ^ 1U});
  EXPECT_EQ(last_result(n), static_cast<int>(protocol::ParameterStatusResult::BadCrc));
  EXPECT_NE(n.drive.parameters().gains.K_w, changed.gains.K_w);  // nothing applied
  n.send(Command::ParameterCommit, {changed.crc});
  EXPECT_EQ(last_result(n), static_cast<int>(protocol::ParameterStatusResult::Accepted));
  EXPECT_EQ(std::memcmp(&n.drive.parameters(), &changed, sizeof(changed)), 0);
  n.send(Command::ParameterCommit, {changed.crc});  // locked again after a commit
  EXPECT_EQ(last_result(n), static_cast<int>(protocol::ParameterStatusResult::Locked));
  n.send(Command::ParameterRead, {3});
  const auto frames = n.drain();
  ASSERT_EQ(frames.size(), 1U);
  EXPECT_EQ(frames[0].integer(protocol::signal::ParameterValue::word), words_of(changed)[3]);
}

// Lines the coverage run found unreached: a controlled stop by frame, a read past the set.
TEST(DriveCanNode, AControlledStopByFrameAndAReadPastTheSet) {
  Node n;
  n.send(Command::DriveCommand, {static_cast<std::int64_t>(protocol::DriveCommandAction::Enable)});
  n.send(Command::PositionSetpoint, {2500000});
  n.steps(1);
  ASSERT_EQ(n.drive.state(), DriveState::Running);
  n.send(Command::DriveCommand,
         {static_cast<std::int64_t>(protocol::DriveCommandAction::ControlledStop)});
  EXPECT_EQ(n.drive.state(), DriveState::Stopping);
  (void)n.drain();
  n.send(Command::ParameterRead, {kParameterWords});
  EXPECT_EQ(last_result(n), static_cast<int>(protocol::ParameterStatusResult::BadIndex));
}

TEST(DriveCanNode, InvalidSetIsRefusedWithItsFieldAndWritesWhileRunningAreRefused) {
  Node n;
  ParameterSet bad = n.drive.parameters();
  bad.T_E = -1.0F;
  bad.crc = compute_crc(bad);
  n.send(Command::ParameterUnlock, {kParameterUnlockKey});
  write_set(n, bad);
  n.drain();
  n.send(Command::ParameterCommit, {bad.crc});
  EXPECT_EQ(last_result(n), static_cast<int>(protocol::ParameterStatusResult::Invalid));
  EXPECT_GT(n.drive.parameters().T_E, 0.0F);
  n.send(Command::DriveCommand, {1});
  n.send(Command::ParameterWrite, {0, 0});
  EXPECT_EQ(last_result(n), static_cast<int>(protocol::ParameterStatusResult::Running));
}

// The drive's own DAC bounds the current limit it accepts at commit: a set asking for more
// than the DAC can output is Invalid with the field i_max, as the host tools refuse it.
TEST(DriveCanNode, ACurrentLimitBeyondTheDacIsRefusedAtCommit) {
  Node n;
  ParameterSet big = n.drive.parameters();
  big.i_max = 2.0F * n.hal.dac.full_scale() / big.gains.k_i;
  big.crc = compute_crc(big);
  n.send(Command::ParameterUnlock, {kParameterUnlockKey});
  write_set(n, big);
  n.drain();
  n.send(Command::ParameterCommit, {big.crc});
  std::int64_t result = -1;
  std::int64_t field = -1;
  for (const auto& d : n.drain()) {
    if (d.message->command == static_cast<std::uint8_t>(Command::ParameterStatus)) {
      result = d.integer(protocol::signal::ParameterStatus::result);
      field = d.integer(protocol::signal::ParameterStatus::field);
    }
  }
  EXPECT_EQ(result, static_cast<int>(protocol::ParameterStatusResult::Invalid));
  EXPECT_EQ(field, static_cast<int>(ParameterField::i_max));
  EXPECT_NE(n.drive.parameters().i_max, big.i_max);  // the previous set stays
}

TEST(DriveCanNode, OnlyValidSetpointsFeedTheCommandWatchdog) {
  HostHal hal;
  DriveController<HostHal> drive{hal};
  DriveCanNode<DriveController<HostHal>> can{drive, kNode};
  ParameterSet p = testing::firmware_set(testing::bench_spec());
  p.command_timeout = 0.05F;  // 20 steps
  p.fault_action = FaultAction::Coast;
  p.crc = compute_crc(p);
  ASSERT_EQ(drive.load_parameters(p).status, CommandStatus::Accepted);
  const auto send = [&](Command c, const Raw& raw) {
    CanFrame f;
    EXPECT_TRUE(protocol::encode_raw(c, kNode, raw, f));
    return can.receive(f);
  };
  send(Command::DriveCommand, {1});
  for (int k = 0; k < 40; ++k) {  // valid set points keep it running
    send(Command::PositionSetpoint, {1000});
    drive.step();
  }
  EXPECT_EQ(drive.state(), DriveState::Running);
  for (int k = 0; k < 40; ++k) {  // out-of-travel and malformed set points do not
    send(Command::PositionSetpoint, {static_cast<std::int64_t>(p.travel_max * 1e6F) + 1000000});
    CanFrame wrong;
    (void)protocol::encode_raw(Command::PositionSetpoint, kNode, {1000}, wrong);
    wrong.length = 3;
    (void)can.receive(wrong);
    drive.step();
  }
  EXPECT_EQ(drive.state(), DriveState::Fault);
  EXPECT_EQ(drive.fault(), FaultCode::CommandTimeout);
  send(Command::DriveCommand, {3});  // clear faults: an explicit command
  EXPECT_EQ(drive.state(), DriveState::Disabled);
}

TEST(DriveCanNode, HeartbeatFlagsTheReasonsOfRefusalsSinceTheLastOne) {
  Node n;
  CanFrame wrong;
  ASSERT_TRUE(protocol::encode_raw(Command::DriveCommand, kNode, {1}, wrong));
  wrong.length = 2;
  (void)n.can.receive(wrong);                 // wrong length
  n.send(Command::PositionSetpoint, {1000});  // refused: disabled
  n.steps(1);
  auto frames = n.drain();
  ASSERT_EQ(Node::count(frames, Command::Heartbeat), 1);
  EXPECT_EQ(frames[0].integer(protocol::signal::Heartbeat::rejected_reasons), 1 | 16);
  EXPECT_EQ(frames[0].integer(protocol::signal::Heartbeat::rejected_frames), 2);
  n.steps(40);  // the next heartbeat: nothing new refused
  frames = n.drain();
  ASSERT_EQ(Node::count(frames, Command::Heartbeat), 1);
  EXPECT_EQ(frames[0].integer(protocol::signal::Heartbeat::rejected_reasons), 0);
  EXPECT_EQ(frames[0].integer(protocol::signal::Heartbeat::rejected_frames), 2);
}

TEST(DriveCanNode, AFloodOfMalformedFramesChangesNothing) {
  Node n;
  n.send(Command::DriveCommand, {1});
  n.steps(10);
  const ParameterSet before = n.drive.parameters();
  const DriveState state = n.drive.state();
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> byte(0, 255);
  int sent = 0;
  while (sent < 100000) {
    CanFrame f;
    f.id = static_cast<std::uint32_t>(byte(rng) % 2 == 0 ? kNode : byte(rng) % 64) << 5U |
           static_cast<std::uint32_t>(byte(rng) % 32);
    f.length = static_cast<std::uint8_t>(byte(rng) % 9);
    f.extended = byte(rng) < 8;
    f.remote = byte(rng) < 8;
    for (auto& b : f.data) {
      b = static_cast<std::uint8_t>(byte(rng));
    }
    protocol::DecodedFrame d;
    if (protocol::decode(f, kNode, d) == FrameStatus::Accepted) {
      continue;  // a well-formed command is not part of the flood
    }
    (void)n.can.receive(f);
    ++sent;
  }
  n.steps(1);
  EXPECT_EQ(n.drive.state(), state);
  EXPECT_EQ(std::memcmp(&n.drive.parameters(), &before, sizeof(before)), 0);
  std::uint32_t counted = 0;
  for (const auto c : n.can.rejected().by_status) {
    counted += c;
  }
  EXPECT_EQ(counted, 100000U);
  EXPECT_GT(n.can.rejected().by_status[static_cast<int>(FrameStatus::WrongLength)], 0U);
  EXPECT_GT(n.can.rejected().by_status[static_cast<int>(FrameStatus::UnknownCommand)], 0U);
  EXPECT_GT(n.can.rejected().by_status[static_cast<int>(FrameStatus::NotProtocol)], 0U);
}

// The identification set by frames, as a host downloads it, then started by CRC.
std::vector<std::uint32_t> words_of(const IdentificationSet& s) {
  std::vector<std::uint32_t> w(kIdentificationWords);
  std::memcpy(w.data(), &s, sizeof(s));
  return w;
}

IdentificationSet small_steps() {  // 40 steps
  return identification::steps_experiment({.amplitude = 0.2F,
                                           .duration = 0.1F,
                                           .travel = 0.5F,
                                           .period = 0.02F,
                                           .k_p = 0.0F,
                                           .k_d = 0.0F});
}

std::int64_t last_identification_result(const std::vector<protocol::DecodedFrame>& frames) {
  std::int64_t r = -1;
  for (const auto& d : frames) {
    if (d.message == protocol::message_of(Command::IdentificationStatus)) {
      r = d.integer(protocol::signal::IdentificationStatus::result);
    }
  }
  return r;
}

void Node::stage(const IdentificationSet& set) {
  for (std::uint8_t k = 0; k < kIdentificationWords; ++k) {
    send(Command::IdentificationWrite, {k, words_of(set)[k]});
  }
}

TEST(DriveCanNode, IdentificationIsStagedStartedByCrcAndStreamsEveryStep) {
  Node n;
  const IdentificationSet s = small_steps();
  n.send(Command::DriveCommand, {1});
  n.stage(s);
  EXPECT_EQ(Node::count(n.drain(), Command::IdentificationStatus), kIdentificationWords);
  n.send(Command::IdentificationStart, {s.crc ^ 1U});  // not the staged set's
  EXPECT_EQ(last_identification_result(n.drain()),
            static_cast<std::int64_t>(protocol::IdentificationStatusResult::BadCrc));
  EXPECT_EQ(n.drive.state(), DriveState::Ready);
  n.send(Command::IdentificationStart, {s.crc});
  EXPECT_EQ(last_identification_result(n.drain()),
            static_cast<std::int64_t>(protocol::IdentificationStatusResult::Accepted));
  n.steps(60);
  const auto frames = n.drain();
  std::vector<protocol::DecodedFrame> samples;
  for (const auto& d : frames) {
    if (d.message == protocol::message_of(Command::IdentificationSample)) {
      samples.push_back(d);
    }
  }
  ASSERT_EQ(samples.size(), 40U);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    EXPECT_EQ(samples[k].integer(protocol::signal::IdentificationSample::sequence),
              static_cast<std::int64_t>(k));
    // 4 steps of +0.2, 4 of -0.2 (the period is 8 steps), as the DAC outputs it.
    const float w = samples[k].value(protocol::signal::IdentificationSample::current_reference);
    EXPECT_NEAR(w, (k / 4) % 2 == 0 ? 0.2F : -0.2F, 1e-3F) << k;
  }
  EXPECT_EQ(n.drive.state(), DriveState::Ready);
  // The heartbeats said IDENTIFYING while it ran, at once when it began and ended.
  bool identifying = false;
  for (const auto& d : frames) {
    if (d.message == protocol::message_of(Command::Heartbeat)) {
      identifying = identifying || d.integer(protocol::signal::Heartbeat::state) ==
                                       static_cast<std::int64_t>(DriveState::Identifying);
    }
  }
  EXPECT_TRUE(identifying);
}

// A board that measures its current follows each sample with its IdentificationCurrent: the
// mean its sense took at that step (the T_E before it), with the sample's sequence; a step
// whose sense has nothing new sends none.
TEST(DriveCanNode, IdentificationStreamsTheMeasuredCurrentAfterEachSample) {
  Node n;
  const IdentificationSet s = small_steps();
  n.send(Command::DriveCommand, {1});
  n.stage(s);
  n.send(Command::IdentificationStart, {s.crc});
  (void)n.drain();
  std::vector<float> means;
  for (int k = 0; k < 60; ++k) {
    const float mean = 0.01F * static_cast<float>(k % 17) - 0.05F;
    if (k != 20) {  // a step whose sense took no sample
      n.hal.current.latest = {mean, static_cast<std::uint16_t>(k + 1)};
    }
    n.steps(1);
    means.push_back(mean);
  }
  int sample = -1;
  int followed = 0;
  for (const auto& d : n.drain()) {
    if (d.message == protocol::message_of(Command::IdentificationSample)) {
      sample = static_cast<int>(d.integer(protocol::signal::IdentificationSample::sequence));
    } else if (d.message == protocol::message_of(Command::IdentificationCurrent)) {
      namespace C = protocol::signal::IdentificationCurrent;
      ASSERT_GE(sample, 0);
      EXPECT_EQ(d.integer(C::sequence), sample);  // it follows its sample at once
      const auto step = static_cast<std::size_t>(d.integer(C::samples) - 1);
      EXPECT_NE(step, 20U);
      EXPECT_NEAR(d.value(C::measured_current), means[step], 1e-4F);
      ++followed;
    }
  }
  EXPECT_EQ(followed, 39);  // 40 samples, one of them on the step without a measurement
  EXPECT_EQ(n.hal.current.take_mean().samples, 0);  // each mean is taken once
}

TEST(DriveCanNode, IdentificationRefusalsSayWhy) {
  Node n;
  IdentificationSet s = small_steps();
  const auto start = [&](const IdentificationSet& set) {
    n.stage(set);
    n.send(Command::IdentificationStart, {set.crc});
    return n.drain();
  };
  using R = protocol::IdentificationStatusResult;
  EXPECT_EQ(last_identification_result(start(s)), static_cast<std::int64_t>(R::NotReady));
  n.send(Command::DriveCommand, {1});
  s.duration = -1.0F;
  seal(s);
  const auto frames = start(s);
  EXPECT_EQ(last_identification_result(frames), static_cast<std::int64_t>(R::Invalid));
  EXPECT_EQ(frames.back().integer(protocol::signal::IdentificationStatus::field),
            static_cast<std::int64_t>(IdentificationField::Duration));
  const auto refused = n.can.rejected().refused_commands;
  n.send(Command::IdentificationWrite, {kIdentificationWords, 0});
  EXPECT_EQ(last_identification_result(n.drain()), static_cast<std::int64_t>(R::BadIndex));
  EXPECT_EQ(n.can.rejected().refused_commands, refused + 1U);
  EXPECT_EQ(n.drive.state(), DriveState::Ready);
}

}  // namespace
}  // namespace slimo::firmware
