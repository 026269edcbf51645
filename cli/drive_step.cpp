#include "cli/drive_step.hpp"

#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "can/drive_requests.hpp"
#include "cli/drive_session.hpp"
#include "cli/identification_run.hpp"
#include "firmware/protocol/signal_codec.hpp"
#include "sil/metrics.hpp"

namespace slimo::cli {

namespace {

namespace fw = firmware::protocol;

constexpr std::chrono::milliseconds kQuiet(2000);  // the drive's frames come every T_E
// The set point is sent again this often: the command watchdog of a RUNNING drive
// (command_timeout) expects a valid one within its timeout.
constexpr int kSetpointRepeatSteps = 20;

void send_setpoint(DriveSession& session, double theta_c) {
  can::send_request(
      session.bus(), session.node(), fw::Command::PositionSetpoint,
      can::RawSignals{fw::raw_of(fw::message_of(fw::Command::PositionSetpoint)->signals[0],
                                 static_cast<float>(theta_c))},
      0);
}

bool is(const fw::DecodedFrame& d, fw::Command c) {
  return d.message->command == static_cast<std::uint8_t>(c);
}

}  // namespace

sil::SimulationResult drive_step(const DriveStepRequest& r,
                                 const std::function<void(const sil::TraceRow&)>& on_row) {
  namespace T = fw::signal::Telemetry;
  namespace H = fw::signal::Heartbeat;
  DriveSession session(r.bus, r.node, r.candump);
  can::download_parameters(session.bus(), session.requests(), r.set, {});
  session.command(fw::DriveCommandAction::Enable, firmware::DriveState::Ready);
  // Telemetry at every step: a period shorter than T_E is one frame per step.
  can::send_request(session.bus(), session.node(), fw::Command::TelemetryConfig, can::RawSignals{1},
                    0);
  fw::DecodedFrame d = session.next(kQuiet, "before the step");
  while (!is(d, fw::Command::Telemetry)) {
    d = session.next(kQuiet, "before the step");
  }
  const double theta_0 = static_cast<double>(d.value(T::position));
  const double theta_c = theta_0 + r.step;
  send_setpoint(session, theta_c);

  sil::MetricsSetup setup;
  setup.setpoints = {{0.0, r.step}};
  setup.counts_per_unit = r.N_cap;
  setup.current_limit = static_cast<double>(r.set.gains.k_i * r.set.i_max);
  setup.duration = r.duration;
  sil::MetricsAccumulator metrics(setup);
  sil::SimulationResult result;
  const double T_E = static_cast<double>(r.set.T_E);
  const auto steps = static_cast<long>(std::lround(r.duration / T_E));
  const double k_i = static_cast<double>(r.set.gains.k_i);
  long k = 0;
  while (k < steps) {
    d = session.next(kQuiet, fmt::format("{:.4g} s into the step", static_cast<double>(k) * T_E));
    if (is(d, fw::Command::Heartbeat)) {
      const auto state = static_cast<firmware::DriveState>(d.integer(H::state));
      result.final_state = state;
      if (state == firmware::DriveState::Fault) {
        result.faults.push_back(
            {static_cast<double>(k) * T_E, static_cast<firmware::FaultCode>(d.integer(H::fault))});
        break;
      }
      continue;
    }
    if (!is(d, fw::Command::Telemetry)) {
      continue;
    }
    ++k;  // the first frame after the set point is its step's
    sil::TraceRow row;
    row.t = static_cast<double>(k) * T_E;
    row.theta = row.theta_M = static_cast<double>(d.value(T::position)) - theta_0;
    row.n = row.n_M = static_cast<double>(d.value(T::speed));
    row.w1 = static_cast<double>(d.value(T::current_reference));
    row.i = row.w1 / k_i;  // the current the analog loop holds (the drive does not measure it)
    metrics.add(row);
    if (on_row) {
      on_row(row);
    }
    if (k % kSetpointRepeatSteps == 0) {
      send_setpoint(session, theta_c);
    }
  }
  result.metrics = metrics.finish(static_cast<double>(k) * T_E);
  // The drive as a bare drive is: no telemetry, disabled (a fault stays latched to be read).
  can::send_request(session.bus(), session.node(), fw::Command::TelemetryConfig, can::RawSignals{0},
                    0);
  if (result.faults.empty()) {
    session.command(fw::DriveCommandAction::Disable, firmware::DriveState::Disabled);
  }
  session.close();
  return result;
}

}  // namespace slimo::cli
