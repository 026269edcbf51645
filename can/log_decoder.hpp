// A candump log decoded frame by frame into messages with their senders, signals, physical
// values and units (`slimo decode`): by the definitions built into slimo, whose firmware codec
// decides what a frame is, or by DBC files. A frame is decoded whole or not at all: one that
// no definition has (another node's id, a wrong length, a value outside its range) is
// unknown, with the reason, never half-decoded.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <istream>
#include <string>
#include <vector>

#include "can/candump_log.hpp"
#include "can/dbc_reader.hpp"
#include "can/protocol_source.hpp"

namespace slimo::can {

struct DecodedSignal {
  const SignalSource* definition = nullptr;  // name, unit, value table
  std::int64_t raw = 0;                      // the integer on the wire
  double value = 0.0;                        // physical: definition->value_of(raw)
};

struct FrameDecoding {
  const MessageSource* message = nullptr;  // null: the frame is unknown
  std::vector<DecodedSignal> signals;      // in the definition's order
  std::string unknown;                     // why it is unknown; empty when decoded
};

using FrameDecoder = std::function<FrameDecoding(const CanFrame&)>;

// A signal of scale 1 and offset 0 (a counter, a code, a parameter word) is its raw integer,
// exact whatever its size; another its physical value.
[[nodiscard]] bool whole_number(const DecodedSignal& s);
[[nodiscard]] std::string number_text(const DecodedSignal& s);
// The value, its unit and the name the value table gives it: "0.5 p.u.", "3 (LoadEncoderJump)".
[[nodiscard]] std::string value_text(const DecodedSignal& s);

// By the built-in definitions (host <-> drive and SIL bridge) for the drive at node_id: the
// firmware's codec (decode_bus) accepts or refuses the frame, the definitions name it.
[[nodiscard]] FrameDecoder builtin_decoder(std::uint8_t node_id);

// By the messages of db, which must outlive the decoder: refused like the codec refuses, by
// the DBC's lengths and [min|max] ranges ([0|0] is no range, as in the DBC format).
[[nodiscard]] FrameDecoder dbc_decoder(const DbcDatabase& db);

struct DecodedLogFrame {
  LoggedFrame logged;
  std::size_t line = 0;  // in the log
  FrameDecoding decoding;
};

struct RejectedLine {
  std::size_t line = 0;
  LineError error;
};

// How many rejected lines a decoded log keeps to list (the counts hold all of them): a log of
// garbage says what is wrong in a screenful.
inline constexpr std::size_t kListedRejections = 10;

struct DecodedLog {
  std::vector<DecodedLogFrame> frames;
  std::size_t lines = 0;  // read, blank ones included
  std::size_t decoded = 0;
  std::size_t unknown = 0;
  Rejections rejected;                       // lines the candump reader rejected, by reason
  std::vector<RejectedLine> first_rejected;  // the first kListedRejections of them

  [[nodiscard]] bool complete() const { return unknown == 0 && rejected.total() == 0; }
};

// Reads the log leniently (a line it cannot read is counted and skipped) and decodes every
// frame; `source` names the log.
[[nodiscard]] DecodedLog decode_log(std::istream& in, const std::string& source,
                                    const FrameDecoder& decode);

// The same from a file; throws std::invalid_argument for a missing file or a folder and
// CandumpError for one that cannot be read.
[[nodiscard]] DecodedLog decode_log_file(const std::filesystem::path& path,
                                         const FrameDecoder& decode);

}  // namespace slimo::can
