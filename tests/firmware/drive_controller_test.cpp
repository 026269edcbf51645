// The T_E step with the host HAL: commands, parameter handling, every fault and the stop.
#include "firmware/drive_controller.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "design/zero_order_hold.hpp"
#include "hal/host/host_hal.hpp"
#include "identification/steps_experiment.hpp"
#include "tests/support/firmware_sets.hpp"

namespace slimo::firmware {
namespace {

using hal::host::HostHal;

// The rigid bench's mechanics in sliding mode (i = w_1, 5.119), integrated exactly.
struct RigidBench {
  Eigen::Matrix2d F;
  Eigen::Vector2d h;
  Eigen::Vector2d x = Eigen::Vector2d::Zero();  // n, theta
  double N_cap = 1440.0;
  explicit RigidBench(double T_E) {
    Eigen::MatrixXd A(2, 2), B(2, 1);
    A << 0, 0, 1 / 6.316e-3, 0;
    B << 1 / 0.278, 0;
    const auto d = design::zero_order_hold(A, B, T_E);
    F = d.F;
    h = d.H.col(0);
  }
  void sense(HostHal& hal) const {
    const auto counts = static_cast<std::int64_t>(std::floor(x(1) * N_cap));
    hal.motor.counts = static_cast<std::uint32_t>(counts);  // a wrapping hardware counter
    hal.motor_speed.speed = static_cast<float>(x(0));
  }
  void advance(const HostHal& hal) {
    const double w1 = hal.power.on ? static_cast<double>(hal.dac.value()) : 0.0;
    x = F * x + h * w1;
  }
};

struct Rig {
  HostHal hal;
  RigidBench plant{2.5e-3};
  DriveController<HostHal> drive{hal};
  explicit Rig(const ParameterSet& p) {
    const auto r = drive.load_parameters(p);
    EXPECT_EQ(r.status, CommandStatus::Accepted);
  }
  void run(int steps) {
    for (int k = 0; k < steps; ++k) {
      plant.sense(hal);
      drive.step();
      plant.advance(hal);
    }
  }
};

ParameterSet bench() {
  return testing::firmware_set(testing::bench_spec());
}

TEST(DriveController, StepResponseOfTheBench) {
  Rig rig(bench());
  EXPECT_EQ(rig.drive.enable(), CommandStatus::Accepted);
  rig.run(1);
  EXPECT_EQ(rig.hal.dac.code, 0);  // bumpless at rest
  EXPECT_EQ(rig.drive.set_setpoint(0.04F), CommandStatus::Accepted);
  EXPECT_EQ(rig.drive.state(), DriveState::Running);
  rig.run(400);
  EXPECT_NEAR(rig.plant.x(1), 0.04, 2.0 / 1440.0);  // within two counts after 1 s
  EXPECT_TRUE(rig.hal.power.on);
  EXPECT_EQ(rig.drive.telemetry().timing.steps, 401U);
}

TEST(DriveController, ParametersOnlyWhenDisabledAndOnlyValid) {
  Rig rig(bench());
  ParameterSet bad = bench();
  bad.gains.K_R = -1.0F;
  seal(bad);
  const auto rejected = rig.drive.load_parameters(bad);
  EXPECT_EQ(rejected.status, CommandStatus::RejectedParameters);
  EXPECT_EQ(rejected.validation.field, ParameterField::K_R);
  EXPECT_EQ(rig.drive.parameters().gains.K_R, bench().gains.K_R);  // the previous set stays
  (void)rig.drive.enable();
  EXPECT_EQ(rig.drive.load_parameters(bench()).status, CommandStatus::RejectedState);
  (void)rig.drive.disable();
  EXPECT_EQ(rig.drive.load_parameters(bench()).status, CommandStatus::Accepted);
}

// The drive refuses a set whose current limit its DAC cannot output (the host refuses it
// with the same rule), rather than clipping w_1 at the converter.
TEST(DriveController, RefusesACurrentLimitBeyondItsDac) {
  HostHal hal;
  DriveController<HostHal> drive(hal);
  const ParameterSet p = bench();
  hal.dac.scale = 0.9F * p.gains.k_i * p.i_max;
  const auto r = drive.load_parameters(p);
  EXPECT_EQ(r.status, CommandStatus::RejectedParameters);
  EXPECT_EQ(r.validation.error, ParameterError::BeyondDac);
  EXPECT_EQ(r.validation.field, ParameterField::i_max);
  EXPECT_FALSE(drive.parameters_valid());
  hal.dac.scale = p.gains.k_i * p.i_max;
  EXPECT_EQ(drive.load_parameters(p).status, CommandStatus::Accepted);
}

TEST(DriveController, StorageRoundTripAndEmptyStorage) {
  Rig rig(bench());
  ASSERT_TRUE(rig.drive.store_parameters());
  HostHal other;
  DriveController<HostHal> fresh(other);
  EXPECT_EQ(fresh.load_from_storage().validation.field, ParameterField::Magic);  // empty NVM
  other.nvm = rig.hal.nvm;
  EXPECT_EQ(fresh.load_from_storage().status, CommandStatus::Accepted);
  EXPECT_EQ(fresh.parameters().crc, bench().crc);
  other.nvm.bytes[40] ^= std::byte{0x01};  // a flipped bit in NVM
  HostHal third;
  third.nvm = other.nvm;
  DriveController<HostHal> corrupt(third);
  EXPECT_EQ(corrupt.load_from_storage().validation.error, ParameterError::BadCrc);
}

TEST(DriveController, EnableWithoutValidParametersFaults) {
  HostHal hal;
  DriveController<HostHal> drive(hal);
  EXPECT_EQ(drive.enable(), CommandStatus::RejectedParameters);
  EXPECT_EQ(drive.fault(), FaultCode::InvalidParameters);
  EXPECT_FALSE(hal.power.on);
  EXPECT_EQ(drive.clear_faults(), CommandStatus::RejectedCauseActive);
  ASSERT_EQ(drive.load_parameters(bench()).status, CommandStatus::RejectedState);  // in FAULT
}

TEST(DriveController, OverCurrentTripCoastsAndClearsOnlyWhenGone) {
  Rig rig(bench());
  (void)rig.drive.enable();
  (void)rig.drive.set_setpoint(1.0F);
  rig.run(20);
  rig.hal.faults.over_current = true;
  rig.run(1);
  EXPECT_EQ(rig.drive.state(), DriveState::Fault);
  EXPECT_EQ(rig.drive.fault(), FaultCode::OverCurrentTrip);
  EXPECT_FALSE(rig.hal.power.on);
  EXPECT_EQ(rig.hal.dac.code, 0);
  EXPECT_EQ(rig.drive.clear_faults(), CommandStatus::RejectedCauseActive);
  rig.hal.faults.over_current = false;
  EXPECT_EQ(rig.drive.clear_faults(), CommandStatus::Accepted);
  EXPECT_EQ(rig.drive.state(), DriveState::Disabled);
}

// A power stage behind a gate driver (hal/odrive_v3/power_stage.hpp): it may fail to come up,
// and it latches its own trip until the drive releases it.
struct GateDriverFaults {
  bool ready = true;
  bool cause = false;    // the over-current itself
  bool latched = false;  // the gate driver's latch: nFAULT low
  int releases = 0;
  [[nodiscard]] bool over_current_trip() const { return latched || cause; }
  [[nodiscard]] bool power_stage_ready() const { return ready; }
  void clear_latched_trip() {
    ++releases;
    latched = cause;
  }
};

struct GateDriverHal : HostHal {
  GateDriverFaults& fault_inputs() { return gate_driver; }
  GateDriverFaults gate_driver;
};

TEST(DriveController, APowerStageThatNeverCameUpLatchesItsOwnFaultNotATrip) {
  GateDriverHal hal;
  hal.gate_driver.ready = false;
  DriveController<GateDriverHal> drive{hal};
  ASSERT_EQ(drive.load_parameters(bench()).status, CommandStatus::Accepted);
  (void)drive.enable();
  drive.step();
  EXPECT_EQ(drive.fault(), FaultCode::PowerStageNotReady);
  EXPECT_FALSE(hal.power.on);
  EXPECT_EQ(drive.clear_faults(), CommandStatus::RejectedCauseActive);
  EXPECT_EQ(hal.gate_driver.releases, 0);  // not a trip: nothing to release
  hal.gate_driver.ready = true;
  EXPECT_EQ(drive.clear_faults(), CommandStatus::Accepted);
}

TEST(DriveController, ClearFaultsReleasesTheGateDriversLatchedTrip) {
  GateDriverHal hal;
  DriveController<GateDriverHal> drive{hal};
  ASSERT_EQ(drive.load_parameters(bench()).status, CommandStatus::Accepted);
  (void)drive.enable();
  drive.step();
  hal.gate_driver.cause = true;
  hal.gate_driver.latched = true;
  drive.step();
  ASSERT_EQ(drive.fault(), FaultCode::OverCurrentTrip);
  EXPECT_EQ(drive.clear_faults(), CommandStatus::RejectedCauseActive);  // still over-current
  EXPECT_EQ(hal.gate_driver.releases, 1);
  hal.gate_driver.cause = false;  // gone, but the latch holds nFAULT low until released
  EXPECT_EQ(drive.clear_faults(), CommandStatus::Accepted);
  EXPECT_EQ(hal.gate_driver.releases, 2);
  EXPECT_EQ(drive.state(), DriveState::Disabled);
}

TEST(DriveController, EncoderJumpBeyondThePhysicalSpeed) {
  Rig rig(bench());
  (void)rig.drive.enable();
  rig.run(2);
  rig.hal.motor.counts += 5000U;  // ~3.5 nominal displacements in 2.5 ms
  rig.drive.step();
  EXPECT_EQ(rig.drive.fault(), FaultCode::MotorEncoderJump);
  EXPECT_FALSE(rig.hal.power.on);

  HostHal hal;
  DriveController<HostHal> drive(hal);
  ASSERT_EQ(drive.load_parameters(testing::firmware_set(testing::two_mass_partial_spec())).status,
            CommandStatus::Accepted);
  (void)drive.enable();
  drive.step();
  hal.load.counts -= 5000U;
  drive.step();
  EXPECT_EQ(drive.fault(), FaultCode::LoadEncoderJump);
}

TEST(DriveController, CommandTimeoutStopsThenLatchesHolding) {
  ParameterSet p = bench();
  p.command_timeout = 0.05F;
  p.fault_action = FaultAction::ControlledStop;
  seal(p);
  Rig rig(p);
  (void)rig.drive.enable();
  (void)rig.drive.set_setpoint(0.5F);
  rig.run(19);
  EXPECT_EQ(rig.drive.state(), DriveState::Running);
  for (int k = 0; k < 19; ++k) {  // valid set points feed the watchdog
    EXPECT_EQ(rig.drive.set_setpoint(0.5F), CommandStatus::Accepted);
    rig.run(1);
  }
  EXPECT_EQ(rig.drive.state(), DriveState::Running);
  EXPECT_EQ(rig.drive.set_setpoint(std::nanf("")), CommandStatus::RejectedValue);  // no feed
  rig.run(25);
  EXPECT_EQ(rig.drive.state(), DriveState::Stopping);
  rig.run(400);
  EXPECT_EQ(rig.drive.state(), DriveState::Fault);
  EXPECT_EQ(rig.drive.fault(), FaultCode::CommandTimeout);
  EXPECT_TRUE(rig.hal.power.on);  // holding
  const double held = rig.plant.x(1);
  rig.run(100);
  EXPECT_NEAR(rig.plant.x(1), held, 2.0 / 1440.0);
  EXPECT_NEAR(rig.plant.x(0), 0.0, 1e-3);
  EXPECT_EQ(rig.drive.clear_faults(), CommandStatus::Accepted);
  EXPECT_FALSE(rig.hal.power.on);
}

TEST(DriveController, TravelLimit) {
  ParameterSet p = bench();
  p.travel_min = -0.5F;
  p.travel_max = 0.5F;
  p.fault_action = FaultAction::Coast;
  seal(p);
  HostHal hal;
  DriveController<HostHal> drive(hal);
  ASSERT_EQ(drive.load_parameters(p).status, CommandStatus::Accepted);
  (void)drive.enable();
  EXPECT_EQ(drive.set_setpoint(0.8F), CommandStatus::RejectedValue);
  EXPECT_EQ(drive.state(), DriveState::Ready);
  for (int k = 0; k < 60 && drive.state() != DriveState::Fault; ++k) {
    hal.motor.counts += 14U;  // pushed slowly out of the travel (0.5 = 720 counts)
    drive.step();
  }
  EXPECT_EQ(drive.fault(), FaultCode::TravelLimit);
  EXPECT_FALSE(hal.power.on);
  EXPECT_EQ(drive.clear_faults(), CommandStatus::RejectedCauseActive);
  for (int k = 0; k < 5; ++k) {
    hal.motor.counts -= 14U;
    drive.step();
  }
  EXPECT_EQ(drive.clear_faults(), CommandStatus::Accepted);
}

TEST(DriveController, ControlStepOverrun) {
  ParameterSet p = bench();
  p.fault_action = FaultAction::Coast;
  seal(p);
  Rig rig(p);
  (void)rig.drive.enable();
  rig.hal.clock.advance_per_read = 1'000'000;  // 1 ms per reading: 1 ms per step
  rig.run(5);
  EXPECT_EQ(rig.drive.state(), DriveState::Ready);
  EXPECT_EQ(rig.drive.telemetry().timing.last_ticks, 1'000'000U);
  rig.hal.clock.advance_per_read = 3'000'000;  // 3 ms > T_E
  rig.run(1);
  EXPECT_EQ(rig.drive.fault(), FaultCode::ControlStepOverrun);
  EXPECT_EQ(rig.drive.telemetry().timing.overruns, 1U);
  EXPECT_EQ(rig.drive.telemetry().timing.max_ticks, 3'000'000U);
  EXPECT_FLOAT_EQ(rig.drive.telemetry().timing.mean_ticks(), (5 * 1e6F + 3e6F) / 6.0F);
}

TEST(DriveController, ControlledStopCommandEndsReadyAndHolding) {
  Rig rig(bench());
  (void)rig.drive.enable();
  (void)rig.drive.set_setpoint(20.0F);
  rig.run(60);  // accelerating in current limitation
  ASSERT_GT(rig.plant.x(0), 0.3);
  EXPECT_EQ(rig.drive.controlled_stop(), CommandStatus::Accepted);
  EXPECT_EQ(rig.drive.set_setpoint(20.0F), CommandStatus::RejectedState);
  rig.run(600);
  EXPECT_EQ(rig.drive.state(), DriveState::Ready);
  EXPECT_LT(std::abs(rig.plant.x(0)), 1e-3);
  EXPECT_LT(rig.plant.x(1), 19.0);  // stopped short of the set point
}

TEST(DriveController, SetpointSequence) {
  Rig rig(bench());
  (void)rig.drive.enable();
  EXPECT_EQ(rig.drive.queue_setpoint(40, 0.02F), CommandStatus::Accepted);  // 0.1 s
  EXPECT_EQ(rig.drive.queue_setpoint(200, -0.02F), CommandStatus::Accepted);
  EXPECT_EQ(rig.drive.queue_setpoint(160, 0.0F), CommandStatus::RejectedValue);  // order
  rig.run(39);
  EXPECT_EQ(rig.drive.state(), DriveState::Ready);
  rig.run(2);
  EXPECT_EQ(rig.drive.state(), DriveState::Running);
  EXPECT_FLOAT_EQ(rig.drive.telemetry().reference, 0.02F);
  rig.run(400);
  EXPECT_FLOAT_EQ(rig.drive.telemetry().reference, -0.02F);
  EXPECT_NEAR(rig.plant.x(1), -0.02, 2.0 / 1440.0);
}

// The clock is a step count: after weeks of service (10^9 steps of 2.5 ms are 29 days) the
// command watchdog and the set-point queue act at exactly the step they act at after boot;
// with a float time in seconds they drifted by whole steps after hours.
class DriveClock : public ::testing::TestWithParam<StepCount> {};

TEST_P(DriveClock, WatchdogAndQueueActAtTheirExactStepHoweverLongTheDriveRan) {
  ParameterSet p = bench();
  p.command_timeout = 0.05F;  // 20 steps of 2.5 ms
  p.fault_action = FaultAction::Coast;
  seal(p);
  Rig rig(p);
  const StepCount start = GetParam();
  rig.drive.set_clock(start);
  (void)rig.drive.enable();
  EXPECT_EQ(rig.drive.queue_setpoint(start + 40, 0.02F), CommandStatus::Accepted);
  rig.run(40);
  EXPECT_EQ(rig.drive.state(), DriveState::Ready);
  EXPECT_EQ(rig.drive.telemetry().step, start + 40);
  rig.run(1);  // the clock reads start + 40 in this step: the set point applies now
  EXPECT_EQ(rig.drive.state(), DriveState::Running);
  EXPECT_FLOAT_EQ(rig.drive.telemetry().reference, 0.02F);
  rig.run(20);  // 20 steps since the last feed: not yet more than the timeout
  EXPECT_EQ(rig.drive.state(), DriveState::Running);
  rig.run(1);
  EXPECT_EQ(rig.drive.state(), DriveState::Fault);
  EXPECT_EQ(rig.drive.fault(), FaultCode::CommandTimeout);
}

INSTANTIATE_TEST_SUITE_P(AfterBootAndAfterWeeks, DriveClock,
                         ::testing::Values(StepCount{0}, StepCount{1000000000},
                                           StepCount{4294967296U - 30U}, StepCount{1} << 52U));

TEST(DriveController, DacCodeQuantizesAndSaturates) {
  Rig rig(bench());
  (void)rig.drive.enable();
  (void)rig.drive.set_setpoint(25.0F);
  rig.run(1);
  // w_1 = k_i i_max = 1 in current limitation: 1 / 1.25 of the 12-bit range.
  EXPECT_EQ(rig.hal.dac.code, std::lround(1.0 / 1.25 * 2047));
  EXPECT_EQ(rig.drive.telemetry().limit_flags & kCurrentLimitActive, kCurrentLimitActive);
}

// --- identification (identification_set.hpp) ------------------------------------------------

// The centring: with the bench's 1 / (T_m T_theta) = 570, 58 rad/s and damping 0.3.
IdentificationSet identification(float duration) {
  return identification::steps_experiment({.duration = duration, .travel = 0.2F, .period = 0.2F});
}

TEST(DriveController, IdentificationRunsItsDurationThenHoldsReady) {
  Rig rig(bench());
  (void)rig.drive.enable();
  rig.run(4);
  ASSERT_EQ(rig.drive.identify(identification(0.5F)).status, CommandStatus::Accepted);
  EXPECT_EQ(rig.drive.state(), DriveState::Identifying);
  EXPECT_EQ(rig.drive.set_setpoint(0.01F), CommandStatus::RejectedState);  // not now
  int excited = 0;
  double peak = 0.0;
  for (int k = 0; k < 400 && rig.drive.state() == DriveState::Identifying; ++k) {
    rig.run(1);
    excited += rig.drive.telemetry().identification_step ? 1 : 0;
    peak = std::max(peak, std::abs(rig.plant.x(1)));
  }
  EXPECT_EQ(excited, 200);  // 0.5 s of T_E steps, each streamed
  EXPECT_EQ(rig.drive.state(), DriveState::Ready);
  EXPECT_EQ(rig.drive.fault(), FaultCode::None);
  EXPECT_GT(peak, 0.02);  // the axis moved, inside its window
  EXPECT_LT(peak, 0.2);
  rig.run(400);  // then the controller holds it where the experiment left it
  EXPECT_LT(std::abs(rig.plant.x(0)), 1e-3);
  EXPECT_FALSE(rig.drive.telemetry().identification_step);
}

TEST(DriveController, IdentificationOnlyFromReadyWithAValidSet) {
  Rig rig(bench());
  EXPECT_EQ(rig.drive.identify(identification(1.0F)).status, CommandStatus::RejectedState);
  (void)rig.drive.enable();
  IdentificationSet bad = identification(1.0F);
  bad.speed_limit = -1.0F;
  seal(bad);
  const auto refused = rig.drive.identify(bad);
  EXPECT_EQ(refused.status, CommandStatus::RejectedValue);
  EXPECT_EQ(refused.field, IdentificationField::SpeedLimit);
  EXPECT_EQ(rig.drive.state(), DriveState::Ready);
  (void)rig.drive.set_setpoint(0.01F);
  EXPECT_EQ(rig.drive.identify(identification(1.0F)).status, CommandStatus::RejectedState);
}

TEST(DriveController, IdentificationLeavingItsWindowStopsWithItsFault) {
  struct Case {
    FaultCode fault;
    float travel, speed_limit;
  };
  for (const Case c : {Case{FaultCode::IdentificationTravel, 0.01F, 0.9F},
                       Case{FaultCode::IdentificationSpeed, 0.2F, 0.01F}}) {
    ParameterSet p = bench();
    p.fault_action = FaultAction::Coast;  // the experiment's abort stops under control anyway
    seal(p);
    Rig rig(p);
    (void)rig.drive.enable();
    IdentificationSet s = identification(2.0F);
    s.travel = c.travel;
    s.speed_limit = c.speed_limit;
    seal(s);
    ASSERT_EQ(rig.drive.identify(s).status, CommandStatus::Accepted);
    for (int k = 0; k < 800 && rig.drive.state() == DriveState::Identifying; ++k) {
      rig.run(1);
    }
    EXPECT_EQ(rig.drive.state(), DriveState::Stopping) << name_of(c.fault);
    EXPECT_TRUE(rig.hal.power.on);
    rig.run(800);
    EXPECT_EQ(rig.drive.state(), DriveState::Fault);
    EXPECT_EQ(rig.drive.fault(), c.fault);
    EXPECT_TRUE(rig.hal.power.on) << "holding";
    EXPECT_LT(std::abs(rig.plant.x(0)), 1e-3);
  }
}

TEST(DriveController, IdentificationStoppedByTheHostEndsReady) {
  Rig rig(bench());
  (void)rig.drive.enable();
  ASSERT_EQ(rig.drive.identify(identification(2.0F)).status, CommandStatus::Accepted);
  rig.run(50);
  EXPECT_EQ(rig.drive.controlled_stop(), CommandStatus::Accepted);
  rig.run(1);
  EXPECT_FALSE(rig.drive.telemetry().identification_step);
  rig.run(800);
  EXPECT_EQ(rig.drive.state(), DriveState::Ready);
  EXPECT_EQ(rig.drive.fault(), FaultCode::None);
}

TEST(DriveController, IdentificationCurrentStaysWithinTheLimit) {
  const ParameterSet p = bench();
  const float limit = p.gains.k_i * p.i_max;
  Rig rig(p);
  (void)rig.drive.enable();
  IdentificationSet s = identification(1.0F);
  s.amplitude = limit;  // the centring adds to it: clamped
  s.travel = 0.5F;
  seal(s);
  ASSERT_EQ(rig.drive.identify(s).status, CommandStatus::Accepted);
  bool limited = false;
  while (rig.drive.state() == DriveState::Identifying) {
    rig.run(1);
    EXPECT_LE(std::abs(rig.drive.telemetry().control.w1), limit);
    limited = limited || (rig.drive.telemetry().limit_flags & kCurrentLimitActive) != 0;
  }
  EXPECT_TRUE(limited);
  EXPECT_EQ(rig.drive.fault(), FaultCode::None);
}

}  // namespace
}  // namespace slimo::firmware
