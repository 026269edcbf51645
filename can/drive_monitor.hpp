// A live view of one drive from the frames on its bus (`slimo monitor`): the latest value of
// every signal of every message the drive, the host and the SIL bridge send (state, fault,
// theta, n, w_1, the limiters' flags, the drive's refusal counters), each message's frame
// count and age, and the frames no definition has, counted by reason.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "can/can_bus.hpp"
#include "can/log_decoder.hpp"

namespace slimo::can {

// The Telemetry of the last kTelemetryWindowUs of bus time, for a live plot.
struct TelemetrySample {
  std::int64_t time_us = 0;
  double theta = 0.0, n = 0.0, w1 = 0.0;  // position, speed, current_reference (per-unit)
};
inline constexpr std::int64_t kTelemetryWindowUs = 10'000'000;

class DriveMonitor {
 public:
  explicit DriveMonitor(std::uint8_t node_id);

  // A frame of the bus, at its bus time.
  void take(const BusFrame& f);

  // The view at bus time now_us: a header line, then a line a message (by name), then the
  // unknown frames and the transport's refusals.
  [[nodiscard]] std::string render(std::string_view title, std::int64_t now_us,
                                   const std::vector<TransportRefusal>& refusals) const;

  [[nodiscard]] const std::deque<TelemetrySample>& telemetry() const { return telemetry_; }
  [[nodiscard]] std::uint64_t frames() const { return frames_; }
  [[nodiscard]] std::uint64_t unknown() const { return unknown_; }

 private:
  struct Latest {
    std::int64_t time_us = 0;
    std::uint64_t count = 0;
    FrameDecoding decoding;
  };
  FrameDecoder decode_;
  std::map<std::string, Latest, std::less<>> messages_;  // by message name
  std::map<std::string, std::uint64_t, std::less<>> unknown_by_reason_;
  std::uint64_t frames_ = 0, unknown_ = 0;
  std::deque<TelemetrySample> telemetry_;
  void keep_telemetry(std::int64_t time_us, const FrameDecoding& d);
};

}  // namespace slimo::can
