// The ODrive v3 port's bxCAN driver (hal/odrive_v3/bxcan.hpp) against the register-level model
// of the controller (bxcan_model.hpp, from RM0090): start-up and its bounded waits, the bit
// timing, the acceptance filter, the order and completeness of what is sent, the receive FIFO
// and its overrun, the bus-off report, and the drive's own frames end to end.
#include <gtest/gtest.h>

#include "firmware/protocol/signal_codec.hpp"
#include "hal/odrive_v3/bxcan.hpp"
#include "tests/hal/bxcan_model.hpp"

namespace slimo {
namespace {

using firmware::protocol::CanFrame;
using hal::odrive_v3::BxCan;
using hal::odrive_v3::CanStart;
using testing::BxCanModel;
using testing::BxCanRegisters;
using Driver = BxCan<BxCanRegisters>;

constexpr std::uint8_t kNode = 5;

CanFrame frame(std::uint32_t id, std::uint8_t length, std::uint8_t first = 0) {
  CanFrame f;
  f.id = id;
  f.length = length;
  for (std::uint8_t k = 0; k < length; ++k) {
    f.data[k] = static_cast<std::uint8_t>(first + k);
  }
  return f;
}

struct Link {
  BxCanModel model;
  Driver can{BxCanRegisters{&model}};
};

TEST(BxCan, StartsInNormalModeAtOneMegabitWithTheNodesFilter) {
  Link l;
  ASSERT_EQ(l.can.start(kNode), CanStart::Started);
  // BRP 3, 1 + 11 + 2 time quanta: 42 MHz / 3 / 14 = 1 Mbit/s, sampled at 12/14.
  EXPECT_EQ(l.model.read(hal::odrive_v3::bxcan::kBtr), 2U | (10U << 16U) | (1U << 20U));
  EXPECT_EQ(l.model.read(hal::odrive_v3::bxcan::kMsr) & 3U, 0U);  // neither INAK nor SLAK
  EXPECT_EQ(l.model.read(hal::odrive_v3::bxcan::kFmr) & 1U, 0U);  // filters active
}

TEST(BxCan, AControllerThatNeverAcknowledgesIsReportedNotWaitedForForever) {
  Link l;
  l.model.ack_delay = Driver::kMaxPolls + 10;
  EXPECT_EQ(l.can.start(kNode), CanStart::NoInitAck);
  EXPECT_LE(l.model.reads(), Driver::kMaxPolls + 1);
  Link busy;  // a bus that never goes recessive: initialization is never left
  busy.model.bus_idle = false;
  EXPECT_EQ(busy.can.start(kNode), CanStart::NoNormalAck);
}

TEST(BxCan, TheFilterPassesThisNodesStandardDataFramesOnly) {
  Link l;
  ASSERT_EQ(l.can.start(kNode), CanStart::Started);
  for (std::uint32_t command = 0; command < 32; command += 7) {
    l.model.deliver(frame(kNode * 32U + command, 2));
  }
  l.model.deliver(frame((kNode + 1) * 32U, 1));  // another node
  l.model.deliver(frame((kNode - 1) * 32U + 31U, 1));
  CanFrame extended = frame(kNode * 32U, 1);
  extended.extended = true;
  l.model.deliver(extended);
  CanFrame remote = frame(kNode * 32U + 3U, 0);
  remote.remote = true;
  l.model.deliver(remote);
  std::vector<std::uint32_t> ids;
  CanFrame f;
  while (l.can.receive(f)) {
    ids.push_back(f.id);
  }
  // This node's five frames (commands 0, 7, 14, 21, 28) and no other; the FIFO holds three,
  // and without RFLM each later one overwrote the last (RM0090 32.7.5): an overrun, seen once.
  EXPECT_EQ(ids, (std::vector<std::uint32_t>{kNode * 32U, kNode * 32U + 7U, kNode * 32U + 28U}));
  EXPECT_EQ(l.can.status().fifo_overruns, 1U);
}

TEST(BxCan, ReceivedFramesKeepTheirBytesAndTheFifoOverrunIsCounted) {
  Link l;
  ASSERT_EQ(l.can.start(kNode), CanStart::Started);
  for (std::uint8_t k = 0; k < 4; ++k) {
    l.model.deliver(frame(kNode * 32U + k, static_cast<std::uint8_t>(k + 5), 10 * k));
  }
  CanFrame f;
  std::vector<CanFrame> got;
  while (l.can.receive(f)) {
    got.push_back(f);
  }
  ASSERT_EQ(got.size(), 3U);  // three in the FIFO; the fourth overwrote the third (RFLM = 0)
  EXPECT_EQ(got[0], frame(kNode * 32U, 5, 0));
  EXPECT_EQ(got[1], frame(kNode * 32U + 1U, 6, 10));
  EXPECT_EQ(got[2], frame(kNode * 32U + 3U, 8, 30));
  EXPECT_EQ(l.can.status().fifo_overruns, 1U);
  EXPECT_EQ(l.model.fifo_level(0), 0U);
}

TEST(BxCan, QueuedFramesGoOutAllAndInTheOrderTheyWereQueued) {
  Link l;
  ASSERT_EQ(l.can.start(kNode), CanStart::Started);
  std::vector<CanFrame> queued;
  for (std::uint32_t k = 0; k < 20; ++k) {  // identifiers falling: by priority they would turn
    queued.push_back(frame(kNode * 32U + 31U - k, 8, static_cast<std::uint8_t>(k)));
    ASSERT_TRUE(l.can.send(queued.back()));
  }
  while (l.can.pending() || l.model.transmit_one()) {
    l.can.poll_transmit();
    l.model.transmit_one();
  }
  EXPECT_EQ(l.model.sent, queued);
}

TEST(BxCan, AFullQueueRefusesAndCountsInsteadOfOverwriting) {
  Link l;
  ASSERT_EQ(l.can.start(kNode), CanStart::Started);
  for (std::size_t k = 0; k < Driver::kQueue; ++k) {
    ASSERT_TRUE(l.can.send(frame(kNode * 32U, 1)));
  }
  EXPECT_FALSE(l.can.send(frame(kNode * 32U, 1)));
  EXPECT_EQ(l.can.status().queue_overflows, 1U);
  EXPECT_TRUE(l.can.poll_transmit());  // three mailboxes take three
  EXPECT_TRUE(l.can.send(frame(kNode * 32U, 1)));
}

TEST(BxCan, BusOffIsReportedAndTheControllerRecoversByItself) {
  Link l;
  ASSERT_EQ(l.can.start(kNode), CanStart::Started);
  l.model.set_error_counters(100, 20);
  auto s = l.can.status();
  EXPECT_EQ(s.tx_error_count, 100U);
  EXPECT_EQ(s.rx_error_count, 20U);
  EXPECT_FALSE(s.bus_off);
  l.model.set_error_counters(256, 0);
  EXPECT_TRUE(l.can.status().bus_off);
  ASSERT_TRUE(l.can.send(frame(kNode * 32U, 1)));
  l.can.poll_transmit();
  EXPECT_FALSE(l.model.transmit_one());  // off the bus: nothing goes out
  l.model.recessive_sequences_seen();    // ABOM: back after 128 x 11 recessive bits
  EXPECT_FALSE(l.can.status().bus_off);
  EXPECT_TRUE(l.model.transmit_one());
}

TEST(BxCan, TheDrivesOwnFramesTravelWhole) {
  Link l;
  ASSERT_EQ(l.can.start(kNode), CanStart::Started);
  CanFrame command;
  ASSERT_TRUE(firmware::protocol::encode_raw(
      firmware::protocol::Command::DriveCommand, kNode,
      std::array<std::int64_t, firmware::protocol::kMaxSignals>{
          static_cast<std::int64_t>(firmware::protocol::DriveCommandAction::Enable)},
      command));
  l.model.deliver(command);
  CanFrame got;
  ASSERT_TRUE(l.can.receive(got));
  firmware::protocol::DecodedFrame d;
  EXPECT_EQ(firmware::protocol::decode(got, kNode, d), firmware::protocol::FrameStatus::Accepted);
  EXPECT_EQ(got, command);
}

}  // namespace
}  // namespace slimo
