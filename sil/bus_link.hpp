// The plant's side of the SIL bridge over a CAN bus (the plant is the time master): at each
// sampling instant it sends the host's due frames (enable and telemetry at the start, the set
// points when due), then SilSpeed and SilSample, and waits for the controller's SilDac of the
// same sequence number, reading the telemetry that comes before it for the trace. A SilDac
// that does not come within the timeout makes it send the sample again.
//
// A run is one plant's with one controller: it opens with SilOpen (this run's identifier) and
// ends with SilClose when the link goes; a controller that serves another run, or served one
// and serves no more, a second controller answering as the node, or another plant (a second
// time master) on the bus stop the run (RunAborted) with what to do.
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>

#include "can/can_bus.hpp"
#include "can/drive_requests.hpp"
#include "firmware/protocol/signal_codec.hpp"
#include "sil/controller_link.hpp"
#include "sil/hybrid_simulation.hpp"

namespace slimo::sil {

// What the controller reported of the run when it closed it.
struct BridgeReport {
  std::uint32_t run_id = 0;
  bool closed = false;  // the controller answered SilClose
  // Bridge frames of another run, or of none, the controller refused (saturates at 65535).
  std::uint64_t foreign_frames = 0;
};

// The requests' settings (node, timeout, attempts) and the run's own.
struct BusLinkSettings : can::RequestSettings {
  // > 0: virtual time runs at most this many times faster than the wall clock, so that slow
  // listeners (a python-can logger) keep up; 0: as fast as the controller answers.
  double pace = 0.0;
  // Download this run's parameter set to the controller (unlock, words, CRC commit) before
  // reading it back: a board that boots without one (the PIL image).
  bool download_parameters = false;
  // This run's identifier (non-zero, its low byte too: it tags the samples); see
  // random_run_id().
  std::uint32_t run_id = 1;
  BridgeReport* report = nullptr;  // if given: filled when the run closes
  // Ask the controller for its telemetry at every step (the trace's controller signals);
  // false: its heartbeats only, which carry the state and the faults (a run nobody watches).
  bool telemetry = true;
};

// A run identifier chosen at random, valid for BusLinkSettings::run_id.
[[nodiscard]] std::uint32_t random_run_id();

// The cost of the controller's steps, from the SilDac answers' step_ticks (the board's timer).
struct StepCost {
  std::uint64_t steps = 0;
  std::uint64_t total_ticks = 0;
  std::uint32_t max_ticks = 0;
  void record(std::uint32_t ticks) {
    ++steps;
    total_ticks += ticks;
    max_ticks = std::max(max_ticks, ticks);
  }
  [[nodiscard]] double mean_ticks() const {
    return steps == 0 ? 0.0 : static_cast<double>(total_ticks) / static_cast<double>(steps);
  }
};

class BusLink final : public ControllerLink {
 public:
  // pump lets an in-process controller run (its poll); empty for one in another process.
  // cost, if given, accumulates the steps' cost as the answers report it.
  BusLink(can::CanBus& bus, const HybridSetup& setup, const BusLinkSettings& settings,
          std::function<void()> pump, StepCost* cost = nullptr);
  BusLink(const BusLink&) = delete;
  BusLink& operator=(const BusLink&) = delete;
  ~BusLink() override;
  ControllerOutputs step(double t, const SensorReadings& in) override;

 private:
  // One sample out and its answer in, resent up to the attempts the settings allow.
  ControllerOutputs exchange(double t, std::int64_t time_us, const SensorReadings& in);
  void start(std::int64_t time_us);
  // The handshake: SilOpen until the controller answers that it serves this run.
  void open_run(std::int64_t time_us);
  // Ends the run at the controller (SilClose), waiting one timeout for its answer.
  void close_run();
  // Every frame the link receives, whoever reads it (the parameter read too), is seen first
  // by watch(): the controller's answers about runs, and the frames only a plant sends
  // (another time master). Throws RunAborted when the run cannot go on.
  class WatchedBus final : public can::CanBus {
   public:
    WatchedBus(can::CanBus& inner, BusLink& link) : inner_(inner), link_(link) {}
    void send(const can::BusFrame& f) override { inner_.send(f); }
    bool receive(can::BusFrame& out, std::chrono::milliseconds timeout) override;

   private:
    can::CanBus& inner_;
    BusLink& link_;
  };
  // Decodes f into watched_ (each frame once: await_dac reads the same) and acts on it.
  void watch(const firmware::protocol::CanFrame& f);
  void take_run_answer(const firmware::protocol::DecodedFrame& d);
  // Reads the controller's parameter set, as a host tool does; it is also the handshake that
  // finds the controller on the bus, and it opens a recording with the set. Throws when the
  // set is not the one this run designed.
  void check_parameters(std::int64_t time_us);
  void send_due_setpoints(double t, std::int64_t time_us);
  // c: a command of either definition (protocol::Command, sil_bridge::SilBridgeCommand).
  template <typename C>
  void send(C c, const can::RawSignals& raw, std::int64_t time_us) {
    can::send_request(bus_, settings_.node_id, c, raw, time_us);
  }
  // Reads frames until the SilDac of `sequence_`; false on timeout.
  bool await_dac();
  void take_telemetry(const firmware::protocol::DecodedFrame& d);

  WatchedBus bus_;
  const HybridSetup& setup_;
  BusLinkSettings settings_;
  std::function<void()> pump_;
  StepCost* cost_ = nullptr;
  bool started_ = false;
  bool opened_ = false;  // the controller serves this run
  bool closed_ = false;
  std::array<bool, 256> answered_{};  // the SilOpen attempts answered "Opened"
  double now_ = 0.0;                  // the virtual time of the last step
  std::uint16_t sequence_ = 0;
  std::size_t next_setpoint_ = 0;
  ControllerOutputs outputs_;
  firmware::protocol::FrameStatus watched_status_ = firmware::protocol::FrameStatus::NotProtocol;
  firmware::protocol::DecodedFrame watched_;  // the last frame received, decoded by watch()
  std::chrono::steady_clock::time_point wall_start_{};
};

}  // namespace slimo::sil
