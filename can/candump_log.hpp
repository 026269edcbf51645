// The candump log format of can-utils (`candump -l`/`-L`), the text log every CAN tool reads:
//
//   (1436509052.249713) vcan0 123#DEADBEEF
//   (0000000001.000000) can1 12345678#0102 T
//
// Classic CAN only. The writer emits the canonical form candump itself writes; the reader also
// accepts what python-can's CanutilsLogWriter writes (seconds not zero-padded, a trailing R/T on
// every line) and rejects every line it cannot read exactly, by reason. The grammar, with what
// is accepted and what is not, is in sil/README.md.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <istream>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "firmware/protocol/can_frame.hpp"

namespace slimo::can {

using firmware::protocol::CanFrame;

// SocketCAN's error-frame flag (CAN_ERR_FLAG): set in the printed id of an error frame.
inline constexpr std::uint32_t kErrorFlag = 0x20000000U;

// One line of a log. In the canonical form the reader produces, an error frame is neither
// extended nor remote, and the data bytes past `length` (all of them for a remote frame) are 0.
struct LoggedFrame {
  std::int64_t time_us = 0;  // since the epoch of the log (candump: the Unix epoch), exact
  std::string interface;     // e.g. "vcan0"
  CanFrame frame;
  char direction = 0;  // 0 (not logged), 'R' (received) or 'T' (transmitted)

  bool operator==(const LoggedFrame&) const = default;
};

// The canonical candump line of `f`, without the newline. Throws std::invalid_argument for
// what the format cannot hold: a negative time, an empty interface or one with whitespace, a
// frame that is not well formed, an extended or remote error frame, another direction.
[[nodiscard]] std::string format_candump_line(const LoggedFrame& f);

// The id and the data of f as the canonical line prints them: "123" or "12345678" (an error
// frame's class with CAN_ERR_FLAG), and "DEADBEEF", "R" or "R8".
[[nodiscard]] std::string candump_id(const CanFrame& f);
[[nodiscard]] std::string candump_data(const CanFrame& f);

// Writes one canonical line per frame.
class CandumpWriter {
 public:
  explicit CandumpWriter(std::ostream& out) : out_(out) {}
  void write(const LoggedFrame& f);  // throws like format_candump_line

 private:
  std::ostream& out_;
};

// Why a line was rejected.
enum class Rejection : std::uint8_t {
  bad_timestamp,     // not "(seconds.uuuuuu)" with exactly six digits, or beyond int64 µs
  missing_field,     // the interface or the frame is missing
  bad_id,            // not 3 or 8 hex digits before '#'
  id_out_of_range,   // a standard id above 0x7FF, or flags other than the error flag
  bad_data,          // odd or non-hex data digits, a bad RTR length, a remote error frame
  too_long,          // more than 8 data bytes
  fd_unsupported,    // a CAN FD frame ("##"): slimo logs classic CAN only
  trailing_garbage,  // anything after the frame but one R/T direction token
};
inline constexpr std::size_t kRejectionKinds =
    static_cast<std::size_t>(Rejection::trailing_garbage) + 1;

[[nodiscard]] std::string_view describe(Rejection r);

// Rejected lines counted by reason.
struct Rejections {
  std::array<std::uint64_t, kRejectionKinds> counts{};

  [[nodiscard]] std::uint64_t operator[](Rejection r) const {
    return counts[static_cast<std::size_t>(r)];
  }
  void add(Rejection r) { ++counts[static_cast<std::size_t>(r)]; }
  [[nodiscard]] std::uint64_t total() const;
};

struct LineError {
  Rejection reason;
  std::string detail;  // what exactly is wrong, quoting the offending text
};

// One parsed line: a frame, nothing (a blank line), or why it was rejected.
using ParsedLine = std::variant<std::monostate, LoggedFrame, LineError>;
[[nodiscard]] ParsedLine parse_candump_line(std::string_view line);

// A bad line in strict mode ("FILE:LINE: reason: detail"), or a file that cannot be read
// (line 0, "FILE: cannot read").
class CandumpError : public std::runtime_error {
 public:
  CandumpError(const std::string& source, std::size_t line, const LineError& e);
  CandumpError(const std::string& source, const std::string& message);

  [[nodiscard]] std::size_t line() const { return line_; }
  [[nodiscard]] std::optional<Rejection> reason() const { return reason_; }

 private:
  std::size_t line_ = 0;
  std::optional<Rejection> reason_;
};

enum class Strictness : std::uint8_t {
  strict,   // the first bad line throws CandumpError
  lenient,  // bad lines are counted by reason and skipped
  // strict, but a last line without its newline is a log cut while it was written (its
  // recorder killed; what is left of the line may even parse as a shorter frame): it is
  // dropped and the log says where (cut_line)
  strict_cut_end,
};

// Reads a log line by line; `source` names the stream in errors.
class CandumpReader {
 public:
  CandumpReader(std::istream& in, std::string source, Strictness mode = Strictness::strict)
      : in_(in), source_(std::move(source)), mode_(mode) {}

  // The next frame, or nothing at the end of the stream.
  [[nodiscard]] std::optional<LoggedFrame> next();

  // lenient: called with each rejected line's number and error as the line is skipped, for a
  // tool that says which lines it skipped (rejections() counts them all the same).
  using RejectionListener = std::function<void(std::size_t line, const LineError& error)>;
  void on_rejection(RejectionListener listener) { on_rejection_ = std::move(listener); }

  [[nodiscard]] const Rejections& rejections() const { return rejections_; }
  [[nodiscard]] std::size_t lines_read() const { return line_; }
  // The line of the last frame next() returned (1-based).
  [[nodiscard]] std::size_t line() const { return line_; }
  // strict_cut_end: the cut last line that was dropped; 0 when the log ends whole.
  [[nodiscard]] std::size_t cut_line() const { return cut_line_; }

 private:
  std::istream& in_;
  std::string source_;
  Strictness mode_;
  std::size_t line_ = 0;
  std::size_t cut_line_ = 0;
  Rejections rejections_;
  RejectionListener on_rejection_;
};

struct CandumpLog {
  std::vector<LoggedFrame> frames;
  Rejections rejections;           // all zero in strict mode
  std::vector<std::size_t> lines;  // each frame's line in the file (1-based), when read from one
  std::size_t cut_line = 0;        // strict_cut_end: the cut last line dropped; 0: none

  // The file line of frames[k] (k + 1 for a log not read from a file).
  [[nodiscard]] std::size_t line_of(std::size_t k) const {
    return k < lines.size() ? lines[k] : k + 1;
  }
};

// Reads a whole file; throws CandumpError if it cannot be opened (and, in strict mode, on the
// first bad line).
[[nodiscard]] CandumpLog read_candump_file(const std::filesystem::path& path,
                                           Strictness mode = Strictness::strict);

}  // namespace slimo::can
