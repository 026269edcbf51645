// A node's connection to a bus that records what it sends and receives, as a candump log: on
// a bus of two nodes that is all the traffic, in the order this node saw it.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>

#include "can/can_bus.hpp"
#include "can/candump_log.hpp"
#include "io/output_file.hpp"

namespace slimo::can {

class RecordingBus final : public CanBus {
 public:
  // How the log stamps a frame. Virtual: a lockstep run's time master (the SIL's plant) stamps
  // a frame it sends with its own time, and one it receives with the time of the last one it
  // sent (the controller answers within that step); a transport's receive clock (a serial
  // link's wall clock) never enters the log. Wall: a tool talking to a drive on its own time
  // stamps every frame with the host's clock when it passes (as candump does).
  enum class Stamp : std::uint8_t { Virtual, Wall };

  RecordingBus(CanBus& inner, const std::filesystem::path& path, std::string interface, Stamp stamp)
      : inner_(inner), file_(path), interface_(std::move(interface)), stamp_(stamp) {}
  void send(const BusFrame& f) override;
  bool receive(BusFrame& out, std::chrono::milliseconds timeout) override;
  [[nodiscard]] std::vector<TransportRefusal> refusals() const override {
    return inner_.refusals();
  }
  // The end of the log: a failed flush or close (a full disk) is an io::OutputError.
  void close() { file_.close(); }

 private:
  void log(std::int64_t time_us, const BusFrame& f);

  CanBus& inner_;
  io::OutputFile file_;
  std::string interface_;
  Stamp stamp_;
  std::int64_t last_sent_us_ = 0;  // Virtual: the time of the last frame sent
};

}  // namespace slimo::can
