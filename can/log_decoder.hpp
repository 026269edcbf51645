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
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "can/candump_log.hpp"
#include "can/dbc_reader.hpp"
#include "can/protocol_source.hpp"
#include "firmware/identification_set.hpp"
#include "firmware/parameter_set.hpp"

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

// The parameter set the drive ran, from the log's ParameterValue frames (the preamble of a SIL
// log, by either decoder): the first complete set of words whose CRC and the firmware's
// validation pass; nothing when the log holds none.
[[nodiscard]] std::optional<firmware::ParameterSet> logged_parameters(const DecodedLog& log);
// The identification experiment the host downloaded, from the log's IdentificationWrite
// frames: the first complete set of words whose magic and CRC hold; nothing when it holds none.
[[nodiscard]] std::optional<firmware::IdentificationSet> logged_identification_set(
    const DecodedLog& log);

// What a per-unit signal of a decoded DBC's is one per-unit of: its own quantity (the built-in
// definitions give one), else that of the built-in signal of its message and name (slimo.dbc
// and sil_bridge.dbc are written from them), else none.
[[nodiscard]] SignalQuantity quantity_of(const MessageSource& m, const SignalSource& s);

// A per-unit signal in SI: its value times `per_unit`, under `name` and `unit`
// ("position_rad", "rad").
struct SiSignal {
  double per_unit = 1.0;
  std::string name, unit;
};
// The SI of a per-unit signal of quantity q (never none): the caller's bases and conventions.
using SiOf = std::function<SiSignal(const SignalSource& s, SignalQuantity q)>;

// Converts decoded logs to SI (`slimo decode --units si`): every per-unit signal (quantity_of)
// to its SI, the others (flags, codes, counters, times) left as they are. A converted signal
// points to a definition of its SI name and unit that this object holds: it must outlive the
// logs it converts.
class SiConversion {
 public:
  explicit SiConversion(SiOf si_of) : si_of_(std::move(si_of)) {}
  void convert(DecodedLog& log);

 private:
  struct Converted {
    SignalSource definition;  // the per-unit one's, with its SI name, unit and range
    double per_unit = 1.0;
  };
  SiOf si_of_;
  // By the per-unit definition (node-based: the pointers stay); nothing for a signal that is
  // not per-unit.
  std::map<const SignalSource*, std::optional<Converted>> converted_;
  [[nodiscard]] const std::optional<Converted>& converted(const MessageSource& m,
                                                          const SignalSource& s);
};

}  // namespace slimo::can
