#include "can/replay.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <thread>

#include <fmt/format.h>

#include "can/controller_node.hpp"
#include "can/protocol_catalog.hpp"
#include "firmware/drive_can_node.hpp"
#include "firmware/protocol/sil_bridge_tables.hpp"

namespace slimo::can {

namespace {

namespace fw = firmware::protocol;

// A frame the drive at node_id sends (its message's sender is the Drive).
bool from_drive(const fw::CanFrame& f, std::uint8_t node_id) {
  fw::DecodedFrame d;
  return decode_bus(f, node_id, d) == fw::FrameStatus::Accepted &&
         source_of(*d.message).sender == "Drive";
}

// The same frame, or the same message with the same values but for the signals a replay does
// not reproduce: those that time the processor (the definitions' `timing = true`: a recording
// from the board in QEMU replays on the host, whose clock is another) and the counts of what
// other senders put on the bus (`other_senders = true`: the replay feeds only this run's
// frames, so a frame another node sent, refused at the recording, is not refused again).
bool same_but_uncompared(const fw::CanFrame& recorded, const fw::CanFrame& produced,
                         std::uint8_t node_id) {
  if (recorded == produced) {
    return true;
  }
  fw::DecodedFrame a, b;
  if (recorded.id != produced.id || decode_bus(recorded, node_id, a) != fw::FrameStatus::Accepted ||
      decode_bus(produced, node_id, b) != fw::FrameStatus::Accepted) {
    return false;
  }
  const MessageSource& m = source_of(*a.message);
  for (std::uint8_t k = 0; k < a.message->signal_count; ++k) {
    const SignalSource& s = m.signals[k];
    if (!s.processor_timing && !s.counts_other_senders && a.raw[k] != b.raw[k]) {
      return false;
    }
  }
  return true;
}

std::string notation(const std::optional<BusFrame>& f) {
  return f ? format_candump_line({f->time_us, "-", f->frame}) : "(none)";
}

}  // namespace

std::optional<firmware::ParameterSet> recorded_parameters(const CandumpLog& log,
                                                          std::uint8_t node_id) {
  std::array<std::uint32_t, firmware::kParameterWords> words{};
  std::array<bool, firmware::kParameterWords> seen{};
  for (const auto& logged : log.frames) {
    fw::DecodedFrame d;
    if (decode_bus(logged.frame, node_id, d) != fw::FrameStatus::Accepted) {
      continue;
    }
    if (d.message == fw::message_of(fw::sil_bridge::SilBridgeCommand::SilSample)) {
      break;  // the preamble is over
    }
    const auto command = static_cast<fw::Command>(d.message->command);
    const auto index = static_cast<std::size_t>(d.integer(0));
    if (command == fw::Command::ParameterValue && index < words.size()) {
      words[index] = static_cast<std::uint32_t>(d.integer(1));
      seen[index] = true;
    }
  }
  for (const bool s : seen) {
    if (!s) {
      return std::nullopt;
    }
  }
  firmware::ParameterSet p{};
  std::memcpy(&p, words.data(), sizeof(p));
  return p;
}

namespace {

// Times that never go back: the check feeds the frames in the order they were recorded.
void require_recording_order(const CandumpLog& log) {
  for (std::size_t k = 1; k < log.frames.size(); ++k) {
    if (log.frames[k].time_us < log.frames[k - 1].time_us) {
      throw BadReplayLog(
          log.line_of(k),
          fmt::format("time {:.6f} s is earlier than the {:.6f} s of line {}: a replay check "
                      "needs the frames in the order they were recorded; check the log as "
                      "slimo recorded it",
                      static_cast<double>(log.frames[k].time_us) * 1e-6,
                      static_cast<double>(log.frames[k - 1].time_us) * 1e-6, log.line_of(k - 1)));
    }
  }
}

// A run: the plant's SIL samples step the controller; a log without one (its parameter
// preamble alone) checks nothing.
void require_a_run(const CandumpLog& log, std::uint8_t node_id) {
  const auto* sample = fw::message_of(fw::sil_bridge::SilBridgeCommand::SilSample);
  for (const auto& logged : log.frames) {
    fw::DecodedFrame d;
    if (decode_bus(logged.frame, node_id, d) == fw::FrameStatus::Accepted && d.message == sample) {
      return;
    }
  }
  throw BadReplayLog(0, fmt::format("holds no run: {} frames but no SIL sample for node {} (a "
                                    "parameter preamble alone checks nothing); record a run "
                                    "with slimo sil --candump FILE and check that",
                                    log.frames.size(), node_id));
}

// The index of the last frame the check feeds to the controller, or the log's size.
std::size_t last_input(const CandumpLog& log, std::uint8_t node_id) {
  for (std::size_t k = log.frames.size(); k > 0; --k) {
    const auto& f = log.frames[k - 1].frame;
    if (!from_drive(f, node_id) && fw::node_of(f.id) == node_id) {
      return k - 1;
    }
  }
  return log.frames.size();
}

}  // namespace

ReplayCheck check_replay(const CandumpLog& log, const firmware::ParameterSet& parameters,
                         const ControllerNodeSettings& settings) {
  const std::uint8_t node_id = settings.node_id;
  require_recording_order(log);
  require_a_run(log, node_id);
  InprocBus bus(2);
  ControllerNode node(bus.endpoint(1), parameters, settings);
  CanBus& host = bus.endpoint(0);
  ReplayCheck check;
  const std::size_t last = last_input(log, node_id);
  // The firmware's frames, produced after feeding log frame `fed`, against the recorded ones.
  const auto compare_output = [&](std::size_t& next, std::size_t fed) -> bool {
    BusFrame produced;
    while (host.receive(produced, std::chrono::milliseconds(0))) {
      while (next < log.frames.size() && !from_drive(log.frames[next].frame, node_id)) {
        ++next;
      }
      if (next == log.frames.size() && fed == last) {  // the answer to the last input is missing
        check.ended_early =
            ReplayLogEnd{log.line_of(log.frames.size() - 1), produced.time_us, notation(produced)};
        return false;
      }
      if (next == log.frames.size() ||
          !same_but_uncompared(log.frames[next].frame, produced.frame, node_id)) {
        const std::optional<BusFrame> expected =
            next < log.frames.size() ? std::optional<BusFrame>(BusFrame{log.frames[next].time_us,
                                                                        log.frames[next].frame})
                                     : std::nullopt;
        check.divergence = ReplayDivergence{next, log.line_of(next), produced.time_us,
                                            notation(expected), notation(produced)};
        return false;
      }
      ++check.compared_frames;
      ++next;
    }
    return true;
  };
  std::size_t next_expected = 0;
  for (std::size_t k = 0; k < log.frames.size(); ++k) {
    const auto& logged = log.frames[k];
    if (from_drive(logged.frame, node_id) || fw::node_of(logged.frame.id) != node_id) {
      continue;  // the controller's own frames are what is compared; other nodes' are not ours
    }
    host.send({logged.time_us, logged.frame});
    node.poll(std::chrono::milliseconds(0));
    ++check.input_frames;
    if (!compare_output(next_expected, k)) {
      return check;
    }
  }
  while (next_expected < log.frames.size() &&
         !from_drive(log.frames[next_expected].frame, node_id)) {
    ++next_expected;
  }
  if (next_expected < log.frames.size()) {  // recorded frames the replay never produced
    const auto& f = log.frames[next_expected];
    check.divergence = ReplayDivergence{next_expected, log.line_of(next_expected), f.time_us,
                                        notation(BusFrame{f.time_us, f.frame}), "(none)"};
  } else if (log.cut_line > 0) {  // every whole line matched, but the recording was cut
    check.ended_early = ReplayLogEnd{log.cut_line, log.frames.back().time_us, ""};
  }
  return check;
}

std::size_t play_replay(const CandumpLog& log, CanBus& bus, const ReplayTiming& timing) {
  using Clock = std::chrono::steady_clock;
  std::size_t sent = 0;
  for (int loop = 0; loop < timing.loops; ++loop) {
    const auto start = Clock::now();
    std::int64_t skipped_us = 0;  // time removed by gap skipping
    for (std::size_t k = 0; k < log.frames.size(); ++k) {
      const auto& f = log.frames[k];
      if (!timing.mapping.empty()) {
        const auto it = std::find_if(timing.mapping.begin(), timing.mapping.end(),
                                     [&f](const auto& m) { return m.second == f.interface; });
        if (it == timing.mapping.end()) {
          continue;  // canplayer: with an assignment, only the assigned interfaces play
        }
      }
      if (k > 0 && timing.skip_gaps_s) {
        const std::int64_t gap = f.time_us - log.frames[k - 1].time_us;
        if (gap > static_cast<std::int64_t>(*timing.skip_gaps_s * 1e6)) {
          skipped_us += gap;
        }
      }
      const double due_s =
          static_cast<double>(f.time_us - log.frames.front().time_us - skipped_us) * 1e-6 /
          timing.speed;
      std::this_thread::sleep_until(start + std::chrono::duration<double>(due_s));
      bus.send({f.time_us, f.frame});
      ++sent;
    }
  }
  return sent;
}

}  // namespace slimo::can
