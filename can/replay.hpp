// Bench replay (PX4-style): a candump log played back.
//
// check_replay: the recorded plant and host frames (SIL bridge samples, commands, set points,
// parameter frames) are fed in lockstep to a fresh controller node running this build's
// firmware, and every frame it sends is compared with the recorded controller frame at the
// same place -- the regression test of a firmware change against bench data. The parameter
// set comes from the log's ParameterValue preamble unless one is given. A log whose times go
// back, or that holds no run (no SIL sample: the parameter preamble alone), is refused
// (BadReplayLog); one that ends before the run did (a recording cut short) is told apart from
// a divergence.
//
// play_replay: the frames sent to a bus with their recorded rhythm (canplayer's options:
// speed factor, loops, interface mapping, skipping long gaps).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "can/can_bus.hpp"
#include "can/candump_log.hpp"
#include "can/controller_node.hpp"
#include "firmware/parameter_set.hpp"

namespace slimo::can {

struct ReplayDivergence {
  std::size_t frame = 0;  // index in the log (0-based) of the expected frame, or log size
  std::size_t line = 0;   // its line in the log's file
  std::int64_t time_us = 0;
  std::string expected, actual;  // candump notation of the frames, "(none)" when absent
};

// The log ends before the run did: the firmware answered the log's last input frames and the
// log holds no answer, or its last line is cut (a recorder killed while it wrote).
struct ReplayLogEnd {
  std::size_t line = 0;  // the log's last line (its cut line if cut)
  std::int64_t time_us = 0;
  std::string actual;  // the firmware's unrecorded answer; empty when only the line was cut
};

struct ReplayCheck {
  std::size_t input_frames = 0;     // fed to the controller
  std::size_t compared_frames = 0;  // controller frames that matched
  std::optional<ReplayDivergence> divergence;
  std::optional<ReplayLogEnd> ended_early;
  [[nodiscard]] bool ok() const { return !divergence && !ended_early; }
};

// A log a check cannot run on: the line at fault (0: the whole log) and why.
class BadReplayLog : public std::runtime_error {
 public:
  BadReplayLog(std::size_t line, const std::string& what) : std::runtime_error(what), line_(line) {}
  [[nodiscard]] std::size_t line() const { return line_; }

 private:
  std::size_t line_ = 0;
};

// The parameter set a recording made by slimo starts with; nullopt when the log has none
// (or an incomplete one) for node_id.
[[nodiscard]] std::optional<firmware::ParameterSet> recorded_parameters(const CandumpLog& log,
                                                                        std::uint8_t node_id);

// node: the controller's node id and its board's DAC (as the recording ran it). Throws
// BadReplayLog for a log it cannot check.
[[nodiscard]] ReplayCheck check_replay(const CandumpLog& log,
                                       const firmware::ParameterSet& parameters,
                                       const ControllerNodeSettings& node);

struct ReplayTiming {
  double speed = 1.0;  // > 1 plays faster
  int loops = 1;
  std::vector<std::pair<std::string, std::string>> mapping;  // (to, from) like vcan0=can0
  std::optional<double> skip_gaps_s;                         // a gap longer than this is skipped
};

// Sends the log's frames to the bus with their timing; returns how many were sent.
std::size_t play_replay(const CandumpLog& log, CanBus& bus, const ReplayTiming& timing);

}  // namespace slimo::can
