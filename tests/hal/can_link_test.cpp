// The drive image's CAN link (hal/odrive_v3/can_link.hpp) as the super-loop polls it, against
// the register-level model of the bxCAN (bxcan_model.hpp): the node's frames in, the answers
// out in order through the mailboxes, the sleep ended by a frame received or by a mailbox
// freed while answers wait, and a controller that never started left mute, not polled.
#include <vector>

#include <gtest/gtest.h>

#include "hal/cortex_m/slcan_link.hpp"
#include "hal/odrive_v3/can_link.hpp"
#include "tests/hal/bxcan_model.hpp"

namespace slimo {
namespace {

using firmware::protocol::CanFrame;
using Link = hal::odrive_v3::CanLink<testing::BxCanRegisters>;

static_assert(hal::cortex_m::FrameLink<Link>);

CanFrame frame(std::uint32_t id, std::uint8_t first) {
  CanFrame f;
  f.id = id;
  f.length = 2;
  f.data[0] = first;
  f.data[1] = static_cast<std::uint8_t>(first + 1);
  return f;
}

std::vector<CanFrame> take_all(Link& link) {
  std::vector<CanFrame> in;
  while (link.receive([&](const CanFrame& f) { in.push_back(f); })) {
  }
  return in;
}

TEST(CanLink, TheNodesFramesComeInAndTheAnswersGoOutInOrder) {
  testing::BxCanModel model;
  Link link{testing::BxCanRegisters{&model}};
  link.start();
  ASSERT_TRUE(link.started());
  EXPECT_TRUE(link.idle());
  model.deliver(frame(Link::kNodeId * 32 + 3, 7));  // ours
  model.deliver(frame(2 * 32 + 3, 9));              // another node's
  EXPECT_FALSE(link.idle());
  const std::vector<CanFrame> in = take_all(link);
  ASSERT_EQ(in.size(), 1U);
  EXPECT_EQ(in[0].id, Link::kNodeId * 32U + 3U);
  EXPECT_EQ(in[0].data[1], 8U);
  for (std::uint8_t k = 0; k < 5; ++k) {
    ASSERT_TRUE(link.has_room_for_frame());
    link.send(frame(Link::kNodeId * 32 + 20, k));
  }
  EXPECT_TRUE(link.drain());   // three into the mailboxes
  EXPECT_FALSE(link.drain());  // the other two wait: all three busy
  EXPECT_TRUE(link.idle());    // nothing to do until a mailbox frees
  while (model.transmit_one()) {
    (void)link.drain();
  }
  ASSERT_EQ(model.sent.size(), 5U);
  for (std::uint8_t k = 0; k < 5; ++k) {
    EXPECT_EQ(model.sent[k].data[0], k);
  }
}

TEST(CanLink, TheSleepEndsOnAFrameReceivedOrAMailboxFreedWhileAnswersWait) {
  testing::BxCanModel model;
  Link link{testing::BxCanRegisters{&model}};
  link.start();
  link.arm_wakeup();
  EXPECT_FALSE(model.rx0_interrupt());
  model.deliver(frame(Link::kNodeId * 32 + 1, 0));
  EXPECT_TRUE(model.rx0_interrupt());  // the frame ends the sleep
  link.on_interrupt();
  EXPECT_FALSE(model.rx0_interrupt());  // disarmed: the handler does not run again and again
  EXPECT_EQ(take_all(link).size(), 1U);
  for (std::uint8_t k = 0; k < 4; ++k) {
    link.send(frame(Link::kNodeId * 32 + 20, k));
  }
  (void)link.drain();                 // one waits for a mailbox
  ASSERT_TRUE(model.transmit_one());  // a completion before the sleep: cleared when arming
  link.arm_wakeup();
  EXPECT_FALSE(model.tx_interrupt());
  ASSERT_TRUE(model.transmit_one());
  EXPECT_TRUE(model.tx_interrupt());  // a mailbox freed: the loop wakes to fill it
  link.on_interrupt();
  EXPECT_TRUE(link.drain());
}

TEST(CanLink, AControllerThatNeverStartedLeavesTheLinkMuteAndIdle) {
  testing::BxCanModel model;
  model.bus_idle = false;  // a bus held dominant: initialization never left
  Link link{testing::BxCanRegisters{&model}};
  link.start();
  EXPECT_FALSE(link.started());
  EXPECT_TRUE(link.idle());
  link.send(frame(Link::kNodeId * 32 + 20, 0));
  EXPECT_FALSE(link.drain());
  EXPECT_TRUE(take_all(link).empty());
  EXPECT_TRUE(model.sent.empty());
}

}  // namespace
}  // namespace slimo
