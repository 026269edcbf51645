// Axis M0's bring-up in the drive image (hal/odrive_v3/axis_bring_up.hpp) and the bridge and
// fault input the drive HAL builds on it (power_stage.hpp), against the register-level models of
// every part it touches: the clocks, the peripherals' enables, the pins, TIM1, ADC1, the
// encoder timers and a DRV8301 that answers only while EN_GATE is high (and only some frames
// after it rose). What a drive engineer needs of it: the gates never on during the bring-up,
// EN_GATE high only once the pins are set, the gate driver configured even when it is slow to
// start, and every failure leaving EN_GATE low, the bridge refusing to enable and the power
// stage reported not ready (not as a trip).
#include <gtest/gtest.h>

#include "hal/drive_hal.hpp"
#include "hal/odrive_v3/axis_bring_up.hpp"
#include "hal/odrive_v3/bridge_pwm.hpp"
#include "hal/odrive_v3/drv8301.hpp"
#include "hal/odrive_v3/injected_adc.hpp"
#include "hal/odrive_v3/power_stage.hpp"
#include "hal/odrive_v3/quadrature_encoder.hpp"
#include "tests/hal/adc_model.hpp"
#include "tests/hal/drv8301_model.hpp"
#include "tests/hal/encoder_timer_model.hpp"
#include "tests/hal/gpio_model.hpp"
#include "tests/hal/rcc_model.hpp"
#include "tests/hal/tim1_model.hpp"

namespace slimo {
namespace {

namespace board = hal::odrive_v3;
using board::BringUp;

// The DRV8301 behind EN_GATE (PB12): silent while it is low, and for `start_frames` frames
// after it rose (the chip's start-up); its registers lost whenever it falls.
struct GatedDrv8301 {
  testing::Drv8301Model* chip;
  testing::GpioModel* port_b;
  std::uint32_t start_frames;
  std::uint32_t* frames_since_enable;
  std::uint32_t* transfers;  // every frame the MCU clocked out
  std::uint16_t transfer(std::uint16_t out) const {
    ++*transfers;
    const std::vector<bool>& en = port_b->levels(board::kEnGatePin);
    const bool enabled = !en.empty() && en.back();
    *frames_since_enable = enabled ? *frames_since_enable + 1 : 0;
    chip->powered = enabled && *frames_since_enable > start_frames;
    return chip->transfer(out);
  }
};

// ADC1's registers as the bring-up polls them: each read of SR takes 50 ns of the board's time,
// and every TIM1 update in it (when TIM1 runs and its TRGO is the trigger) starts the
// injected sequence, as the hardware does.
struct ClockedAdcRegisters {
  testing::AdcModel* adc;
  testing::Tim1Model* tim1;
  double* now;
  double* next_update;
  std::uint32_t read(std::uint32_t offset) const {
    if (offset == board::adc::kSr) {
      *now += 50e-9;
      const bool running = (tim1->read(board::tim1::kCr1) & board::tim1::kCr1Enable) != 0U;
      const double interval = tim1->update_interval_ticks() / 168e6;
      if (running && tim1->triggers_adc() && interval > 0.0 && *now >= *next_update) {
        *next_update = *now + interval;
        (void)adc->tim1_trgo();
      }
    }
    return adc->read(offset);
  }
  void write(std::uint32_t offset, std::uint32_t v) const { adc->write(offset, v); }
};

struct NoSpiSetUp {
  void start() const {}
};

struct Bench {
  testing::RccModel rcc;
  testing::GpioModel a, b, c, d;
  testing::Tim1Model tim1;
  testing::AdcModel adc;
  testing::EncoderTimerModel tim3, tim4;
  testing::Drv8301Model chip;
  std::uint32_t frames = 0;
  std::uint32_t transfers = 0;
  double now = 0.0, next_update = 0.0;
  Bench() {  // the amplifiers at rest: mid-scale
    adc.volts[board::m0_pins::kShuntB] = 1.65;
    adc.volts[board::m0_pins::kShuntC] = 1.65;
  }
  bool gates_on_during_bring_up = false;

  struct Parts {
    board::ClockTree<testing::RccRegisters, testing::FlashAcr> clocks;
    board::GpioPort<testing::GpioRegisters> port_a, port_b, port_c, port_d;
    board::BridgePwm<testing::Tim1Registers> pwm;
    board::InjectedAdc<ClockedAdcRegisters, testing::AdcCommonRegisters> adc;
    board::QuadratureEncoder<testing::TimerRegisters> motor, load;
    NoSpiSetUp spi;
    board::Drv8301<GatedDrv8301> drv;
  };

  Parts parts(std::uint32_t start_frames) {
    return Parts{
        {testing::RccRegisters{&rcc}, testing::FlashAcr{&rcc}},
        board::GpioPort<testing::GpioRegisters>{testing::GpioRegisters{&a}},
        board::GpioPort<testing::GpioRegisters>{testing::GpioRegisters{&b}},
        board::GpioPort<testing::GpioRegisters>{testing::GpioRegisters{&c}},
        board::GpioPort<testing::GpioRegisters>{testing::GpioRegisters{&d}},
        board::BridgePwm<testing::Tim1Registers>{testing::Tim1Registers{&tim1}},
        {ClockedAdcRegisters{&adc, &tim1, &now, &next_update}, testing::AdcCommonRegisters{&adc}},
        board::QuadratureEncoder<testing::TimerRegisters>{testing::TimerRegisters{&tim3}},
        board::QuadratureEncoder<testing::TimerRegisters>{testing::TimerRegisters{&tim4}},
        {},
        board::Drv8301<GatedDrv8301>{GatedDrv8301{&chip, &b, start_frames, &frames, &transfers}}};
  }

  [[nodiscard]] bool en_gate_high() const {
    const std::vector<bool>& en = b.levels(board::kEnGatePin);
    return !en.empty() && en.back();
  }
};

TEST(AxisBringUp, ClocksPinsBridgeOffShuntsEncodersThenTheGateDriver) {
  Bench bench;
  auto parts = bench.parts(0);
  ASSERT_EQ(board::bring_up_axis(parts).result, BringUp::Ready);
  EXPECT_DOUBLE_EQ(bench.rcc.sysclk(), 168e6);
  namespace c = board::rcc_clock;
  for (std::uint32_t port = 0; port < 4; ++port) {
    EXPECT_TRUE(bench.rcc.clocked(c::kAhb1Enr, port)) << "GPIO port " << port;
  }
  for (const std::uint32_t bit : {1U, 2U, 15U, 25U, 29U}) {  // TIM3, TIM4, SPI3, CAN1, DAC
    EXPECT_TRUE(bench.rcc.clocked(c::kApb1Enr, bit)) << bit;
  }
  EXPECT_TRUE(bench.rcc.clocked(c::kApb2Enr, 0));   // TIM1
  EXPECT_TRUE(bench.rcc.clocked(c::kApb2Enr, 8));   // ADC1
  EXPECT_TRUE(bench.rcc.clocked(c::kApb2Enr, 14));  // SYSCFG
  // EN_GATE low from its first instant, then high; the gates all off (MOE = 0).
  EXPECT_EQ(bench.b.levels(board::kEnGatePin), (std::vector<bool>{false, true}));
  bench.tim1.elapse(1e-6);
  EXPECT_FALSE(bench.tim1.gates().any());
  EXPECT_NEAR(168e6 / bench.tim1.update_interval_ticks(), board::kAxis.current_rate_hz, 1.0);
  // Both shunts sampled at each update, phase B's then phase C's.
  bench.adc.volts[board::m0_pins::kShuntB] = 1.0;
  bench.adc.volts[board::m0_pins::kShuntC] = 2.0;
  ASSERT_GT(bench.adc.tim1_trgo(), 0.0);
  EXPECT_NEAR(bench.adc.read(board::adc::kJdr1), 1.0 / 3.3 * 4095, 1.0);
  EXPECT_NEAR(bench.adc.read(board::adc::kJdr2), 2.0 / 3.3 * 4095, 1.0);
  EXPECT_EQ(bench.chip.control(board::drv8301::kControl2),
            board::kAxis.gate_driver.control2());  // the shunt gain the sensing counts with
  EXPECT_NE(bench.tim3.read(board::encoder_timer::kCr1) & 1U, 0U);
  EXPECT_NE(bench.tim4.read(board::encoder_timer::kCr1) & 1U, 0U);
}

TEST(AxisBringUp, AGateDriverSlowToStartIsWaitedForWithinItsBound) {
  Bench bench;
  auto parts = bench.parts(400);  // some seventy attempts
  EXPECT_EQ(board::bring_up_axis(parts).result, BringUp::Ready);
  EXPECT_TRUE(bench.en_gate_high());
}

TEST(AxisBringUp, WithoutTheDcBusTheGateDriverIsSilentAndEverythingStaysOff) {
  Bench bench;
  auto parts = bench.parts(1U << 30U);  // never within the bound
  const BringUp state = board::bring_up_axis(parts).result;
  EXPECT_EQ(state, BringUp::GateDriverSilent);
  EXPECT_FALSE(bench.en_gate_high());
  board::GatedBridge<testing::Tim1Registers> bridge{parts.pwm, state};
  bridge.set_enabled(true);
  EXPECT_FALSE(bridge.enabled());
  bench.tim1.elapse(1e-6);
  EXPECT_FALSE(bench.tim1.gates().any());
  bench.d.inputs = 1U << 2U;  // nFAULT high: the chip says nothing, the bring-up does
  board::PowerStageFaults<testing::GpioRegisters, board::Drv8301<GatedDrv8301>> faults{
      parts.port_d, parts.drv, state};
  EXPECT_FALSE(hal::power_stage_ready(faults));
  EXPECT_FALSE(faults.over_current_trip());  // not a trip the hardware never had
}

TEST(AxisBringUp, AGateDriverReportingAFaultIsNotEnabled) {
  Bench bench;
  bench.chip.trip(board::drv8301::kStatus1Fault | board::drv8301::kStatus1PvddUnder);
  auto parts = bench.parts(0);
  EXPECT_EQ(board::bring_up_axis(parts).result, BringUp::GateDriverFault);
  EXPECT_FALSE(bench.en_gate_high());
}

TEST(AxisBringUp, WithoutTheCrystalNothingOfThePowerStageIsTouched) {
  Bench bench;
  bench.rcc.crystal = false;
  auto parts = bench.parts(0);
  EXPECT_EQ(board::bring_up_axis(parts).result, BringUp::NoCrystal);
  EXPECT_TRUE(bench.b.levels(board::kEnGatePin).empty());  // never an output, never high
  EXPECT_EQ(bench.tim1.read(board::tim1::kCr1), 0U);       // TIM1 never started
}

TEST(AxisBringUp, OnAReadyAxisTheBridgeEnablesAndNFaultTrips) {
  Bench bench;
  auto parts = bench.parts(0);
  const BringUp state = board::bring_up_axis(parts).result;
  ASSERT_EQ(state, BringUp::Ready);
  board::GatedBridge<testing::Tim1Registers> bridge{parts.pwm, state};
  bridge.set_enabled(true);
  EXPECT_TRUE(bridge.enabled());
  board::PowerStageFaults<testing::GpioRegisters, board::Drv8301<GatedDrv8301>> faults{
      parts.port_d, parts.drv, state};
  EXPECT_TRUE(hal::power_stage_ready(faults));
  bench.d.inputs = 1U << 2U;
  EXPECT_FALSE(faults.over_current_trip());
  bench.d.inputs = 0;  // the DRV8301 pulls nFAULT low
  EXPECT_TRUE(faults.over_current_trip());
}

// The DRV8301 latches a FET's over-current and holds nFAULT low until GATE_RESET: the drive's
// clear_faults releases it through the fault inputs, and nFAULT then tells whether it is gone.
TEST(AxisBringUp, TheGateDriversLatchedTripIsReleasedByClearLatchedTrip) {
  Bench bench;
  auto parts = bench.parts(0);
  const BringUp state = board::bring_up_axis(parts).result;
  ASSERT_EQ(state, BringUp::Ready);
  board::PowerStageFaults<testing::GpioRegisters, board::Drv8301<GatedDrv8301>> faults{
      parts.port_d, parts.drv, state};
  const auto wire_n_fault = [&] { bench.d.inputs = bench.chip.n_fault() ? 1U << 2U : 0U; };
  bench.chip.trip(board::drv8301::kStatus1Fault | 0x1U);  // FET A_H over-current
  wire_n_fault();
  ASSERT_TRUE(faults.over_current_trip());
  EXPECT_TRUE(parts.drv.status().fault);
  hal::clear_latched_trip(faults);
  wire_n_fault();
  EXPECT_FALSE(faults.over_current_trip());
  EXPECT_FALSE(parts.drv.status().fault);
  // The settings survive the reset (GATE_RESET rewrites Control 1 with them).
  EXPECT_EQ(bench.chip.control(board::drv8301::kControl1), board::kAxis.gate_driver.control1());
}

TEST(AxisBringUp, AFailedBringUpIsNeverResetOverSpi) {
  Bench bench;
  auto parts = bench.parts(1U << 30U);
  const BringUp state = board::bring_up_axis(parts).result;
  ASSERT_EQ(state, BringUp::GateDriverSilent);
  board::PowerStageFaults<testing::GpioRegisters, board::Drv8301<GatedDrv8301>> faults{
      parts.port_d, parts.drv, state};
  const std::uint32_t transfers = bench.transfers;
  const std::size_t en_gate_levels = bench.b.levels(board::kEnGatePin).size();
  hal::clear_latched_trip(faults);
  EXPECT_EQ(bench.transfers, transfers);  // no frame: EN_GATE is low, the chip is off
  EXPECT_EQ(bench.b.levels(board::kEnGatePin).size(), en_gate_levels);
}

// A build with SLIMO_ODRIVE_PWM_DUTY: TIM1 starts as the bipolar PWM at u_min's duty, its
// gates off until the drive enables the bridge.
TEST(AxisBringUp, TheFixedFrequencyBuildStartsThePwmAtUMinsDutyWithTheGatesOff) {
  Bench bench;
  auto parts = bench.parts(0);
  board::AxisSettings settings = board::kAxis;
  settings.pwm_duty = 0.96F;
  ASSERT_EQ(board::bring_up_axis(parts, settings).result, BringUp::Ready);
  EXPECT_EQ(bench.tim1.read(board::pwm::kCcmr1), board::tim1::kCcmr1PhaseBPwm);
  EXPECT_EQ(bench.tim1.read(board::pwm::kCcmr2), board::tim1::kCcmr2PhaseCPwm);
  EXPECT_EQ(bench.tim1.compare(1), 84U);  // 2 % of ARR = 4200: u_min's duty
  EXPECT_EQ(bench.tim1.compare(2), 84U);
  bench.tim1.elapse(50e-6);  // a whole carrier period, counting
  EXPECT_FALSE(bench.tim1.gates().any());
}

// The shunts' zeros, measured with the bridge off: phase B's and C's amplifiers each a little
// off mid-scale, as real ones are; the fast loop counts with them.
TEST(AxisBringUp, TheShuntsZeroCurrentCodesAreMeasuredWithTheBridgeOff) {
  Bench bench;
  bench.adc.volts[board::m0_pins::kShuntB] = 1.62;  // 2010 of 4095
  bench.adc.volts[board::m0_pins::kShuntC] = 1.68;  // 2085
  auto parts = bench.parts(0);
  const board::AxisState axis = board::bring_up_axis(parts);
  ASSERT_EQ(axis.result, BringUp::Ready);
  ASSERT_TRUE(axis.offsets.measured);
  EXPECT_EQ(axis.offsets.b, 2010);
  EXPECT_EQ(axis.offsets.c, 2085);
  EXPECT_FALSE(bench.tim1.gates().any());  // no gate on while measuring
  // It took the 64 sequences at the update rate: 1.6 ms of board time at 40 kHz.
  EXPECT_NEAR(bench.now, 64 / board::kAxis.current_rate_hz, 2 / board::kAxis.current_rate_hz);
}

TEST(AxisBringUp, AnAmplifierFarFromMidScaleIsRefused) {
  for (const double volts : {1.65 - 0.17, 1.65 + 0.17, 0.0, 3.3}) {
    Bench bench;
    bench.adc.volts[board::m0_pins::kShuntC] = volts;
    auto parts = bench.parts(0);
    const board::AxisState axis = board::bring_up_axis(parts);
    EXPECT_EQ(axis.result, BringUp::CurrentOffsetOutOfRange) << volts;
    EXPECT_FALSE(bench.en_gate_high());
  }
  Bench bench;  // within the window: 0.15 V off
  bench.adc.volts[board::m0_pins::kShuntB] = 1.65 + 0.15;
  auto parts = bench.parts(0);
  EXPECT_EQ(board::bring_up_axis(parts).result, BringUp::Ready);
}

TEST(AxisBringUp, AnAdcThatNeverConvertsIsReportedWithinItsBound) {
  Bench bench;
  auto parts = bench.parts(0);
  bench.next_update = 1e9;  // TIM1's TRGO never reaches the ADC
  const board::AxisState axis = board::bring_up_axis(parts);
  EXPECT_EQ(axis.result, BringUp::CurrentSensingSilent);
  EXPECT_FALSE(axis.offsets.measured);
  EXPECT_FALSE(bench.en_gate_high());
  EXPECT_LT(bench.now, 0.01);  // 100 000 polls of 50 ns: 5 ms, not forever
}

}  // namespace
}  // namespace slimo
