// A host tool's session with a drive on its own axis, over a bus: the connection (recorded as
// a candump log when asked), the drive's node come up, its commands and parameter set, and
// the frames it streams, where a failed link is a failed run, not bad input. The
// identification experiment (drive_experiment.hpp) and the commissioning's verification step
// (drive_step.hpp) run in one.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "can/can_bus.hpp"
#include "can/drive_requests.hpp"
#include "can/recording_bus.hpp"
#include "firmware/parameter_set.hpp"
#include "firmware/protocol/protocol_tables.hpp"
#include "firmware/supervisor.hpp"

namespace slimo::cli {

class DriveSession {
 public:
  // Opens `bus` (recording it to `candump` unless empty) and waits for node `node` to answer.
  DriveSession(const std::string& bus, int node, const std::string& candump);

  [[nodiscard]] can::CanBus& bus() { return *bus_; }
  [[nodiscard]] const can::RequestSettings& requests() const { return requests_; }
  [[nodiscard]] std::uint8_t node() const { return requests_.node_id; }

  // Sends the drive command and waits until the drive's heartbeat says `state`; throws
  // std::runtime_error when it does not.
  void command(firmware::protocol::DriveCommandAction action, firmware::DriveState state);
  // The drive's state and latched fault, from its next heartbeat; none when no heartbeat comes
  // within 0.5 s (a drive without a valid set does not step, and sends none).
  struct Status {
    firmware::DriveState state = firmware::DriveState::Disabled;
    firmware::FaultCode fault = firmware::FaultCode::None;
  };
  [[nodiscard]] std::optional<Status> status();
  // Readies the drive for a run: a fault it latched before is cleared when `clear_faults`
  // (returned, to be said), else refused with its name (std::runtime_error).
  std::optional<firmware::FaultCode> clear_old_fault(bool clear_faults);
  // The next frame, false when none came within `quiet`; throws ExperimentFailed when the link
  // fails, `during` saying what was under way, and when another host addresses the drive (a
  // request to its node that this session did not send: the run is no longer the drive's and
  // this session's alone).
  bool receive(can::BusFrame& f, std::chrono::milliseconds quiet, const std::string& during);
  // The drive's next frame, decoded (another node's, or one the codec refuses, skipped);
  // throws ExperimentFailed as receive() does, and when none comes within `quiet`.
  firmware::protocol::DecodedFrame next(std::chrono::milliseconds quiet, const std::string& during);
  // The end of the log (a full disk: an io::OutputError).
  void close();

 private:
  std::string spec_;
  std::unique_ptr<can::CanBus> opened_;
  std::optional<can::RecordingBus> recording_;
  can::CanBus* bus_ = nullptr;
  can::RequestSettings requests_;
};

}  // namespace slimo::cli
