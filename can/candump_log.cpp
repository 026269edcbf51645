#include "can/candump_log.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <fstream>
#include <iterator>
#include <limits>
#include <numeric>
#include <span>

#include <fmt/format.h>

namespace slimo::can {
namespace {

using firmware::protocol::kExtendedIdMask;
using firmware::protocol::kMaxDataLength;
using firmware::protocol::kStandardIdMask;

constexpr std::int64_t kMicrosPerSecond = 1'000'000;
constexpr std::size_t kStandardIdDigits = 3;
constexpr std::size_t kExtendedIdDigits = 8;  // 8 digits mean extended (or error), as in can-utils
constexpr std::size_t kMicroDigits = 6;       // log2asc reads the fraction as an integer of µs
constexpr std::size_t kQuotedChars = 40;      // garbage lines can be long; errors stay readable

constexpr auto kDescriptions = std::to_array<std::string_view>(
    {"bad timestamp", "missing field", "bad id", "id out of range", "bad data", "more than 8 bytes",
     "CAN FD not supported", "trailing garbage"});
static_assert(kDescriptions.size() == kRejectionKinds, "one description per Rejection");

bool is_blank(char c) {
  return std::isspace(static_cast<unsigned char>(c)) != 0;
}
bool is_hex_digit(char c) {
  return std::isxdigit(static_cast<unsigned char>(c)) != 0;
}

// The whole of `text` as a number, or nothing (empty, a sign, another character, overflow).
template <typename T>
std::optional<T> to_number(std::string_view text, int base) {
  T value{};
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value, base);
  if (text.empty() || ec != std::errc{} || ptr != end) {
    return std::nullopt;
  }
  return value;
}

std::string quoted(std::string_view text) {
  if (text.size() <= kQuotedChars) {
    return fmt::format("'{}'", text);
  }
  return fmt::format("'{}...'", text.substr(0, kQuotedChars));
}

LineError reject(Rejection reason, std::string detail) {
  return {reason, std::move(detail)};
}

// ---- writing ----------------------------------------------------------------------------

void require(bool ok, std::string_view what) {
  if (!ok) {
    throw std::invalid_argument(fmt::format("candump log: {}", what));
  }
}

void check_writable(const LoggedFrame& f) {
  require(f.time_us >= 0, "negative time");
  require(!f.interface.empty() && std::ranges::none_of(f.interface, is_blank),
          "the interface name is empty or has whitespace");
  require(well_formed(f.frame), "frame not well formed (id too large for its format, or >8 bytes)");
  require(!f.frame.error || (!f.frame.extended && !f.frame.remote),
          "an error frame is neither extended nor remote");
  require(f.direction == 0 || f.direction == 'R' || f.direction == 'T',
          "direction must be 0, 'R' or 'T'");
}

// ---- reading ----------------------------------------------------------------------------

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) {
      ++i;
    }
    const std::size_t start = i;
    while (i < line.size() && !is_blank(line[i])) {
      ++i;
    }
    if (i > start) {
      tokens.push_back(line.substr(start, i - start));
    }
  }
  return tokens;
}

// "(seconds.uuuuuu)": any number of second digits (python-can does not pad), exactly six of µs.
std::optional<LineError> parse_time(std::string_view token, std::int64_t& time_us) {
  const auto bad = [&](std::string_view why) {
    return reject(Rejection::bad_timestamp, fmt::format("{} in {}", why, quoted(token)));
  };
  if (token.size() < 2 || token.front() != '(' || token.back() != ')') {
    return bad("expected (seconds.microseconds)");
  }
  const std::string_view inside = token.substr(1, token.size() - 2);
  const std::size_t dot = inside.find('.');
  if (dot == std::string_view::npos || inside.size() - dot - 1 != kMicroDigits) {
    return bad("expected exactly 6 digits of microseconds");
  }
  const auto micros = to_number<std::uint32_t>(inside.substr(dot + 1), 10);
  const auto seconds = to_number<std::uint64_t>(inside.substr(0, dot), 10);
  if (!micros || !seconds) {
    return bad("expected unsigned decimal digits");
  }
  const auto max_seconds = static_cast<std::uint64_t>(
      (std::numeric_limits<std::int64_t>::max() - *micros) / kMicrosPerSecond);
  if (*seconds > max_seconds) {
    return bad("beyond the int64 microsecond range");
  }
  time_us = static_cast<std::int64_t>(*seconds) * kMicrosPerSecond + *micros;
  return std::nullopt;
}

std::optional<LineError> parse_id(std::string_view text, CanFrame& f) {
  const auto value = to_number<std::uint32_t>(text, 16);
  if (!value || (text.size() != kStandardIdDigits && text.size() != kExtendedIdDigits)) {
    return reject(Rejection::bad_id,
                  fmt::format("expected 3 or 8 hex digits, got {}", quoted(text)));
  }
  if (text.size() == kStandardIdDigits) {
    if (*value > kStandardIdMask) {
      return reject(Rejection::id_out_of_range, fmt::format("standard id {} > 7FF", text));
    }
    f.id = *value;
    return std::nullopt;
  }
  if ((*value & ~(kErrorFlag | kExtendedIdMask)) != 0) {
    return reject(Rejection::id_out_of_range,
                  fmt::format("id {} has bits above 29 other than the error flag", text));
  }
  f.error = (*value & kErrorFlag) != 0;
  f.extended = !f.error;
  f.id = *value & kExtendedIdMask;
  return std::nullopt;
}

// "R" or "R<length>", the length one decimal digit 0..8 (can-utils, python-can).
std::optional<LineError> parse_remote(std::string_view rest, CanFrame& f) {
  const bool digit = rest.size() == 1 && rest[0] >= '0' && rest[0] <= '0' + kMaxDataLength;
  if (!rest.empty() && !digit) {
    return reject(Rejection::bad_data, fmt::format("RTR length {} is not 0..8", quoted(rest)));
  }
  if (f.error) {
    return reject(Rejection::bad_data, "an error frame cannot be a remote request");
  }
  f.remote = true;
  f.length = digit ? static_cast<std::uint8_t>(rest[0] - '0') : 0;
  return std::nullopt;
}

std::optional<LineError> parse_data(std::string_view hex, CanFrame& f) {
  if (hex.size() % 2 != 0 || !std::ranges::all_of(hex, is_hex_digit)) {
    return reject(Rejection::bad_data, fmt::format("expected hex byte pairs, got {}", quoted(hex)));
  }
  if (hex.size() / 2 > kMaxDataLength) {
    return reject(Rejection::too_long, fmt::format("{} data bytes", hex.size() / 2));
  }
  f.length = static_cast<std::uint8_t>(hex.size() / 2);
  for (std::size_t i = 0; i < f.length; ++i) {
    f.data[i] = to_number<std::uint8_t>(hex.substr(2 * i, 2), 16).value();
  }
  return std::nullopt;
}

// "ID#DATA", "ID#R[len]"; "ID##..." is CAN FD.
std::optional<LineError> parse_frame(std::string_view token, CanFrame& f) {
  const std::size_t hash = token.find('#');
  if (hash == std::string_view::npos) {
    return reject(Rejection::bad_id, fmt::format("no '#' after the id in {}", quoted(token)));
  }
  if (auto e = parse_id(token.substr(0, hash), f)) {
    return e;
  }
  const std::string_view payload = token.substr(hash + 1);
  if (payload.starts_with('#')) {
    return reject(Rejection::fd_unsupported, quoted(token));
  }
  if (payload.starts_with('R') || payload.starts_with('r')) {
    return parse_remote(payload.substr(1), f);
  }
  return parse_data(payload, f);
}

// The one optional token after the frame: R or T (candump -x, python-can writes it always).
std::optional<LineError> parse_direction(std::span<const std::string_view> rest, char& direction) {
  if (rest.empty()) {
    return std::nullopt;
  }
  const char c = rest.size() == 1 && rest[0].size() == 1
                     ? static_cast<char>(std::toupper(static_cast<unsigned char>(rest[0][0])))
                     : '\0';
  if (c != 'R' && c != 'T') {
    return reject(Rejection::trailing_garbage,
                  fmt::format("expected only R or T after the frame, got {}", quoted(rest[0])));
  }
  direction = c;
  return std::nullopt;
}

}  // namespace

std::string candump_id(const CanFrame& f) {
  if (f.error) {
    return fmt::format("{:08X}", f.id | kErrorFlag);
  }
  return f.extended ? fmt::format("{:08X}", f.id) : fmt::format("{:03X}", f.id);
}

std::string candump_data(const CanFrame& f) {
  if (f.remote) {
    return f.length == 0 ? std::string("R") : fmt::format("R{}", f.length);
  }
  std::string hex;
  for (std::size_t i = 0; i < f.length; ++i) {
    fmt::format_to(std::back_inserter(hex), "{:02X}", f.data[i]);
  }
  return hex;
}

std::string format_candump_line(const LoggedFrame& f) {
  check_writable(f);
  std::string line = fmt::format("({:010}.{:06}) {} {}#{}", f.time_us / kMicrosPerSecond,
                                 f.time_us % kMicrosPerSecond, f.interface, candump_id(f.frame),
                                 candump_data(f.frame));
  if (f.direction != 0) {
    line += ' ';
    line += f.direction;
  }
  return line;
}

void CandumpWriter::write(const LoggedFrame& f) {
  out_ << format_candump_line(f) << '\n';
}

std::string_view describe(Rejection r) {
  return kDescriptions.at(static_cast<std::size_t>(r));
}

std::uint64_t Rejections::total() const {
  return std::accumulate(counts.begin(), counts.end(), std::uint64_t{0});
}

ParsedLine parse_candump_line(std::string_view line) {
  const auto tokens = split(line);
  if (tokens.empty()) {
    return std::monostate{};
  }
  LoggedFrame out;
  if (auto e = parse_time(tokens[0], out.time_us)) {
    return *e;
  }
  if (tokens.size() < 3) {
    return reject(Rejection::missing_field, "expected (time) interface ID#DATA");
  }
  out.interface = tokens[1];
  if (auto e = parse_frame(tokens[2], out.frame)) {
    return *e;
  }
  if (auto e = parse_direction(std::span(tokens).subspan(3), out.direction)) {
    return *e;
  }
  return out;
}

CandumpError::CandumpError(const std::string& source, std::size_t line, const LineError& e)
    : std::runtime_error(fmt::format("{}:{}: {}: {}", source, line, describe(e.reason), e.detail)),
      line_(line),
      reason_(e.reason) {}

CandumpError::CandumpError(const std::string& source, const std::string& message)
    : std::runtime_error(fmt::format("{}: {}", source, message)) {}

std::optional<LoggedFrame> CandumpReader::next() {
  std::string text;
  while (std::getline(in_, text)) {
    ++line_;
    if (mode_ == Strictness::strict_cut_end && in_.eof()) {
      cut_line_ = line_;  // no newline: the writer was stopped in this line (even if it parses)
      return std::nullopt;
    }
    auto parsed = parse_candump_line(text);
    if (auto* frame = std::get_if<LoggedFrame>(&parsed)) {
      return std::move(*frame);
    }
    if (const auto* error = std::get_if<LineError>(&parsed)) {
      if (mode_ != Strictness::lenient) {
        throw CandumpError(source_, line_, *error);
      }
      rejections_.add(error->reason);
      if (on_rejection_) {
        on_rejection_(line_, *error);
      }
    }
  }
  if (in_.bad()) {
    throw CandumpError(source_, fmt::format("read error after line {}", line_));
  }
  return std::nullopt;
}

CandumpLog read_candump_file(const std::filesystem::path& path, Strictness mode) {
  std::error_code ignored;
  if (std::filesystem::is_directory(path, ignored)) {
    throw CandumpError(path.string(), "is a directory: give a candump log file");
  }
  std::ifstream in(path);
  if (!in) {
    throw CandumpError(path.string(), "cannot read");
  }
  CandumpReader reader(in, path.string(), mode);
  CandumpLog log;
  while (auto f = reader.next()) {
    log.frames.push_back(std::move(*f));
    log.lines.push_back(reader.line());
  }
  log.rejections = reader.rejections();
  log.cut_line = reader.cut_line();
  return log;
}

}  // namespace slimo::can
