// A host tool's requests to a drive node on a bus (a bench tool, the SIL's plant, a PIL run):
// a request and its answer, waiting for the node to come up, reading and downloading its
// parameter set. Knows the protocol and the bus, not the simulator.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>

#include "can/can_bus.hpp"
#include "firmware/identification_set.hpp"
#include "firmware/parameter_set.hpp"
#include "firmware/protocol/signal_codec.hpp"

namespace slimo::can {

struct RequestSettings {
  std::uint8_t node_id = 1;
  std::chrono::milliseconds timeout{200};  // per attempt
  int attempts = 10;                       // then the request fails: the node is gone
  int startup_attempts = 50;               // await_controller: the node starting
};

using RawSignals = std::array<std::int64_t, firmware::protocol::kMaxSignals>;

// Encodes message m (raw signals) for the node and sends it stamped time_us; throws when a
// value is outside its signal's range.
void send_message(CanBus& bus, std::uint8_t node_id, const firmware::protocol::MessageDefinition& m,
                  const RawSignals& raw, std::int64_t time_us);
// The same by command, of either definition (protocol::Command, sil_bridge::SilBridgeCommand).
template <typename C>
void send_request(CanBus& bus, std::uint8_t node_id, C c, const RawSignals& raw,
                  std::int64_t time_us) {
  send_message(bus, node_id, *firmware::protocol::message_of(c), raw, time_us);
}

// A request and its answer: sends c (raw signals) to the node, then reads frames until the
// node's `answer` for which `wanted` holds (any, when empty); nothing within the timeout.
// pump lets an in-process controller run.
[[nodiscard]] std::optional<firmware::protocol::DecodedFrame> ask(
    CanBus& bus, const RequestSettings& settings, firmware::protocol::Command c,
    const RawSignals& raw, firmware::protocol::Command answer, std::int64_t time_us,
    const std::function<void()>& pump,
    const std::function<bool(const firmware::protocol::DecodedFrame&)>& wanted = {});

// Waits until the controller node answers on the bus (it may be starting), before a run.
void await_controller(CanBus& bus, const RequestSettings& settings);

// Reads the node's parameter set word by word (ParameterRead -> ParameterValue), as a host
// tool does; throws when the node does not answer.
[[nodiscard]] firmware::ParameterSet read_parameters(CanBus& bus, const RequestSettings& settings,
                                                     std::int64_t time_us,
                                                     const std::function<void()>& pump);

// Downloads a parameter set to the controller (unlock, every word, CRC commit), each frame
// answered by a ParameterStatus; throws with the controller's reason when one is refused.
// pump lets an in-process controller run; empty for one in another process or on a board.
void download_parameters(CanBus& bus, const RequestSettings& settings,
                         const firmware::ParameterSet& set, const std::function<void()>& pump);

// Stages an identification set at the drive (every word) and starts it (the CRC), each frame
// answered by an IdentificationStatus; throws with the drive's reason when one is refused
// (not READY, the field of the set it cannot run).
void start_identification(CanBus& bus, const RequestSettings& settings,
                          const firmware::IdentificationSet& set,
                          const std::function<void()>& pump);

}  // namespace slimo::can
