#include "cli/drive_session.hpp"

#include <stdexcept>
#include <string_view>

#include <fmt/format.h>

#include "can/bus_factory.hpp"
#include "cli/identification_run.hpp"
#include "firmware/protocol/signal_codec.hpp"

namespace slimo::cli {

namespace {

namespace fw = firmware::protocol;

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
  try {
    return bus_->receive(f, quiet);
  } catch (const std::runtime_error& e) {
    throw ExperimentFailed(fmt::format("the link to the drive failed {}: {}", during, e.what()));
  }
}

void DriveSession::close() {
  if (recording_) {
    recording_->close();
  }
}

}  // namespace slimo::cli
