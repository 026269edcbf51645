// nFAULT's falling edge as an interrupt (hal/odrive_v3/fault_interrupt.hpp), against models of
// the SYSCFG's port selection and the EXTI lines (exti_model.hpp) and of TIM1: EXTI2 listens
// to port D on its falling edge; the handler takes the bridge off at once, its gates all low
// from that instant, and clears the pending edge; a rising edge, or an edge on another port's
// pin 2, requests nothing; a pulse shorter than the step is latched as the trip.
#include <gtest/gtest.h>

#include "hal/drive_hal.hpp"
#include "hal/odrive_v3/bridge_pwm.hpp"
#include "hal/odrive_v3/fault_interrupt.hpp"
#include "hal/odrive_v3/power_stage.hpp"
#include "tests/hal/drv8301_model.hpp"
#include "tests/hal/exti_model.hpp"
#include "tests/hal/gpio_model.hpp"
#include "tests/hal/tim1_model.hpp"

namespace slimo {
namespace {

namespace board = hal::odrive_v3;
constexpr std::uint32_t kPortB = 1, kPortD = 3;

struct Bench {
  testing::SyscfgModel syscfg;
  testing::ExtiModel exti;
  testing::Tim1Model tim1;
  board::EdgeLatch latch;
  board::FaultInterrupt<testing::SyscfgRegisters, testing::ExtiRegisters> line{
      testing::SyscfgRegisters{&syscfg}, testing::ExtiRegisters{&exti}, latch};
  board::BridgePwm<testing::Tim1Registers> pwm{testing::Tim1Registers{&tim1}};
  Bench() {
    pwm.start(40e3F, 500e-9F);
    pwm.set_enabled(true);
    tim1.elapse(1e-6);
    line.start();
  }
};

TEST(FaultInterrupt, NFaultsFallingEdgeTakesTheBridgeOffAtOnce) {
  Bench b;
  EXPECT_EQ(b.syscfg.port_of(board::exti::kLine), kPortD);
  ASSERT_TRUE(b.tim1.gates().any());  // u_min: on
  b.exti.edge(b.syscfg, kPortD, board::exti::kLine, /*rising=*/false);
  ASSERT_TRUE(b.exti.interrupt(board::exti::kLine));
  b.line.on_interrupt([&] { b.pwm.set_enabled(false); });
  EXPECT_FALSE(b.tim1.gates().any());  // no wait for the next T_E step
  EXPECT_FALSE(b.pwm.enabled());
  EXPECT_FALSE(b.exti.interrupt(board::exti::kLine));  // the edge acknowledged
}

TEST(FaultInterrupt, ARisingEdgeOrAnotherPortsPinTwoRequestsNothing) {
  Bench b;
  b.exti.edge(b.syscfg, kPortD, board::exti::kLine, /*rising=*/true);  // nFAULT released
  EXPECT_FALSE(b.exti.interrupt(board::exti::kLine));
  b.exti.edge(b.syscfg, kPortB, board::exti::kLine, /*rising=*/false);  // PB2: not nFAULT
  EXPECT_FALSE(b.exti.interrupt(board::exti::kLine));
  EXPECT_TRUE(b.tim1.gates().any());
}

// A pulse on nFAULT shorter than the step: the edge is latched, so the fault inputs report the
// trip the step would have missed, until the drive clears its faults; nFAULT then decides.
TEST(FaultInterrupt, APulseShorterThanTheStepStillLatchesTheTrip) {
  Bench b;
  testing::GpioModel port_d_model;
  board::GpioPort<testing::GpioRegisters> port_d{testing::GpioRegisters{&port_d_model}};
  testing::Drv8301Model chip;
  board::Drv8301<testing::Drv8301Spi> drv{testing::Drv8301Spi{&chip}};
  const board::BringUp ready = board::BringUp::Ready;
  board::PowerStageFaults<testing::GpioRegisters, board::Drv8301<testing::Drv8301Spi>> faults{
      port_d, drv, ready, &b.latch};
  port_d_model.inputs = 1U << 2U;  // nFAULT high
  EXPECT_FALSE(faults.over_current_trip());
  b.exti.edge(b.syscfg, kPortD, board::exti::kLine, /*rising=*/false);
  b.line.on_interrupt([&] { b.pwm.set_enabled(false); });
  // nFAULT is high again before the step reads it.
  EXPECT_TRUE(faults.over_current_trip());
  hal::clear_latched_trip(faults);
  EXPECT_FALSE(faults.over_current_trip());
}

}  // namespace
}  // namespace slimo
