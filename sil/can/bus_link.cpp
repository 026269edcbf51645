#include "sil/can/bus_link.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "firmware/drive_can_node.hpp"

namespace slimo::can {

namespace {
namespace fw = firmware::protocol;
using Raw = std::array<std::int64_t, fw::kMaxSignals>;

std::int64_t raw_of(fw::Command c, std::uint8_t signal, double value) {
  return fw::raw_of(fw::message_of(c)->signals[signal], static_cast<float>(value));
}
// Sends ParameterRead(index) until its ParameterValue comes; throws after `attempts`.
std::uint32_t read_parameter_word(CanBus& bus, const BusLinkSettings& s, std::uint8_t index,
                                  int attempts, std::int64_t time_us,
                                  const std::function<void()>& pump) {
  for (int attempt = 0; attempt < attempts; ++attempt) {
    const auto value = ask(
        bus, s, fw::Command::ParameterRead, Raw{index}, fw::Command::ParameterValue, time_us, pump,
        [index](const auto& d) { return d.integer(fw::signal::ParameterValue::index) == index; });
    if (value) {
      return static_cast<std::uint32_t>(value->integer(fw::signal::ParameterValue::word));
    }
  }
  throw std::runtime_error(fmt::format(
      "no answer from controller node {} on the bus (parameter word {}): is it running?", s.node_id,
      index));
}

}  // namespace

namespace {

// Sends c and waits for the ParameterStatus it causes; throws unless it is Accepted.
void expect_accepted(CanBus& bus, const BusLinkSettings& settings, fw::Command c, const Raw& raw,
                     const std::function<void()>& pump) {
  const auto status = ask(bus, settings, c, raw, fw::Command::ParameterStatus, 0, pump);
  if (!status) {
    throw std::runtime_error(fmt::format("controller node {} did not answer {}", settings.node_id,
                                         fw::message_of(c)->name));
  }
  const auto result = status->integer(fw::signal::ParameterStatus::result);
  if (result == static_cast<std::int64_t>(fw::ParameterStatusResult::Accepted)) {
    return;
  }
  std::string reason = std::to_string(result);
  for (const auto& v : fw::kParameterStatus_result_values) {
    reason = v.value == result ? v.name : reason;
  }
  throw std::runtime_error(fmt::format("controller node {} refused {}: {} (field {})",
                                       settings.node_id, fw::message_of(c)->name, reason,
                                       status->integer(fw::signal::ParameterStatus::field)));
}

}  // namespace

void download_parameters(CanBus& bus, const BusLinkSettings& settings,
                         const firmware::ParameterSet& set, const std::function<void()>& pump) {
  std::array<std::uint32_t, firmware::kParameterWords> words{};
  std::memcpy(words.data(), &set, sizeof(set));
  expect_accepted(bus, settings, fw::Command::ParameterUnlock, Raw{firmware::kParameterUnlockKey},
                  pump);
  for (std::uint8_t k = 0; k < firmware::kParameterWords; ++k) {
    expect_accepted(bus, settings, fw::Command::ParameterWrite, Raw{k, words[k]}, pump);
  }
  expect_accepted(bus, settings, fw::Command::ParameterCommit, Raw{set.crc}, pump);
}

std::optional<fw::DecodedFrame> ask(CanBus& bus, const BusLinkSettings& settings, fw::Command c,
                                    const Raw& raw, fw::Command answer, std::int64_t time_us,
                                    const std::function<void()>& pump,
                                    const std::function<bool(const fw::DecodedFrame&)>& wanted) {
  BusFrame request{time_us, {}};
  if (!fw::encode_raw(c, settings.node_id, raw, request.frame)) {
    throw std::runtime_error(
        fmt::format("a value of {} is outside its range on the bus", fw::message_of(c)->name));
  }
  bus.send(request);
  if (pump) {
    pump();
  }
  BusFrame f;
  while (bus.receive(f, settings.timeout)) {
    fw::DecodedFrame d;
    if (fw::decode(f.frame, settings.node_id, d) == fw::FrameStatus::Accepted &&
        d.message->command == static_cast<std::uint8_t>(answer) && (!wanted || wanted(d))) {
      return d;
    }
  }
  return std::nullopt;
}

void await_controller(CanBus& bus, const BusLinkSettings& settings) {
  (void)read_parameter_word(bus, settings, 0, settings.startup_attempts, 0, {});
}

BusLink::BusLink(CanBus& bus, const sil::HybridSetup& setup, const BusLinkSettings& settings,
                 std::function<void()> pump, StepCost* cost)
    : bus_(bus), setup_(setup), settings_(settings), pump_(std::move(pump)), cost_(cost) {}

void BusLink::send(fw::Command c, const Raw& raw, std::int64_t time_us) {
  BusFrame f{time_us, {}};
  if (!fw::encode_raw(c, settings_.node_id, raw, f.frame)) {
    throw std::runtime_error(
        fmt::format("a value of {} is outside its range on the bus", fw::message_of(c)->name));
  }
  bus_.send(f);
}

void BusLink::read_parameters(std::int64_t time_us) {
  std::array<std::uint32_t, firmware::kParameterWords> words{};
  for (std::uint8_t k = 0; k < firmware::kParameterWords; ++k) {
    words[k] = read_parameter_word(bus_, settings_, k, settings_.attempts, time_us, pump_);
  }
  firmware::ParameterSet running{};
  std::memcpy(&running, words.data(), sizeof(running));
  if (running.crc != setup_.parameters.crc) {
    throw std::runtime_error(fmt::format(
        "controller node {} runs another parameter set (CRC 0x{:08X}, this run's 0x{:08X})",
        settings_.node_id, running.crc, setup_.parameters.crc));
  }
}

void BusLink::start(std::int64_t time_us) {
  if (settings_.download_parameters) {
    download_parameters(bus_, settings_, setup_.parameters, pump_);
  }
  read_parameters(time_us);
  send(fw::Command::DriveCommand, Raw{1}, time_us);     // enable
  send(fw::Command::TelemetryConfig, Raw{1}, time_us);  // every step (period 1 ms)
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

sil::ControllerOutputs BusLink::step(double t, const sil::SensorReadings& in) {
  const auto time_us = static_cast<std::int64_t>(std::llround(t * 1e6));
  if (!started_) {
    start(time_us);
    wall_start_ = std::chrono::steady_clock::now();
  }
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
      send(fw::Command::SilSpeed,
           Raw{raw_of(fw::Command::SilSpeed, fw::signal::SilSpeed::motor_speed, in.n_M),
               raw_of(fw::Command::SilSpeed, fw::signal::SilSpeed::load_speed, in.n_L)},
           time_us);
    }
    send(fw::Command::SilSample,
         Raw{sequence_, in.motor_counts & 0xFFFFFFU, in.load_counts & 0xFFFFFFU}, time_us);
    if (pump_) {
      pump_();
    }
    if (await_dac()) {
      return outputs_;
    }
  }
  throw std::runtime_error(fmt::format(
      "no SilDac for sample {} from node {} after {} attempts: is the controller running?",
      sequence_, settings_.node_id, settings_.attempts));
}

bool BusLink::await_dac() {
  BusFrame f;
  while (bus_.receive(f, settings_.timeout)) {
    fw::DecodedFrame d;
    if (fw::decode(f.frame, settings_.node_id, d) != fw::FrameStatus::Accepted) {
      continue;  // another node's traffic
    }
    if (d.message->command == static_cast<std::uint8_t>(fw::Command::SilDac)) {
      if (d.integer(fw::signal::SilDac::sequence) != sequence_) {
        continue;  // the answer to an earlier attempt
      }
      outputs_.dac_code = static_cast<std::int32_t>(d.integer(fw::signal::SilDac::dac_code));
      outputs_.bridge_enabled = d.integer(fw::signal::SilDac::bridge_enable) != 0;
      if (cost_ != nullptr) {
        cost_->record(static_cast<std::uint32_t>(d.integer(fw::signal::SilDac::step_ticks)));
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
    default:
      break;  // heartbeat, parameters: not part of the trace
  }
}

}  // namespace slimo::can
