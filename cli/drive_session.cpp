#include "cli/drive_session.hpp"

#include <stdexcept>
#include <string_view>

#include <fmt/format.h>

#include "can/bus_factory.hpp"
#include "can/protocol_catalog.hpp"
#include "cli/identification_run.hpp"
#include "firmware/protocol/signal_codec.hpp"

namespace slimo::cli {

namespace {

namespace fw = firmware::protocol;

constexpr std::chrono::milliseconds kAnswerTimeout(1000);
// How long status() waits for a heartbeat: several of the protocol's periods.
constexpr std::chrono::milliseconds kHeartbeatWait(500);

// The interface a log of the bus names: a SocketCAN interface's own, else can0 (as a log of the
// SIL names it).
std::string log_interface(const std::string& bus) {
  constexpr std::string_view kSocketCan = "socketcan:";
  return bus.starts_with(kSocketCan) ? bus.substr(kSocketCan.size()) : std::string("can0");
}

}  // namespace

DriveSession::DriveSession(const std::string& bus, int node, const std::string& candump)
    : spec_(bus), opened_(can::open_bus(bus)), bus_(opened_.get()) {
  if (!candump.empty()) {
    bus_ =
        &recording_.emplace(*opened_, candump, log_interface(bus), can::RecordingBus::Stamp::Wall);
  }
  requests_.node_id = static_cast<std::uint8_t>(node);
  can::await_controller(*bus_, requests_);
  // Once it answers, a drive on a slow link (a serial adapter, a loaded host) is given longer
  // for each answer (a commit checks and stores the whole set) than the wait for it to come up.
  requests_.timeout = kAnswerTimeout;
}

void DriveSession::command(fw::DriveCommandAction action, firmware::DriveState state) {
  const auto reached =
      can::ask(*bus_, requests_, fw::Command::DriveCommand,
               can::RawSignals{static_cast<std::int64_t>(action)}, fw::Command::Heartbeat, 0, {},
               [state](const fw::DecodedFrame& d) {
                 return d.integer(fw::signal::Heartbeat::state) == static_cast<std::int64_t>(state);
               });
  if (!reached) {
    throw std::runtime_error(fmt::format(
        "the drive (node {}) on {} did not become {} when asked: `slimo monitor --bus {}` "
        "shows its state and fault",
        requests_.node_id, spec_, name_of(state), spec_));
  }
}

bool DriveSession::receive(can::BusFrame& f, std::chrono::milliseconds quiet,
                           const std::string& during) {
  bool got = false;
  try {
    got = bus_->receive(f, quiet);
  } catch (const std::runtime_error& e) {
    throw ExperimentFailed(fmt::format("the link to the drive failed {}: {}", during, e.what()));
  }
  fw::DecodedFrame d;
  // A bus hands a node the others' frames only (SocketCAN, SLCAN, UDP drop one's own): a
  // request to the drive seen here is another host's.
  if (got && fw::decode(f.frame, requests_.node_id, d) == fw::FrameStatus::Accepted &&
      can::source_of(*d.message).sender == "Host") {
    throw ExperimentFailed(fmt::format(
        "another host on {} sent the drive (node {}) a {} frame {}: the run is not this "
        "session's alone, and its result would not be the axis'; stop the other host (`slimo "
        "monitor --bus {}` shows who is on the bus) and run again",
        spec_, requests_.node_id, can::source_of(*d.message).name, during, spec_));
  }
  return got;
}

fw::DecodedFrame DriveSession::next(std::chrono::milliseconds quiet, const std::string& during) {
  can::BusFrame f;
  for (;;) {
    if (!receive(f, quiet, during)) {
      throw ExperimentFailed(
          fmt::format("the drive fell silent {} ({} ms without a frame)", during, quiet.count()));
    }
    fw::DecodedFrame d;
    if (fw::decode(f.frame, requests_.node_id, d) == fw::FrameStatus::Accepted) {
      return d;
    }
  }
}

std::optional<DriveSession::Status> DriveSession::status() {
  namespace H = fw::signal::Heartbeat;
  const auto deadline = std::chrono::steady_clock::now() + kHeartbeatWait;
  can::BusFrame f;
  while (std::chrono::steady_clock::now() < deadline &&
         receive(f, std::chrono::milliseconds(100), "before the run")) {
    fw::DecodedFrame d;
    if (fw::decode(f.frame, requests_.node_id, d) == fw::FrameStatus::Accepted &&
        d.message->command == static_cast<std::uint8_t>(fw::Command::Heartbeat)) {
      return Status{static_cast<firmware::DriveState>(d.integer(H::state)),
                    static_cast<firmware::FaultCode>(d.integer(H::fault))};
    }
  }
  return std::nullopt;
}

std::optional<firmware::FaultCode> DriveSession::clear_old_fault(bool clear_faults) {
  auto s = status();
  const auto latched = [&] {
    return s &&
           (s->state == firmware::DriveState::Fault || s->state == firmware::DriveState::Stopping);
  };
  if (!latched()) {
    return std::nullopt;
  }
  if (!clear_faults) {
    throw std::runtime_error(fmt::format(
        "the drive (node {}) on {} is {} with {} ({}) from before: give --clear-faults to clear "
        "it (once its cause is gone), or see it with `slimo monitor --bus {}`",
        requests_.node_id, spec_, name_of(s->state), name_of(s->fault), static_cast<int>(s->fault),
        spec_));
  }
  const firmware::FaultCode fault = s->fault;
  // A controlled stop ends in FAULT once the axis stands (the heartbeats say when).
  for (int beat = 0; beat < 50 && s && s->state == firmware::DriveState::Stopping; ++beat) {
    s = status();
  }
  command(fw::DriveCommandAction::ClearFaults, firmware::DriveState::Disabled);
  return fault;
}

void DriveSession::close() {
  if (recording_) {
    recording_->close();
  }
}

}  // namespace slimo::cli
