#include "sil/bus_link.hpp"

#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "can/protocol_catalog.hpp"
#include "firmware/drive_can_node.hpp"
#include "firmware/protocol/sil_bridge_tables.hpp"
#include "sil/simulation_types.hpp"

namespace slimo::sil {

namespace {
namespace fw = firmware::protocol;
namespace bridge = firmware::protocol::sil_bridge;
using Raw = can::RawSignals;

template <typename C>
std::int64_t raw_of(C c, std::uint8_t signal, double value) {
  return fw::raw_of(fw::message_of(c)->signals[signal], static_cast<float>(value));
}

// The low bits of an encoder counter a SilSample carries.
constexpr auto kCountsMask = static_cast<std::uint32_t>(
    bridge::kSilSampleSignals[bridge::signal::SilSample::motor_counts].raw_max);

// The frames only a plant (the time master) sends: seen on the bus, they are another's.
bool sent_by_plant(const fw::DecodedFrame& d) {
  for (const auto c : {bridge::SilBridgeCommand::SilSample, bridge::SilBridgeCommand::SilSpeed,
                       bridge::SilBridgeCommand::SilCurrent, bridge::SilBridgeCommand::SilOpen,
                       bridge::SilBridgeCommand::SilClose}) {
    if (d.message == fw::message_of(c)) {
      return true;
    }
  }
  return false;
}
}  // namespace

std::uint32_t random_run_id() {
  std::random_device entropy;
  std::uniform_int_distribution<std::uint32_t> id(1);
  std::uint32_t run = 0;
  while ((run & 0xFFU) == 0) {  // the tag of the samples is never 0
    run = id(entropy);
  }
  return run;
}

BusLink::BusLink(can::CanBus& bus, const HybridSetup& setup, const BusLinkSettings& settings,
                 std::function<void()> pump, StepCost* cost)
    : bus_(bus, *this), setup_(setup), settings_(settings), pump_(std::move(pump)), cost_(cost) {}

bool BusLink::WatchedBus::receive(can::BusFrame& out, std::chrono::milliseconds timeout) {
  if (!inner_.receive(out, timeout)) {
    return false;
  }
  link_.watch(out.frame);
  return true;
}

// The run ends with its link, normally or not: the controller then serves no more, or starts
// afresh. A destructor cannot report a failure; a controller that missed the close refuses
// the next run and says so.
BusLink::~BusLink() {
  if (opened_ && !closed_) {
    try {
      close_run();
    } catch (const std::exception&) {  // NOLINT(bugprone-empty-catch): see above
    }
  }
}

void BusLink::open_run(std::int64_t time_us) {
  for (int attempt = 0; attempt < settings_.attempts && !opened_; ++attempt) {
    send(bridge::SilBridgeCommand::SilOpen, Raw{settings_.run_id, attempt}, time_us);
    if (pump_) {
      pump_();
    }
    can::BusFrame f;
    while (!opened_ && bus_.receive(f, settings_.timeout)) {
    }
  }
  if (!opened_) {
    throw std::runtime_error(fmt::format(
        "controller node {} does not answer SilOpen after {} attempts: it answers the host's "
        "requests but not the SIL bridge's (another program on the node id?)",
        settings_.node_id, settings_.attempts));
  }
}

void BusLink::close_run() {
  send(bridge::SilBridgeCommand::SilClose, Raw{settings_.run_id},
       static_cast<std::int64_t>(std::llround(now_ * 1e6)));
  if (pump_) {
    pump_();
  }
  can::BusFrame f;
  while (!closed_ && bus_.receive(f, settings_.timeout)) {
  }
}

void BusLink::watch(const fw::CanFrame& f) {
  watched_status_ = can::decode_bus(f, settings_.node_id, watched_);
  if (watched_status_ != fw::FrameStatus::Accepted) {
    return;  // another node's traffic
  }
  const fw::DecodedFrame& d = watched_;
  if (sent_by_plant(d)) {
    throw RunAborted(
        now_, fmt::format("another plant (a second time master) sends {} to controller node {} on "
                          "the bus: stop it, or give each run its own bus (--bus udp:GROUP:PORT)",
                          can::source_of(*d.message).name, settings_.node_id));
  }
  if (d.message == fw::message_of(bridge::SilBridgeCommand::SilRun)) {
    take_run_answer(d);
  }
}

void BusLink::take_run_answer(const fw::DecodedFrame& d) {
  const double t = now_;
  const auto run = static_cast<std::uint32_t>(d.integer(bridge::signal::SilRun::run_id));
  const auto state = static_cast<bridge::SilRunState>(d.integer(bridge::signal::SilRun::state));
  const auto attempt = static_cast<std::size_t>(d.integer(bridge::signal::SilRun::attempt));
  const std::uint8_t node = settings_.node_id;
  switch (state) {
    case bridge::SilRunState::Opened:
      if (run != settings_.run_id) {
        throw RunAborted(t, fmt::format("controller node {} opened run 0x{:08X} of another plant "
                                        "on the bus: give each run its own bus "
                                        "(--bus udp:GROUP:PORT)",
                                        node, run));
      }
      if (answered_.at(attempt)) {
        throw RunAborted(t, fmt::format("two controllers answer as node {} on the bus (both "
                                        "opened this run): stop the one not meant for it",
                                        node));
      }
      answered_.at(attempt) = true;
      opened_ = true;
      return;
    case bridge::SilRunState::Busy:
      throw RunAborted(
          t, run == settings_.run_id
                 ? fmt::format("another plant tries to open a run on controller node {}: stop "
                               "it, or give each run its own bus (--bus udp:GROUP:PORT)",
                               node)
                 : fmt::format("controller node {} serves run 0x{:08X} of another plant (a "
                               "stale controller from an earlier run, or a second plant): "
                               "stop it, or give this run its own bus (--bus udp:GROUP:PORT)",
                               node, run));
    case bridge::SilRunState::Ended:
      throw RunAborted(t, fmt::format("controller node {} served run 0x{:08X} and serves no "
                                      "more: restart it, or run `slimo controller --serve` to "
                                      "serve run after run",
                                      node, run));
    case bridge::SilRunState::Closed:
      if (run == settings_.run_id && !closed_) {
        closed_ = true;
        if (settings_.report != nullptr) {
          *settings_.report = {
              run, true, static_cast<std::uint64_t>(d.integer(bridge::signal::SilRun::foreign))};
        }
      }
      return;
  }
}

void BusLink::check_parameters(std::int64_t time_us) {
  const firmware::ParameterSet running = can::read_parameters(bus_, settings_, time_us, pump_);
  if (running.crc != setup_.parameters.crc) {
    throw std::runtime_error(fmt::format(
        "controller node {} runs another parameter set (CRC 0x{:08X}, this run's 0x{:08X})",
        settings_.node_id, running.crc, setup_.parameters.crc));
  }
}

void BusLink::start(std::int64_t time_us) {
  open_run(time_us);
  if (settings_.download_parameters) {
    can::download_parameters(bus_, settings_, setup_.parameters, pump_);
  }
  check_parameters(time_us);
  send(fw::Command::DriveCommand, Raw{1}, time_us);  // enable
  if (settings_.telemetry) {
    send(fw::Command::TelemetryConfig, Raw{1}, time_us);  // every step (period 1 ms)
  }
  if (setup_.identification) {
    can::start_identification(bus_, settings_, *setup_.identification, pump_);
  }
  started_ = true;
}

// A set point is sent before the step that applies it: the one nearest its time, as the
// firmware's own queue does (t_k + T_E/2 >= t).
void BusLink::send_due_setpoints(double t, std::int64_t time_us) {
  const double half = 0.5 * static_cast<double>(setup_.parameters.T_E);
  while (next_setpoint_ < setup_.setpoints.size() &&
         setup_.setpoints[next_setpoint_].t <= t + half) {
    const double v = setup_.setpoints[next_setpoint_++].value;
    send(fw::Command::PositionSetpoint,
         Raw{raw_of(fw::Command::PositionSetpoint, fw::signal::PositionSetpoint::setpoint, v)},
         time_us);
  }
}

ControllerOutputs BusLink::step(double t, const SensorReadings& in) {
  const auto time_us = static_cast<std::int64_t>(std::llround(t * 1e6));
  now_ = t;
  if (!started_) {
    start(time_us);  // a controller that never opens the run: bad input, before any result
    wall_start_ = std::chrono::steady_clock::now();
  }
  // Once the run is under way, a controller that stops answering or a link that fails (a
  // killed peer, a closed connection) ends the run: its result so far, and the verdict
  // "aborted" with the reason, rather than an error that loses what ran.
  try {
    return exchange(t, time_us, in);
  } catch (const RunAborted&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw RunAborted(
        t, fmt::format("the link to controller node {} failed: {}", settings_.node_id, e.what()));
  }
}

ControllerOutputs BusLink::exchange(double t, std::int64_t time_us, const SensorReadings& in) {
  if (settings_.pace > 0.0) {
    std::this_thread::sleep_until(wall_start_ +
                                  std::chrono::duration_cast<std::chrono::nanoseconds>(
                                      std::chrono::duration<double>(t / settings_.pace)));
  }
  send_due_setpoints(t, time_us);
  ++sequence_;
  // The speed sensors' frame only when the controller reads them: on a serial link (a board
  // in QEMU) every frame costs its bytes.
  const bool sensors = setup_.parameters.speed_source == firmware::SpeedSource::Sensor;
  for (int attempt = 0; attempt < settings_.attempts; ++attempt) {
    if (sensors) {
      send(bridge::SilBridgeCommand::SilSpeed,
           Raw{raw_of(bridge::SilBridgeCommand::SilSpeed, bridge::signal::SilSpeed::motor_speed,
                      in.n_M),
               raw_of(bridge::SilBridgeCommand::SilSpeed, bridge::signal::SilSpeed::load_speed,
                      in.n_L)},
           time_us);
    }
    if (in.current_samples > 0) {  // the current sense's mean, when the run measures it
      send(bridge::SilBridgeCommand::SilCurrent,
           Raw{raw_of(bridge::SilBridgeCommand::SilCurrent,
                      bridge::signal::SilCurrent::mean_current, in.current_mean),
               in.current_samples},
           time_us);
    }
    send(bridge::SilBridgeCommand::SilSample,
         Raw{sequence_, in.motor_counts & kCountsMask, in.load_counts & kCountsMask,
             settings_.run_id & 0xFFU},
         time_us);
    if (pump_) {
      pump_();
    }
    outputs_.identification.reset();  // this step's, if it streams one
    if (await_dac()) {
      return outputs_;
    }
  }
  throw std::runtime_error(fmt::format(
      "no SilDac for sample {} from node {} after {} attempts: is the controller running?",
      sequence_, settings_.node_id, settings_.attempts));
}

bool BusLink::await_dac() {
  can::BusFrame f;
  while (bus_.receive(f, settings_.timeout)) {  // watched: the bridge's frames about runs
    if (watched_status_ != fw::FrameStatus::Accepted) {
      continue;  // another node's traffic
    }
    const fw::DecodedFrame& d = watched_;
    if (d.message == fw::message_of(bridge::SilBridgeCommand::SilDac)) {
      if (d.integer(bridge::signal::SilDac::sequence) != sequence_) {
        continue;  // the answer to an earlier attempt
      }
      outputs_.dac_code = static_cast<std::int32_t>(d.integer(bridge::signal::SilDac::dac_code));
      outputs_.bridge_enabled = d.integer(bridge::signal::SilDac::bridge_enable) != 0;
      if (cost_ != nullptr) {
        cost_->record(static_cast<std::uint32_t>(d.integer(bridge::signal::SilDac::step_ticks)));
      }
      return true;
    }
    take_telemetry(d);
  }
  return false;
}

void BusLink::take_telemetry(const fw::DecodedFrame& d) {
  switch (static_cast<fw::Command>(d.message->command)) {
    case fw::Command::ControllerTelemetry: {
      const auto limiter = d.integer(fw::signal::ControllerTelemetry::active_limiter);
      outputs_.speed_limited = (limiter & 1) != 0;
      outputs_.current_limited = (limiter & 2) != 0;
      break;
    }
    case fw::Command::IntegratorTelemetry:
      outputs_.x_R = static_cast<double>(d.value(fw::signal::IntegratorTelemetry::integrator));
      break;
    case fw::Command::LimiterTelemetry:
      outputs_.e_n =
          static_cast<double>(d.value(fw::signal::LimiterTelemetry::speed_limiter_input));
      outputs_.w_n =
          static_cast<double>(d.value(fw::signal::LimiterTelemetry::speed_limiter_output));
      break;
    case fw::Command::ReferenceTelemetry:
      outputs_.e_1 =
          static_cast<double>(d.value(fw::signal::ReferenceTelemetry::current_limiter_input));
      outputs_.reference = static_cast<double>(d.value(fw::signal::ReferenceTelemetry::reference));
      break;
    case fw::Command::Heartbeat:
      outputs_.state = static_cast<firmware::DriveState>(d.integer(fw::signal::Heartbeat::state));
      outputs_.fault = static_cast<firmware::FaultCode>(d.integer(fw::signal::Heartbeat::fault));
      break;
    case fw::Command::IdentificationSample:
      outputs_.identification = identification_reading(d);
      break;
    case fw::Command::IdentificationCurrent:  // follows its IdentificationSample
      if (outputs_.identification) {
        (void)attach_current(*outputs_.identification, d);
      }
      break;
    default:
      break;  // parameters: not part of the trace
  }
}

}  // namespace slimo::sil
