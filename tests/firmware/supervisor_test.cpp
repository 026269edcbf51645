// The drive's states, faults, latch and clear rules (firmware/supervisor.hpp).
#include "firmware/supervisor.hpp"

#include <gtest/gtest.h>

namespace slimo::firmware {
namespace {

using S = DriveState;

Supervisor running() {
  Supervisor s;
  EXPECT_EQ(s.enable(true), CommandStatus::Accepted);
  s.on_setpoint();
  EXPECT_EQ(s.state(), S::Running);
  return s;
}

TEST(Supervisor, EnableNeedsValidParametersAndLeavesDisabledOnly) {
  Supervisor s;
  EXPECT_EQ(s.state(), S::Disabled);
  EXPECT_FALSE(s.bridge_enabled());
  EXPECT_EQ(s.enable(false), CommandStatus::RejectedParameters);
  EXPECT_EQ(s.state(), S::Fault);
  EXPECT_EQ(s.fault(), FaultCode::InvalidParameters);
  EXPECT_FALSE(s.bridge_enabled());
  EXPECT_EQ(s.clear_faults(false), CommandStatus::RejectedCauseActive);
  EXPECT_EQ(s.clear_faults(true), CommandStatus::Accepted);
  EXPECT_EQ(s.state(), S::Disabled);
  EXPECT_EQ(s.enable(true), CommandStatus::Accepted);
  EXPECT_EQ(s.state(), S::Ready);
  EXPECT_TRUE(s.bridge_enabled());
  EXPECT_EQ(s.enable(true), CommandStatus::RejectedState);
}

TEST(Supervisor, ReadyRunningStoppingReady) {
  Supervisor s = running();
  EXPECT_EQ(s.controlled_stop(), CommandStatus::Accepted);
  EXPECT_EQ(s.state(), S::Stopping);
  EXPECT_TRUE(s.bridge_enabled());
  EXPECT_EQ(s.controlled_stop(), CommandStatus::RejectedState);
  s.on_setpoint();  // set points do not end a stop
  EXPECT_EQ(s.state(), S::Stopping);
  s.on_stop_complete();
  EXPECT_EQ(s.state(), S::Ready);
  EXPECT_EQ(s.fault(), FaultCode::None);
  EXPECT_EQ(s.clear_faults(true), CommandStatus::RejectedState);
}

TEST(Supervisor, DisableFromEveryActiveState) {
  for (int from = 0; from < 3; ++from) {
    Supervisor s;
    (void)s.enable(true);
    if (from >= 1) {
      s.on_setpoint();
    }
    if (from == 2) {
      (void)s.controlled_stop();
    }
    EXPECT_EQ(s.disable(), CommandStatus::Accepted);
    EXPECT_EQ(s.state(), S::Disabled) << from;
    EXPECT_FALSE(s.bridge_enabled());
  }
}

TEST(Supervisor, CoastFaultLatchesAndInhibitsTheBridge) {
  for (const FaultCode code :
       {FaultCode::ControlStepOverrun, FaultCode::CommandTimeout, FaultCode::TravelLimit}) {
    Supervisor s = running();
    s.on_fault(code, FaultAction::Coast);
    EXPECT_EQ(s.state(), S::Fault);
    EXPECT_EQ(s.fault(), code);
    EXPECT_FALSE(s.bridge_enabled());
    s.on_fault(FaultCode::CommandTimeout, FaultAction::Coast);  // the first one stays
    EXPECT_EQ(s.fault(), code);
    EXPECT_EQ(s.enable(true), CommandStatus::RejectedState);
    (void)s.disable();
    EXPECT_EQ(s.state(), S::Fault);  // disable does not clear
    EXPECT_EQ(s.clear_faults(true), CommandStatus::Accepted);
    EXPECT_EQ(s.state(), S::Disabled);
  }
}

TEST(Supervisor, ControlledStopFaultStopsThenHoldsAndLatches) {
  Supervisor s = running();
  s.on_fault(FaultCode::CommandTimeout, FaultAction::ControlledStop);
  EXPECT_EQ(s.state(), S::Stopping);
  EXPECT_TRUE(s.bridge_enabled());
  EXPECT_EQ(s.fault(), FaultCode::None);  // not latched until standstill
  s.on_stop_complete();
  EXPECT_EQ(s.state(), S::Fault);
  EXPECT_EQ(s.fault(), FaultCode::CommandTimeout);
  EXPECT_TRUE(s.holding_in_fault());  // holds position with the bridge on
  EXPECT_EQ(s.clear_faults(true), CommandStatus::Accepted);
  EXPECT_EQ(s.state(), S::Disabled);
  EXPECT_FALSE(s.bridge_enabled());
}

TEST(Supervisor, HardwareAndMeasurementFaultsAlwaysCoast) {
  for (const FaultCode code :
       {FaultCode::OverCurrentTrip, FaultCode::MotorEncoderJump, FaultCode::LoadEncoderJump,
        FaultCode::ProcessorFault, FaultCode::PowerStageNotReady}) {
    Supervisor s = running();
    s.on_fault(code, FaultAction::ControlledStop);
    EXPECT_EQ(s.state(), S::Fault);
    EXPECT_EQ(s.fault(), code);
    EXPECT_FALSE(s.bridge_enabled());
  }
  // A controlled stop in progress for a soft fault is cut short by a hardware fault, and
  // the first fault is the one latched.
  Supervisor s = running();
  s.on_fault(FaultCode::TravelLimit, FaultAction::ControlledStop);
  s.on_fault(FaultCode::OverCurrentTrip, FaultAction::ControlledStop);
  EXPECT_EQ(s.state(), S::Fault);
  EXPECT_EQ(s.fault(), FaultCode::TravelLimit);
  EXPECT_FALSE(s.bridge_enabled());
  // Holding in FAULT still coasts on an over-current trip.
  Supervisor h = running();
  h.on_fault(FaultCode::CommandTimeout, FaultAction::ControlledStop);
  h.on_stop_complete();
  ASSERT_TRUE(h.holding_in_fault());
  h.on_fault(FaultCode::OverCurrentTrip, FaultAction::ControlledStop);
  EXPECT_FALSE(h.bridge_enabled());
  EXPECT_EQ(h.fault(), FaultCode::CommandTimeout);
}

TEST(Supervisor, DisableDuringAFaultStopLatchesTheFault) {
  Supervisor s = running();
  s.on_fault(FaultCode::TravelLimit, FaultAction::ControlledStop);
  (void)s.disable();
  EXPECT_EQ(s.state(), S::Fault);
  EXPECT_EQ(s.fault(), FaultCode::TravelLimit);
  EXPECT_FALSE(s.bridge_enabled());
}

TEST(Supervisor, FaultsAreIgnoredWhileDisabled) {
  Supervisor s;
  s.on_fault(FaultCode::OverCurrentTrip, FaultAction::Coast);
  EXPECT_EQ(s.state(), S::Disabled);
  EXPECT_EQ(s.fault(), FaultCode::None);
}

// The decisions the coverage run found untaken (README, "Under the sanitizers").
TEST(Supervisor, NoFaultIsNoEventWhileRunning) {
  Supervisor s = running();
  s.on_fault(FaultCode::None, FaultAction::Coast);
  EXPECT_EQ(s.state(), S::Running);
  EXPECT_EQ(s.fault(), FaultCode::None);
  EXPECT_TRUE(s.bridge_enabled());
}

TEST(Supervisor, ASecondSoftFaultDuringAFaultStopKeepsTheFirst) {
  Supervisor s = running();
  s.on_fault(FaultCode::TravelLimit, FaultAction::ControlledStop);
  s.on_fault(FaultCode::CommandTimeout, FaultAction::ControlledStop);
  EXPECT_EQ(s.state(), S::Stopping);
  s.on_stop_complete();
  EXPECT_EQ(s.state(), S::Fault);
  EXPECT_EQ(s.fault(), FaultCode::TravelLimit);
  EXPECT_TRUE(s.holding_in_fault());
}

TEST(Supervisor, AStopCompleteOutsideAStopChangesNothing) {
  Supervisor s = running();
  s.on_stop_complete();
  EXPECT_EQ(s.state(), S::Running);
  Supervisor f = running();
  f.on_fault(FaultCode::TravelLimit, FaultAction::Coast);
  f.on_stop_complete();
  EXPECT_EQ(f.state(), S::Fault);
  EXPECT_FALSE(f.bridge_enabled());
}

TEST(Supervisor, IdentifyingOnlyFromReadyAndBackToReady) {
  Supervisor s;
  EXPECT_EQ(s.identify(), CommandStatus::RejectedState);  // disabled
  EXPECT_EQ(s.enable(true), CommandStatus::Accepted);
  EXPECT_EQ(s.identify(), CommandStatus::Accepted);
  EXPECT_TRUE(s.identifying());
  EXPECT_TRUE(s.controlling());
  s.on_setpoint();  // a set point does not interrupt it
  EXPECT_EQ(s.state(), S::Identifying);
  s.on_identification_end();
  EXPECT_EQ(s.state(), S::Ready);
  EXPECT_EQ(running().identify(), CommandStatus::RejectedState);
}

TEST(Supervisor, AnIdentificationStopsForTheHostOrAFault) {
  Supervisor s;
  (void)s.enable(true);
  (void)s.identify();
  EXPECT_EQ(s.controlled_stop(), CommandStatus::Accepted);
  EXPECT_EQ(s.state(), S::Stopping);
  s.on_stop_complete();
  EXPECT_EQ(s.state(), S::Ready);
  (void)s.identify();
  s.on_fault(FaultCode::IdentificationTravel, FaultAction::ControlledStop);
  EXPECT_EQ(s.state(), S::Stopping);
  s.on_identification_end();  // too late: the stop goes on
  EXPECT_EQ(s.state(), S::Stopping);
  s.on_stop_complete();
  EXPECT_EQ(s.state(), S::Fault);
  EXPECT_EQ(s.fault(), FaultCode::IdentificationTravel);
  Supervisor d;
  (void)d.enable(true);
  (void)d.identify();
  EXPECT_EQ(d.disable(), CommandStatus::Accepted);
  EXPECT_EQ(d.state(), S::Disabled);
  EXPECT_FALSE(d.bridge_enabled());
}

TEST(Supervisor, StableNamesAndCodes) {
  EXPECT_EQ(static_cast<int>(FaultCode::ControlStepOverrun), 1);
  EXPECT_EQ(static_cast<int>(FaultCode::MotorEncoderJump), 2);
  EXPECT_EQ(static_cast<int>(FaultCode::LoadEncoderJump), 3);
  EXPECT_EQ(static_cast<int>(FaultCode::OverCurrentTrip), 4);
  EXPECT_EQ(static_cast<int>(FaultCode::CommandTimeout), 5);
  EXPECT_EQ(static_cast<int>(FaultCode::InvalidParameters), 6);
  EXPECT_EQ(static_cast<int>(FaultCode::TravelLimit), 7);
  EXPECT_EQ(static_cast<int>(FaultCode::IdentificationTravel), 10);
  EXPECT_EQ(static_cast<int>(FaultCode::IdentificationSpeed), 11);
  EXPECT_EQ(static_cast<int>(FaultCode::PowerStageNotReady), 12);
  EXPECT_EQ(static_cast<int>(S::Identifying), 5);
  EXPECT_EQ(name_of(S::Stopping), "STOPPING");
  EXPECT_EQ(name_of(S::Identifying), "IDENTIFYING");
  EXPECT_EQ(name_of(FaultCode::OverCurrentTrip), "over-current trip");
  EXPECT_EQ(name_of(FaultCode::PowerStageNotReady), "power stage not ready");
}

}  // namespace
}  // namespace slimo::firmware
