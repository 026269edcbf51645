// The encoder driver of the ODrive v3 port (hal/odrive_v3/quadrature_encoder.hpp) against the
// register-level model of its timer (encoder_timer_model.hpp): four counts a line, the 16-bit
// counter's wrap extended to the firmware's 32-bit counter both ways, the direction reversed
// on request, and the index latching the count.
#include <gtest/gtest.h>

#include "hal/drive_hal.hpp"
#include "hal/odrive_v3/quadrature_encoder.hpp"
#include "tests/hal/encoder_timer_model.hpp"

namespace slimo {
namespace {

using Encoder = hal::odrive_v3::QuadratureEncoder<testing::TimerRegisters>;
static_assert(hal::IncrementalEncoder<Encoder>);

struct Axis {
  testing::EncoderTimerModel timer;
  Encoder encoder{testing::TimerRegisters{&timer}};
};

TEST(QuadratureEncoder, CountsEveryEdgeOfBothInputs) {
  Axis a;
  a.encoder.start();
  a.timer.turn(std::int64_t{4} * 360);  // a turn of a 360-line encoder
  EXPECT_EQ(a.encoder.read_counts(), 1440U);
}

TEST(QuadratureEncoder, TheCounterWrapsButTheFirmwaresCountDoesNot) {
  Axis a;
  a.encoder.start();
  std::int64_t position = 0;
  for (int k = 0; k < 400; ++k) {  // 400 steps of 30 000 counts: 183 wraps of the timer
    a.timer.turn(30'000);
    position += 30'000;
    ASSERT_EQ(a.encoder.read_counts(), static_cast<std::uint32_t>(position)) << k;
  }
  for (int k = 0; k < 800; ++k) {  // back through zero: the 32-bit counter wraps as a counter
    a.timer.turn(-29'999);
    position -= 29'999;
    ASSERT_EQ(a.encoder.read_counts(), static_cast<std::uint32_t>(position)) << k;
  }
  EXPECT_LT(position, 0);
  EXPECT_EQ(static_cast<std::int32_t>(a.encoder.read_counts()), position);
}

TEST(QuadratureEncoder, ReversedCountsTheOtherWay) {
  Axis a;
  a.encoder.start(true);
  a.timer.turn(100);
  EXPECT_EQ(static_cast<std::int32_t>(a.encoder.read_counts()), -100);
}

TEST(QuadratureEncoder, TheIndexLatchesTheCountItCameAt) {
  Axis a;
  a.encoder.start();
  for (int k = 0; k < 7; ++k) {  // read at each step, as the drive does every T_E
    a.timer.turn(10'000);
    (void)a.encoder.read_counts();
  }
  EXPECT_FALSE(a.encoder.index_seen());
  a.encoder.on_index();
  EXPECT_TRUE(a.encoder.index_seen());
  EXPECT_EQ(a.encoder.index_counts(), 70'000U);
  a.timer.turn(5);
  EXPECT_EQ(a.encoder.read_counts(), 70'005U);
  EXPECT_EQ(a.encoder.index_counts(), 70'000U);
}

// More than 32 767 counts between two reads cannot be told from a move the other way: the
// documented limit of the 16-bit counter (13 million counts a second at T_E = 2.5 ms).
TEST(QuadratureEncoder, AMoveBeyondHalfTheCounterBetweenReadsIsReadTheOtherWay) {
  Axis a;
  a.encoder.start();
  a.timer.turn(40'000);
  EXPECT_EQ(static_cast<std::int32_t>(a.encoder.read_counts()), 40'000 - 65'536);
}

TEST(QuadratureEncoder, StartingAgainRestartsTheCountFromZero) {
  Axis a;
  a.encoder.start();
  a.timer.turn(1234);
  EXPECT_EQ(a.encoder.read_counts(), 1234U);
  a.encoder.start();
  EXPECT_EQ(a.encoder.read_counts(), 0U);
}

}  // namespace
}  // namespace slimo
