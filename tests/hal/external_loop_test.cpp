// The ODrive's second configuration (hal/odrive_v3/external_loop.hpp): w_1 on the DAC for an
// external analog current loop. The DAC driver against a register-level model of the DAC
// (dac_model.hpp): mid-scale before the output is enabled, the buffer on, no trigger, the
// codes about mid-scale clamped to the converter's. The configuration's bring-up against the
// models of every part it touches (RCC, four ports, the DAC, both encoder timers): the board's
// own power stage never on, the external amplifier's enable low until the drive enables it
// and refused when the bring-up failed, its fault output read as the trip. And the firmware's
// drive on these parts: a set point moves the DAC's voltage as w_1 moves.
#include <limits>

#include <gtest/gtest.h>

#include "firmware/drive_controller.hpp"
#include "hal/drive_hal.hpp"
#include "hal/host/host_hal.hpp"
#include "hal/odrive_v3/dac.hpp"
#include "hal/odrive_v3/external_loop.hpp"
#include "hal/odrive_v3/quadrature_encoder.hpp"
#include "tests/hal/dac_model.hpp"
#include "tests/hal/encoder_timer_model.hpp"
#include "tests/hal/gpio_model.hpp"
#include "tests/hal/rcc_model.hpp"
#include "tests/support/firmware_sets.hpp"

namespace slimo {
namespace {

namespace board = hal::odrive_v3;
using board::BringUp;
using Port = board::GpioPort<testing::GpioRegisters>;

TEST(Dac, StartsAtMidScaleWithItsBufferAndNoTrigger) {
  testing::DacModel model;
  board::Dac<testing::DacRegisters> dac{testing::DacRegisters{&model}, board::DacChannel::Pa5};
  dac.start();
  ASSERT_TRUE(model.output(1).has_value());
  EXPECT_EQ(model.shown(1), (std::vector<double>{2048 / 4095.0 * 3.3}));  // never another level
  EXPECT_TRUE(model.buffered(1));
  EXPECT_FALSE(model.triggered(1));
  EXPECT_FALSE(model.output(0).has_value());  // channel 1 (PA4) left alone
}

TEST(Dac, SignedCodesRideOnMidScaleAndSaturateAtTheRails) {
  testing::DacModel model;
  board::Dac<testing::DacRegisters> dac{testing::DacRegisters{&model}, board::DacChannel::Pa4};
  dac.start();
  dac.write_offset_code(2047);
  EXPECT_DOUBLE_EQ(*model.output(0), 3.3);
  dac.write_offset_code(-2048);
  EXPECT_DOUBLE_EQ(*model.output(0), 0.0);
  dac.write_offset_code(100000);
  EXPECT_EQ(model.read(board::dac::kDhr12r1), 4095U);
  dac.write_offset_code(-100000);
  EXPECT_EQ(model.read(board::dac::kDhr12r1), 0U);
  dac.write_offset_code(std::numeric_limits<std::int32_t>::max());  // no overflow on the way
  EXPECT_EQ(model.read(board::dac::kDhr12r1), 4095U);
  dac.write_offset_code(std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(model.read(board::dac::kDhr12r1), 0U);
}

TEST(DacCurrentReference, TheSilsTwelveBitCodesOverTheFullScale) {
  testing::DacModel model;
  board::Dac<testing::DacRegisters> dac{testing::DacRegisters{&model}, board::DacChannel::Pa5};
  dac.start();
  board::DacCurrentReference<testing::DacRegisters> w1{dac, 1.25F};
  static_assert(hal::CurrentReferenceOutput<decltype(w1)>);
  EXPECT_EQ(w1.max_code(), 2047);
  EXPECT_FLOAT_EQ(w1.full_scale(), 1.25F);
  w1.write_code(2047);  // +1.25 per-unit: the upper rail
  EXPECT_EQ(model.read(board::dac::kDhr12r2), 4095U);
  w1.write_code(-3000);  // beyond -full scale: -2047, not the converter's -2048
  EXPECT_EQ(model.read(board::dac::kDhr12r2), 1U);
  w1.write_code(0);
  EXPECT_EQ(model.read(board::dac::kDhr12r2), 2048U);
}

struct Bench {
  testing::RccModel rcc;
  testing::GpioModel a, b, c, d;
  testing::DacModel dac;
  testing::EncoderTimerModel tim3, tim4;
  struct Parts {
    board::ClockTree<testing::RccRegisters, testing::FlashAcr> clocks;
    Port port_a, port_b, port_c, port_d;
    board::Dac<testing::DacRegisters> dac;
    board::QuadratureEncoder<testing::TimerRegisters> motor, load;
  } parts{{testing::RccRegisters{&rcc}, testing::FlashAcr{&rcc}},
          Port{testing::GpioRegisters{&a}},
          Port{testing::GpioRegisters{&b}},
          Port{testing::GpioRegisters{&c}},
          Port{testing::GpioRegisters{&d}},
          {testing::DacRegisters{&dac}, board::DacChannel::Pa5},
          board::QuadratureEncoder<testing::TimerRegisters>{testing::TimerRegisters{&tim3}},
          board::QuadratureEncoder<testing::TimerRegisters>{testing::TimerRegisters{&tim4}}};

  // The board's own power stage: EN_GATE and M0's six gate inputs never high.
  [[nodiscard]] bool power_stage_ever_on() const {
    const auto ever_high = [](const testing::GpioModel& port, std::uint32_t pin) {
      for (const bool level : port.levels(pin)) {
        if (level) {
          return true;
        }
      }
      return false;
    };
    return ever_high(b, board::kEnGatePin) || ever_high(a, 8) || ever_high(a, 9) ||
           ever_high(a, 10) || ever_high(b, 13) || ever_high(b, 14) || ever_high(b, 15);
  }
};

TEST(ExternalLoop, BringsUpTheControllerWithTheBoardsPowerStageOff) {
  Bench bench;
  ASSERT_EQ(board::bring_up_external_loop(bench.parts), BringUp::Ready);
  EXPECT_TRUE(bench.rcc.clocked(board::rcc_clock::kApb1Enr, 29));  // the DAC
  EXPECT_EQ(bench.a.mode(5), board::PinMode::Analog);              // DAC_OUT2
  EXPECT_DOUBLE_EQ(*bench.dac.output(1), 2048 / 4095.0 * 3.3);     // w_1 = 0
  EXPECT_EQ(bench.b.levels(board::kEnGatePin), (std::vector<bool>{false}));
  for (const std::uint32_t pin : {8U, 9U, 10U}) {
    EXPECT_EQ(bench.a.mode(pin), board::PinMode::Output) << pin;
  }
  EXPECT_FALSE(bench.power_stage_ever_on());
  EXPECT_EQ(bench.a.levels(board::external_loop_pins::kAmplifierEnable),
            (std::vector<bool>{false}));
  EXPECT_EQ(bench.a.pull(board::external_loop_pins::kAmplifierFault), 1U);  // pulled up
  EXPECT_NE(bench.tim3.read(board::encoder_timer::kCr1) & 1U, 0U);
}

TEST(ExternalLoop, TheAmplifiersEnableIsRefusedWhenTheBoardDidNotComeUp) {
  Bench bench;
  bench.rcc.crystal = false;
  const BringUp state = board::bring_up_external_loop(bench.parts);
  ASSERT_EQ(state, BringUp::NoCrystal);
  board::AmplifierEnable<testing::GpioRegisters> enable{bench.parts.port_a, state};
  board::AmplifierFault<testing::GpioRegisters> fault{bench.parts.port_a, state};
  enable.set_enabled(true);
  EXPECT_FALSE(enable.enabled());
  EXPECT_FALSE(bench.a.output_level(board::external_loop_pins::kAmplifierEnable));
  EXPECT_FALSE(hal::power_stage_ready(fault));
}

// The firmware's drive on the configuration's parts (the host's timer, storage and speed
// inputs for what this test does not look at): the amplifier enabled with the drive, w_1 on
// the DAC, and the amplifier's fault output a trip that disables it.
struct ExternalHal {
  ExternalHal(Bench& b, BringUp s) : bench(b), state(s) {}
  Bench& bench;
  BringUp state;
  board::DacCurrentReference<testing::DacRegisters> w1{bench.parts.dac};
  board::AmplifierEnable<testing::GpioRegisters> enable{bench.parts.port_a, state};
  board::AmplifierFault<testing::GpioRegisters> fault{bench.parts.port_a, state};
  hal::host::Timer clock;
  hal::host::Storage nvm;
  hal::host::SpeedInput speed;
  board::QuadratureEncoder<testing::TimerRegisters>& motor_encoder() { return bench.parts.motor; }
  board::QuadratureEncoder<testing::TimerRegisters>& load_encoder() { return bench.parts.load; }
  auto& current_reference() { return w1; }
  auto& bridge() { return enable; }
  auto& fault_inputs() { return fault; }
  auto& timer() { return clock; }
  auto& parameter_storage() { return nvm; }
  auto& motor_speed_sensor() { return speed; }
  auto& load_speed_sensor() { return speed; }
};
static_assert(hal::DriveHal<ExternalHal>);

TEST(ExternalLoop, TheDriveEnablesTheAmplifierAndPutsW1OnTheDac) {
  Bench bench;
  bench.a.inputs = 1U << board::external_loop_pins::kAmplifierFault;  // no fault: high
  ExternalHal hal{bench, board::bring_up_external_loop(bench.parts)};
  ASSERT_EQ(hal.state, BringUp::Ready);
  firmware::DriveController<ExternalHal> drive{hal};
  ASSERT_EQ(drive.load_parameters(testing::firmware_set(testing::bench_spec())).status,
            firmware::CommandStatus::Accepted);
  ASSERT_EQ(drive.enable(), firmware::CommandStatus::Accepted);
  drive.step();
  EXPECT_TRUE(bench.a.output_level(board::external_loop_pins::kAmplifierEnable));
  EXPECT_DOUBLE_EQ(*bench.dac.output(1), 2048 / 4095.0 * 3.3);  // at rest: w_1 = 0
  ASSERT_EQ(drive.set_setpoint(0.04F), firmware::CommandStatus::Accepted);
  drive.step();  // the encoder stands still: the error asks for current toward the set point
  const double volts = *bench.dac.output(1);
  EXPECT_GT(volts, 1.65 + 0.01);
  // The DAC's voltage is the firmware's code for w_1, about mid-scale.
  const std::int32_t code = drive.telemetry().dac_code;
  EXPECT_GT(code, 0);
  EXPECT_DOUBLE_EQ(volts, (2048.0 + code) / 4095.0 * 3.3);
  EXPECT_NEAR(drive.telemetry().w1_output, code * 1.25 / 2047.0, 1e-6);
  bench.a.inputs = 0;  // the amplifier reports a fault
  drive.step();
  EXPECT_EQ(drive.fault(), firmware::FaultCode::OverCurrentTrip);
  EXPECT_FALSE(bench.a.output_level(board::external_loop_pins::kAmplifierEnable));
}

}  // namespace
}  // namespace slimo
