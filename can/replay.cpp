#include "can/replay.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <thread>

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

// The same frame, or the same message with the same values but for the signals that time the
// processor (the definitions' `timing = true`): a recording from the board in QEMU replays on the
// host, whose clock is another.
bool same_but_processor_timing(const fw::CanFrame& recorded, const fw::CanFrame& produced,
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
    if (!m.signals[k].processor_timing && a.raw[k] != b.raw[k]) {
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

ReplayCheck check_replay(const CandumpLog& log, const firmware::ParameterSet& parameters,
                         const ControllerNodeSettings& settings) {
  const std::uint8_t node_id = settings.node_id;
  InprocBus bus(2);
  ControllerNode node(bus.endpoint(1), parameters, settings);
  CanBus& host = bus.endpoint(0);
  ReplayCheck check;
  const auto compare_output = [&](std::size_t& next) -> bool {
    BusFrame produced;
    while (host.receive(produced, std::chrono::milliseconds(0))) {
      while (next < log.frames.size() && !from_drive(log.frames[next].frame, node_id)) {
        ++next;
      }
      if (next == log.frames.size() ||
          !same_but_processor_timing(log.frames[next].frame, produced.frame, node_id)) {
        const std::optional<BusFrame> expected =
            next < log.frames.size() ? std::optional<BusFrame>(BusFrame{log.frames[next].time_us,
                                                                        log.frames[next].frame})
                                     : std::nullopt;
        check.divergence =
            ReplayDivergence{next, produced.time_us, notation(expected), notation(produced)};
        return false;
      }
      ++check.compared_frames;
      ++next;
    }
    return true;
  };
  std::size_t next_expected = 0;
  for (const auto& logged : log.frames) {
    if (from_drive(logged.frame, node_id) || fw::node_of(logged.frame.id) != node_id) {
      continue;  // the controller's own frames are what is compared; other nodes' are not ours
    }
    host.send({logged.time_us, logged.frame});
    node.poll(std::chrono::milliseconds(0));
    ++check.input_frames;
    if (!compare_output(next_expected)) {
      return check;
    }
  }
  while (next_expected < log.frames.size() &&
         !from_drive(log.frames[next_expected].frame, node_id)) {
    ++next_expected;
  }
  if (next_expected < log.frames.size()) {  // recorded frames the replay never produced
    const auto& f = log.frames[next_expected];
    check.divergence = ReplayDivergence{next_expected, f.time_us,
                                        notation(BusFrame{f.time_us, f.frame}), "(none)"};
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
